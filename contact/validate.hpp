// vdem — messages for parameter validation at the boundary: each names the parameter, the value
// and what was expected. An empty string means valid.
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <string_view>

namespace vdem {

[[nodiscard]] inline std::string describe(std::string_view name, double value,
                                          std::string_view expected) {
  std::ostringstream os;
  os.precision(17);
  os << name << " = " << value << " is invalid: expected " << expected;
  return os.str();
}

[[nodiscard]] inline std::string require_positive(std::string_view name, double value) {
  if (value > 0 && std::isfinite(value)) return {};
  return describe(name, value, "a finite number > 0");
}

[[nodiscard]] inline std::string require_non_negative(std::string_view name, double value) {
  if (value >= 0 && std::isfinite(value)) return {};
  return describe(name, value, "a finite number >= 0");
}

}  // namespace vdem
