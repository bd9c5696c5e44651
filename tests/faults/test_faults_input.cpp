// Faults, tried as an adversary would: every case below once crashed vdem, lost or corrupted its
// results, or was accepted silently. Each test runs the real `vdem` command and asserts its exit
// status, its message (file, key, value, what was expected, or the cause of an I/O failure) and
// that every file it left reads back: a finished file complete, a ".part" with the status that
// says why it stopped.
// This file: the command line, the scene checks and physics once accepted silently.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/error.hpp"
#include "sim/h5io.hpp"
#include "sim/run.hpp"
#include "sim/scene.hpp"
#include "tests/faults/faults.hpp"

namespace {

using namespace vdem::test::faults;
using vdem::test::CliResult;
using vdem::test::expect_all;

// ------------------------------------------------------------------------------------------------
// The command line: every error exits 1 with one "vdem: " line naming what was wrong.

TEST_F(Faults, CommandLineErrorsExitOne) {
  expect_error(vdem_cli({}), {"A subcommand is required"});
  expect_error(vdem_cli({"bogus"}), {"unknown command 'bogus'", "verify, run, study"});
  expect_error(vdem_cli({"run"}), {"SCENE is required"});
  expect_error(vdem_cli({"run", "x.toml", "--nope"}), {"--nope"});
  expect_error(vdem::test::run_command(VDEM_CLI, {"run", "x.toml", "--threads", "abc"}),
               {"--threads", "abc"});
  expect_error(vdem::test::run_command(VDEM_CLI, {"run", "x.toml", "--threads", "-7"}),
               {"--threads", "-7", "0 to 4096"});
  expect_error(vdem::test::run_command(VDEM_CLI, {"run", "x.toml", "--threads", "100000"}),
               {"--threads", "100000", "0 to 4096"});
  expect_error(vdem_cli({"study", "--jobs", "-1"}), {"--jobs", "-1", "0 to 4096"});
  expect_error(vdem_cli({"study", "--jobs", ""}), {"--jobs", "0 to 4096"});
  expect_error(vdem_cli({"run", "x.toml", "--quiet", "--verbose"}), {"--quiet", "--verbose"});
  // A --case that matches nothing is an error like any other (it once exited 2 without "vdem:").
  expect_error(vdem_cli({"verify", "--case", "no_such_case"}),
               {"verify --case 'no_such_case' matches no verification case"});
  // A negative --frame once meant "every snapshot" for export and "not a results file" for run.
  expect_error(vdem_cli({"export", "x.h5", "--frame", "-5"}),
               {"--frame", "-5", "not in range 0 to 1000000000"});
  expect_error(vdem_cli({"run", "x.toml", "--frame", "-2"}),
               {"--frame", "-2", "not in range 0 to 1000000000"});
  // --help and --version are not errors.
  EXPECT_EQ(vdem_cli({"--help"}).status, 0);
  const CliResult v = vdem_cli({"--version"});
  EXPECT_EQ(v.status, 0);
  EXPECT_EQ(v.output.rfind("vdem ", 0), 0u) << v.output;
}

// --quiet keeps only the summary line; the default prints the report and units with progress.
TEST_F(Faults, QuietPrintsOnlyTheSummary) {
  const CliResult q = run_scene(kValid, {"--quiet"});
  EXPECT_EQ(q.status, 0) << q.output;
  EXPECT_EQ(q.output.find("critical time step"), std::string::npos) << q.output;
  expect_all(q.output, {"tiny: 2 particles, 54 steps", "max load 0 lbf", "lbf*in"});
  EXPECT_EQ(std::count(q.output.begin(), q.output.end(), '\n'), 1) << q.output;
  expect_complete(path("out/tiny.h5"));
  // The same case again without --overwrite: refused, with the ways out named (the message once
  // said only "ask for overwrite"), and the finished file untouched.
  expect_error(run_scene(kValid, {"--quiet"}),
               {"tiny.h5' already exists (a finished run): refusing to overwrite it",
                "vdem run --overwrite, or output.overwrite = true"});
  expect_complete(path("out/tiny.h5"));
  const CliResult v = run_scene(kValid, {"--verbose", "--overwrite"});
  EXPECT_EQ(v.status, 0) << v.output;
  expect_all(v.output, {"critical time step", "plan: 2 particles, 54 steps of dt = 1.843e-05 s",
                        "neighbour lists:"});
}

// ------------------------------------------------------------------------------------------------
// Scene values accepted silently before.

// A case name is the results file's name: nothing that leaves --out, hides the file or is empty.
TEST_F(Faults, CaseNamesArePlainFileNames) {
  for (const std::string name : {"../x", "/abs/path", "", ".hidden", "a/b", "tab\there"}) {
    SCOPED_TRACE(name);
    std::string quoted = name == "tab\there" ? "\"tab\\there\"" : "\"" + name + "\"";
    const CliResult r = run_scene(replaced(kValid, "name = \"tiny\"", "name = " + quoted));
    expect_error(r, {"scene.toml:1: name = ", "expected a plain file name"});
    EXPECT_FALSE(fs::exists(path("out"))) << "nothing may be written for a refused scene";
    EXPECT_FALSE(fs::exists(path("x.h5.part")));
    EXPECT_FALSE(fs::exists("/abs/path.h5.part"));
  }
}

// nan and inf are never accepted; before, they also made the valid target's snapshot vanish.
TEST_F(Faults, SnapshotIndentationsMustBeFinite) {
  const std::string text =
      replaced(kValid, "snapshot_every = 5e-4", "snapshot_indentations = [nan, inf, 0.01]");
  expect_error(run_scene(text), {"output.snapshot_indentations = [nan, inf, 0.01] is invalid",
                                 "expected an array of finite numbers"});
}

// duration / dt: 1e15 steps is refused with the count; 1e-300 once overflowed to 2^63 steps.
TEST_F(Faults, StepCountHasAMaximum) {
  expect_error(run_scene(replaced(replaced(kValid, "dt = 1.843e-5", "dt = 1e-12"),
                                  "duration = 1e-3", "duration = 1000")),
               {"scene.toml:22: run.duration = 1000 is invalid", "at most 1e+10 steps",
                "it is 1e+15 steps"});
  expect_error(run_scene(replaced(kValid, "dt = 1.843e-5", "dt = 1e-300")),
               {"run.duration = 0.001 is invalid", "it is 1e+297 steps"});
}

// --duration replaces run.duration only with a duration the scene's would pass: nan, a negative
// or zero value and infinity were once taken as "none given" (the scene's duration ran), and 1e300
// ran on without end. By hand: 0.002 / 1.843e-5 = 108.5, so llround gives 109 steps.
TEST_F(Faults, DurationOptionIsChecked) {
  for (const std::string bad : {"nan", "-1", "0", "inf", "abc"}) {
    SCOPED_TRACE(bad);
    expect_error(run_scene(kValid, {"--duration", bad}),
                 {"--duration", "'" + bad + "' is not a finite number of seconds > 0"});
  }
  expect_error(run_scene(kValid, {"--duration", "1e300"}),
               {"--duration 1e+300 is invalid", "at most 1e+10 steps of run.dt = 1.843e-05 s"});
  EXPECT_FALSE(fs::exists(path("out/tiny.h5.part"))) << "nothing may be written when refused";
  const CliResult ok = run_scene(kValid, {"--duration", "0.002", "--quiet"});
  EXPECT_EQ(ok.status, 0) << ok.output;
  expect_all(ok.output, {"tiny: 2 particles, 109 steps in"});
  expect_complete(path("out/tiny.h5"));
}

// A [particles.generate] of 0 disks names its key; one the region cannot hold is refused before
// anything is allocated for it. The bound, by hand: radius 0.05, gap 0.02 R = 0.001, pitch
// 0.101; the region [0, 0, 1, 1] has floor(1 / 0.101) = 9 rows of floor(1 / 0.101) = 9 disks.
TEST_F(Faults, GeneratedCountIsCheckedFirst) {
  auto with = [](const std::string& count) { return generated_scene(count, "1.843e-5"); };
  expect_error(run_scene(with("0")), {"scene.toml:5: particles.generate.count = 0 is invalid",
                                      "expected an integer between 1 and 100000000"});
  // A negative count and 1e8 (a float in TOML) get the same expectation, not "an integer >= 0".
  expect_error(run_scene(with("-3")), {"count = -3 is invalid", "between 1 and 100000000"});
  expect_error(run_scene(with("1e8")), {"count = 100000000.0 is invalid",
                                        "between 1 and 100000000 (no decimal point or exponent)"});
  expect_all(load_error(write("82.toml", with("82"))),
             {"82.toml:5: particles.generate.count = 82 is invalid", "at most 81 disks"});
  (void)vdem::load_scene(write("81.toml", with("81")));  // exactly full: accepted
  // 1e8 disks in a region of 81: refused at once (it once allocated 3.9 GB first).
  const auto start = std::chrono::steady_clock::now();
  expect_error(run_scene(with("100000000")), {"count = 100000000 is invalid", "at most 81"});
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));
}

// An empty list is refused at its key, and leaves nothing that would block the next run.
TEST_F(Faults, EmptyParticleListIsRefused) {
  std::string text = replaced(kValid,
                              "[[particles.list]]\nposition = [0.5, 0.05]\nradius = 0.05\n"
                              "[[particles.list]]\nposition = [0.7, 0.05]\nradius = 0.05\n",
                              "list = []\n");
  expect_error(run_scene(text),
               {"scene.toml:4: particles.list = [] is invalid", "at least one [[particles.list]]"});
  EXPECT_FALSE(fs::exists(path("out/tiny.h5.part")));
}

// Errors in a scene built on `base =` keep their file and line, in the case file and the base.
TEST_F(Faults, BaseScenesKeepLineNumbers) {
  write("base.toml", kValid);
  const std::string typo =
      load_error(write("case.toml", "base = \"base.toml\"\nname = \"c\"\n[run]\ndtt = 1\n"));
  expect_all(typo, {path("case.toml") + ":4: unknown key 'run.dtt'"});
  const std::string value =
      load_error(write("case2.toml", "base = \"base.toml\"\n[run]\ndt = -1.0\n"));
  expect_all(value, {path("case2.toml") + ":3: run.dt = -1.0 is invalid"});
  write("bad_base.toml", replaced(kValid, "friction = 0.1", "friction = -0.1"));
  const std::string in_base =
      load_error(write("case3.toml", "base = \"bad_base.toml\"\n[run]\ndt = 1.843e-5\n"));
  expect_all(in_base, {path("bad_base.toml") + ":19: contact.particle_particle.friction = -0.1"});
}

// ------------------------------------------------------------------------------------------------
// Physics accepted silently before.

// Two disks of radius 0.05 side by side at y = 1, x = 0.5 and 1.0, with velocities (+v, 0) and
// (vb, 0); no walls near them.
std::string moving_pair(double va, double vb) {
  std::string text = replaced(
      kValid, "position = [0.5, 0.05]\nradius = 0.05\n",
      "position = [0.5, 1.0]\nradius = 0.05\nvelocity = [" + std::to_string(va) + ", 0.0]\n");
  return replaced(
      text, "position = [0.7, 0.05]\nradius = 0.05\n",
      "position = [1.0, 1.0]\nradius = 0.05\nvelocity = [" + std::to_string(vb) + ", 0.0]\n");
}

// The tunnelling guard: a pair closing by more than max_overlap_fraction (0.5) of the smaller
// radius in one step is refused. By hand: the limit speed of a disk is 0.5 R / (2 dt) =
// 0.025 / 3.686e-5 = 678.2 in/s. Crossing at 2e4 in/s (once unnoticed: they passed through each
// other) and 1.1 times the limit are refused; 0.9 times the limit runs (side by side, apart).
TEST_F(Faults, TunnellingIsRefused) {
  const double limit = 0.5 * 0.05 / (2 * 1.843e-5);
  const CliResult r = run_scene(moving_pair(1e4, -1e4));
  expect_error(r, {"tunnelling at step 1", "particle id", "beyond max_overlap_fraction = 0.5",
                   "pass through each other unseen"});
  EXPECT_FALSE(fs::exists(path("out/tiny.h5.part")));  // refused before the results file
  // The dt it suggests is the one at which this speed is exactly at the limit.
  const auto at = r.output.find("expected dt <= ");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_NEAR(std::strtod(r.output.c_str() + at + 15, nullptr), 0.5 * 0.05 / (2 * 1e4), 1e-9);
  expect_error(run_scene(moving_pair(1.1 * limit, 1.1 * limit)), {"tunnelling at step 1"});
  const CliResult ok = run_scene(moving_pair(0.9 * limit, 0.9 * limit), {"--quiet"});
  EXPECT_EQ(ok.status, 0) << ok.output;
  expect_complete(path("out/tiny.h5"));
}

// A disk placed 80 % into the floor is an input mistake, refused before the first step.
TEST_F(Faults, InitialWallOverlapIsRefused) {
  const std::string text = replaced(kValid, "position = [0.5, 0.05]", "position = [0.5, 0.01]");
  expect_error(run_scene(text), {"particle 0 overlaps walls[0] by 0.04 (0.8 of its radius 0.05)",
                                 "expected at most 0.01"});
  EXPECT_FALSE(fs::exists(path("out/tiny.h5.part")));
}

// The deposition gets the run's dt check, and says it is the deposition's.
TEST_F(Faults, DepositionDtIsChecked) {
  expect_error(run_scene(generated_scene("20", "1e-3")),
               {"run.dt (the deposition's dt) = 0.001 s exceeds dt_safety (0.3)"});
  expect_error(run_scene(generated_scene("20", "1.843e-5") + "[deposition]\ndt = 1e-3\n"),
               {"deposition.dt = 0.001 s exceeds dt_safety (0.3)"});
  EXPECT_TRUE(fs::is_empty(path("out"))) << "no packing may be written";
}

}  // namespace
