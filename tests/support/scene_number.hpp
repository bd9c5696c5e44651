// vdem tests — a number written into a scene's TOML text so that the reader gets its exact double
// back (17 significant digits).
#pragma once

#include <sstream>
#include <string>

namespace vdem::test {

inline std::string num(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

}  // namespace vdem::test
