#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "case.hpp"

namespace vdem::verification {

std::vector<Case>& registry() {
  static std::vector<Case> cases;
  return cases;
}

Row compare(std::string case_name, std::string quantity, double analytic, double computed,
            double tolerance, std::string reason, ErrorKind kind) {
  Row r{std::move(case_name), std::move(quantity), analytic, computed, 0, tolerance, kind,
        std::move(reason)};
  const double diff = std::abs(computed - analytic);
  if (kind == ErrorKind::relative && analytic != 0) {
    r.error = diff / std::abs(analytic);
  } else {
    r.kind = ErrorKind::absolute;
    r.error = diff;
  }
  if (!std::isfinite(r.error)) r.error = INFINITY;  // NaN never passes
  return r;
}

std::vector<Row> run_cases(const std::string& filter) {
  std::vector<const Case*> chosen;
  for (const Case& c : registry())
    if (filter.empty() || c.name.find(filter) != std::string::npos) chosen.push_back(&c);
  std::sort(chosen.begin(), chosen.end(), [](auto* a, auto* b) { return a->name < b->name; });
  std::vector<Row> rows;
  for (const Case* c : chosen) {
    auto part = c->run();
    rows.insert(rows.end(), part.begin(), part.end());
  }
  return rows;
}

namespace {
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o;
}
}  // namespace

std::string format_table(const std::vector<Row>& rows) {
  std::size_t wc = 4, wq = 8;
  for (const Row& r : rows) {
    wc = std::max(wc, r.case_name.size());
    wq = std::max(wq, r.quantity.size());
  }
  std::ostringstream os;
  auto line = [&](const std::string& c, const std::string& q, const std::string& a,
                  const std::string& v, const std::string& e, const std::string& t,
                  const std::string& s) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%-*s | %-*s | %13s | %13s | %10s | %10s | %s\n", int(wc),
                  c.c_str(), int(wq), q.c_str(), a.c_str(), v.c_str(), e.c_str(), t.c_str(),
                  s.c_str());
    os << buf;
  };
  line("case", "quantity", "analytic", "computed", "error", "tol", "result");
  std::size_t passed = 0;
  for (const Row& r : rows) {
    passed += r.pass();
    line(r.case_name, r.quantity, num(r.analytic), num(r.computed),
         num(r.error) + (r.kind == ErrorKind::relative ? " r" : " a"), num(r.tolerance),
         r.pass() ? "PASS" : "FAIL");
  }
  os << passed << " passed, " << rows.size() - passed << " failed\n";
  return os.str();
}

std::string format_csv(const std::vector<Row>& rows) {
  std::ostringstream os;
  os.precision(17);
  os << "case,quantity,analytic,computed,error,error_kind,tolerance,result,reason\n";
  for (const Row& r : rows)
    os << r.case_name << ',' << r.quantity << ',' << r.analytic << ',' << r.computed << ','
       << r.error << ',' << (r.kind == ErrorKind::relative ? "relative" : "absolute") << ','
       << r.tolerance << ',' << (r.pass() ? "PASS" : "FAIL") << ",\"" << r.reason << "\"\n";
  return os.str();
}

std::string format_json(const std::vector<Row>& rows) {
  std::ostringstream os;
  os.precision(17);
  os << "[\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row& r = rows[k];
    os << "  {\"case\": \"" << json_escape(r.case_name) << "\", \"quantity\": \""
       << json_escape(r.quantity) << "\", \"analytic\": " << r.analytic
       << ", \"computed\": " << r.computed << ", \"error\": " << r.error << ", \"error_kind\": \""
       << (r.kind == ErrorKind::relative ? "relative" : "absolute")
       << "\", \"tolerance\": " << r.tolerance << ", \"pass\": " << (r.pass() ? "true" : "false")
       << ", \"reason\": \"" << json_escape(r.reason) << "\"}" << (k + 1 < rows.size() ? "," : "")
       << "\n";
  }
  os << "]\n";
  return os.str();
}

}  // namespace vdem::verification
