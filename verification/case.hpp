// vdem — the verification suite's vocabulary. A case is a setup, an analytic target and a
// tolerance with its reason; running it yields rows `case | quantity | analytic | computed |
// error | tol | PASS/FAIL`.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace vdem::verification {

enum class ErrorKind { relative, absolute };

struct Row {
  std::string case_name;
  std::string quantity;
  double analytic = 0;
  double computed = 0;
  double error = 0;  // |computed - analytic|, divided by |analytic| when relative
  double tolerance = 0;
  ErrorKind kind = ErrorKind::relative;
  std::string reason;  // why this tolerance is the right one
  [[nodiscard]] bool pass() const { return error <= tolerance; }
};

// Build a row; a relative error falls back to absolute when the analytic value is zero.
[[nodiscard]] Row compare(std::string case_name, std::string quantity, double analytic,
                          double computed, double tolerance, std::string reason,
                          ErrorKind kind = ErrorKind::relative);

struct Case {
  std::string name;
  std::string description;
  std::function<std::vector<Row>()> run;
};

// Every case registers itself from its own translation unit.
std::vector<Case>& registry();
struct Register {
  explicit Register(Case c) { registry().push_back(std::move(c)); }
};

// Run the cases whose name contains `filter` (all when empty), in registration order sorted by
// name, and return their rows.
[[nodiscard]] std::vector<Row> run_cases(const std::string& filter = {});

// Output: an aligned table, CSV and JSON with the same columns.
std::string format_table(const std::vector<Row>& rows);
std::string format_csv(const std::vector<Row>& rows);
std::string format_json(const std::vector<Row>& rows);

}  // namespace vdem::verification
