// vdem — min, max and clamp of doubles taken and returned by value, for the contact laws and the
// hot loop. They give exactly std::min, std::max and std::clamp (same comparisons, same operand
// returned on ties and NaN), but return no reference: inside `#pragma omp simd` GCC 12 keeps a
// local whose address std::max takes in a per-lane array and reads it back conditionally, which
// is control flow and stops the loop from vectorising.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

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

// v where `keep`, else +0.0, by a bitwise AND: a plain store of its result stays a plain store.
// (`keep ? v : 0.0` stored to an array in an `omp simd` loop, GCC 12 makes a read of the array,
// a blend and a store: a demand load of a line the loop only writes.)
[[nodiscard]] constexpr double keep_if(bool keep, double v) noexcept {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) & (std::uint64_t{0} - keep));
}

// a * b + c, rounded once where the machine has a fused multiply-add (std::fma, one instruction
// that vectorises), else twice. An expression a * b + c * d leaves it to the compiler which
// product to fuse, and its pick can change with unrelated code in the same loop; this one has the
// same bits wherever it is written.
[[nodiscard]] inline double mul_add(double a, double b, double c) noexcept {
#if defined(__FMA__) || defined(__ARM_FEATURE_FMA)
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

}  // namespace vdem::branchless
