// vdem — the simulation layer's error: one clear sentence naming the file, the key or line, the
// value and what was expected. The command line prints it and exits non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace vdem {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// "FILE: KEY = VALUE is invalid: expected EXPECTED" (file or key may be empty).
[[nodiscard]] std::string input_error(const std::string& file, const std::string& key,
                                      const std::string& value, const std::string& expected);
// A number as messages show it: six significant digits ("1.843e-05", "nan", "inf").
[[nodiscard]] std::string number_text(double v);

}  // namespace vdem
