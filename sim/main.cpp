// vdem — the command line: run a scene, run the punch study, run the verification suite.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "kernels/version.hpp"
#include "sim/error.hpp"
#include "sim/export.hpp"
#include "sim/run.hpp"
#include "sim/scene.hpp"
#include "sim/study.hpp"
#include "verification/case.hpp"

namespace {

int verify(const std::string& filter, const std::string& csv, const std::string& json) {
  namespace vv = vdem::verification;
  const auto rows = vv::run_cases(filter);
  if (rows.empty())
    throw vdem::Error("verify --case '" + filter +
                      "' matches no verification case (expected part of a name that vdem "
                      "verify lists)");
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

void machine_progress(const std::string& label, double t, double indentation, std::size_t step,
                      std::size_t total, double sps) {
  if (label == "deposition") return vdem::print_progress(label, t, indentation, step, total, sps);
  std::fprintf(stderr, "PROGRESS %.6g %.6g %zu %zu %.6g\n", t, indentation, step, total, sps);
}

int run(const std::string& scene_path, vdem::RunOptions o, bool machine) {
  vdem::install_stop_handlers();
  const vdem::Scene scene = vdem::load_scene(scene_path);
  if (o.verbosity > 0) o.progress = machine ? machine_progress : vdem::print_progress;
  const auto r = vdem::run_scene(scene, o);
  // A resumed run timed only the steps it ran itself.
  const std::size_t ran = r.steps - r.first_step;
  char balance[96] = "no energy ledger (output.energy_ledger = false)";
  if (r.energy_ledger)
    std::snprintf(balance, sizeof balance,
                  "energy residual %.3g lbf*in (%.2g of the energy turnover)", r.energy_residual,
                  r.energy_scale > 0 ? std::abs(r.energy_residual) / r.energy_scale : 0.0);
  std::printf(
      "%s: %zu particles, %zu steps in %.2f s (%.0f steps/s, %.1f ns per particle-step); "
      "max load %.4g lbf; %s; results %s\n",
      scene.name.c_str(), r.particles, ran, r.wall_time_s, r.steps_per_s,
      ran && r.particles ? 1e9 * r.wall_time_s / double(ran) / double(r.particles) : 0.0,
      r.max_load, balance, r.results.c_str());
  return 0;
}

// The first word that is not an option, when it names no command: CLI11 alone would only say
// that a subcommand is required.
std::string unknown_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return {};
  for (const CLI::App* sub : app.get_subcommands({}))
    if (sub->get_name() == argv[1]) return {};
  return argv[1];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vdem — verification-first discrete element kernels and the flat-punch study"};
  app.set_version_flag("--version", std::string("vdem ") + vdem::version());
  app.require_subcommand(1);

  auto* cmd_verify =
      app.add_subcommand("verify", "Run the analytic verification suite and print the table");
  std::string filter, csv, json;
  cmd_verify->add_option("--case", filter, "Only the cases whose name contains this text");
  cmd_verify->add_option("--csv", csv, "Also write the table as CSV to this file");
  cmd_verify->add_option("--json", json, "Also write the table as JSON to this file");

  auto* cmd_run =
      app.add_subcommand("run", "Run one scene file (deposition first if it generates particles)");
  std::string scene_path;
  vdem::RunOptions ro;
  cmd_run->add_option("SCENE", scene_path, "Scene file (TOML, see docs/scene_format.md)")
      ->required();
  cmd_run->add_option("--out", ro.output_folder,
                      "Results folder (default: the scene's output.folder)");
  cmd_run
      ->add_option("--threads", ro.threads,
                   "Threads (0 = all cores, at most 4096; default: the scene's run.threads)")
      ->check(CLI::Range(0, 4096));
  cmd_run->add_option("--packing", ro.packing,
                      "Start from this settled packing (HDF5) instead of the scene's particles");
  cmd_run->add_flag("--overwrite", ro.overwrite, "Replace finished results of the same name");
  cmd_run->add_flag("--resume", ro.resume,
                    "Continue an interrupted run from its last checkpoint (run.checkpoint_every)");
  cmd_run->add_flag("--continue", ro.extend,
                    "Extend the finished results of this scene from their final state to "
                    "--duration");
  cmd_run->add_option("--author", ro.author,
                      "Author recorded in the results (default: $VDEM_AUTHOR, else $USER)");
  cmd_run->add_option("--duration", ro.duration, "Simulated time [s] instead of run.duration")
      ->check(CLI::Validator(
          [](const std::string& v) {
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            return end != v.c_str() && *end == '\0' && std::isfinite(x) && x > 0
                       ? std::string()
                       : "'" + v + "' is not a finite number of seconds > 0";
          },
          "SECONDS > 0"));
  cmd_run
      ->add_option("--frame", ro.frame,
                   "With --packing RESULTS.h5: start from this snapshot (0 = first)")
      ->check(CLI::Range(0L, 1000000000L));
  bool machine = false;
  cmd_run
      ->add_flag("--machine-progress", machine, "Progress as PROGRESS lines (used by 'vdem study')")
      ->group("");
  cmd_run->add_flag("--allow-unstable-dt", ro.allow_unstable_dt,
                    "Run even when dt exceeds the safety fraction of the critical time step");
  bool quiet = false, verbose = false;
  auto* q = cmd_run->add_flag("-q,--quiet", quiet,
                              "Print only errors and the final summary line (no critical time "
                              "step report, no progress)");
  cmd_run
      ->add_flag("-v,--verbose", verbose,
                 "Also print the run's plan (particles, steps, models, output) and its neighbour "
                 "list statistics")
      ->excludes(q);

  auto* cmd_study = app.add_subcommand(
      "study",
      "The paper's punch study: N packings, the seven cases on each in parallel, figures, report");
  vdem::StudyOptions so;
  cmd_study->add_option("--scenes", so.scenes, "Folder of case files (every *.toml but base.toml)");
  cmd_study->add_option("--out", so.output, "Results folder (default: the scenes' output.folder)");
  cmd_study
      ->add_option("--jobs", so.jobs,
                   "Cases run at once (0 = all free cores, never more; at most 4096)")
      ->check(CLI::Range(0, 4096));
  cmd_study
      ->add_option("--seeds", so.seeds,
                   "Packings of the ensemble (seeds seed, seed + 1, ...; 1 for a quick look)")
      ->capture_default_str();
  cmd_study->add_option("--reading", so.reading,
                        "TOML overrides merged into every case (scenes/paper/readings/*.toml)");
  cmd_study->add_flag("--resume", so.resume,
                      "Finish an interrupted study: reuse finished cases, resume the others");
  cmd_study->add_flag("--overwrite", so.overwrite, "Run again cases whose finished results exist");
  bool no_figures = false;
  cmd_study->add_flag("--no-figures", no_figures, "Skip the figures and the report");

  auto* cmd_export = app.add_subcommand(
      "export", "Write the snapshots of a results file as a LAMMPS dump or extended XYZ (OVITO)");
  std::string export_in, export_out, export_format = "lammps-dump";
  long export_frame = -1;
  cmd_export->add_option("RESULTS", export_in, "Results file (HDF5) of a run")->required();
  cmd_export->add_option("--format", export_format, "lammps-dump (default) or xyz");
  cmd_export->add_option("--out", export_out,
                         "Output file (default: RESULTS with .dump or .xyz for .h5)");
  cmd_export->add_option("--frame", export_frame, "Only this snapshot (0 = first; default all)")
      ->check(CLI::Range(0L, 1000000000L));

  // Every error exits with status 1 and one line "vdem: <message>" (docs/scene_format.md); only
  // --help and --version print through CLI11 and exit 0.
  if (const std::string bad = unknown_command(app, argc, argv); !bad.empty()) {
    std::cerr << "vdem: unknown command '" << bad
              << "': expected one of verify, run, study, export (see vdem --help)\n";
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "vdem: " << e.what() << " (see vdem --help)\n";
    return 1;
  }
  ro.verbosity = quiet ? 0 : verbose ? 2 : 1;
  try {
    if (cmd_verify->parsed()) return verify(filter, csv, json);
    if (cmd_run->parsed()) return run(scene_path, ro, machine);
    if (cmd_export->parsed()) {
      const vdem::ExportFormat fmt = vdem::parse_export_format(export_format);
      if (export_out.empty())
        export_out = std::filesystem::path(export_in)
                         .replace_extension(fmt == vdem::ExportFormat::xyz ? ".xyz" : ".dump")
                         .string();
      const std::size_t k = vdem::export_results(export_in, export_out, fmt, export_frame);
      std::printf("%s: %zu snapshot(s) written to %s\n", export_in.c_str(), k, export_out.c_str());
      return 0;
    }
    if (cmd_study->parsed()) {
      so.figures = !no_figures;
      so.self = std::filesystem::canonical("/proc/self/exe").string();
      return vdem::run_study(so);
    }
  } catch (const std::exception& e) {
    std::cerr << "vdem: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
