// vdem — the command line: run a scene, run the punch study, run the verification suite.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "kernels/version.hpp"
#include "verification/case.hpp"

namespace {

int verify(const std::string& filter, const std::string& csv, const std::string& json) {
  namespace vv = vdem::verification;
  const auto rows = vv::run_cases(filter);
  if (rows.empty()) {
    std::cerr << "vdem verify: no verification case matches '" << filter << "'.\n";
    return 2;
  }
  std::cout << vv::format_table(rows);
  auto write = [](const std::string& path, const std::string& text) {
    if (path.empty()) return;
    std::ofstream f(path);
    if (!(f << text)) throw std::runtime_error("cannot write '" + path + "'");
  };
  write(csv, vv::format_csv(rows));
  write(json, vv::format_json(rows));
  for (const auto& r : rows)
    if (!r.pass()) return 1;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vdem — verification-first discrete element kernels and the flat-punch study"};
  app.set_version_flag("--version", std::string("vdem ") + vdem::version());
  app.require_subcommand(1);

  auto* cmd_verify = app.add_subcommand("verify", "Run the analytic verification suite and print the table");
  std::string filter, csv, json;
  cmd_verify->add_option("--case", filter, "Only the cases whose name contains this text");
  cmd_verify->add_option("--csv", csv, "Also write the table as CSV to this file");
  cmd_verify->add_option("--json", json, "Also write the table as JSON to this file");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (cmd_verify->parsed()) return verify(filter, csv, json);
  } catch (const std::exception& e) {
    std::cerr << "vdem: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
