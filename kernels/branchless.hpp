// vdem — min, max and clamp of doubles taken and returned by value, for the contact laws and the
// hot loop. They give exactly std::min, std::max and std::clamp (same comparisons, same operand
// returned on ties and NaN), but return no reference: inside `#pragma omp simd` GCC 12 keeps a
// local whose address std::max takes in a per-lane array and reads it back conditionally, which
// is control flow and stops the loop from vectorising.
#pragma once

namespace vdem::branchless {

[[nodiscard]] constexpr double max(double a, double b) noexcept {
  return a < b ? b : a;
}
[[nodiscard]] constexpr double min(double a, double b) noexcept {
  return b < a ? b : a;
}
[[nodiscard]] constexpr double clamp(double v, double lo, double hi) noexcept {
  return v < lo ? lo : (hi < v ? hi : v);
}

}  // namespace vdem::branchless
