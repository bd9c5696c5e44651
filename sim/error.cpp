#include "error.hpp"

#include <cstdio>

namespace vdem {

std::string input_error(const std::string& file, const std::string& key, const std::string& value,
                        const std::string& expected) {
  std::string s = file.empty() ? std::string() : file + ": ";
  if (!key.empty()) s += key + " = ";
  s += value + " is invalid: expected " + expected;
  return s;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace vdem
