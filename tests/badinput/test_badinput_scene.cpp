// Bad input: each invalid scene, packing or output folder must stop with one vdem::Error
// naming the file (and line where the reader has one), the key, the value and what was expected,
// and the `vdem run` command must exit non-zero with that message — never a crash, never a silent
// default. The scenes are small files written into a fresh folder per test; the expected
// fragments below are written from the wording and the scene text, not from the reader.
// This file: the scene reader (files, TOML, keys, types, choices, values, geometry).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/error.hpp"
#include "sim/h5io.hpp"
#include "sim/run.hpp"
#include "sim/scene.hpp"
#include "tests/badinput/badinput.hpp"

namespace {

namespace fs = std::filesystem;
using namespace vdem::test::badinput;
using vdem::test::CliResult;
using vdem::test::expect_all;

// Positive control: the base scene runs, exits 0 and prints the critical-step report beside dt,
// so every failure below is caused by the one line each case changes.
TEST_F(BadInput, ValidSceneRuns) {
  const std::string p = write("scene.toml", kValid);
  const CliResult r = run_cli({"run", p, "--out", path("out")});
  EXPECT_EQ(r.status, 0) << r.output;
  expect_all(r.output, {"critical time step", "dt = 1.843e-05 s is", "of the dense limit"});
  EXPECT_TRUE(fs::exists(path("out/tiny.h5")));
}

TEST_F(BadInput, MissingSceneFile) {
  const std::string p = path("nope.toml");
  const CliResult r = run_cli({"run", p});
  EXPECT_EQ(r.status, 1) << r.output;
  expect_all(r.output, {"vdem: " + p, "does not exist"});
}

// A directory where the scene file should be: it exists, but it cannot be read as a file. (As
// root, a chmod 000 file is still readable, so a directory is the unreadable case here.) It fails
// with status 1 naming the path...
TEST_F(BadInput, UnreadableSceneFile) {
  fs::create_directories(path("dir.toml"));
  const CliResult r = run_cli({"run", path("dir.toml")});
  EXPECT_EQ(r.status, 1) << r.output;
  expect_all(r.output, {"vdem: " + path("dir.toml")});
}
// ...but for the wrong reason: the read of a directory fails silently, the text is empty, and the
// message is "dir.toml:1: particles is missing". Expected: that the file cannot be read.
// Fixed: parse_file refuses a non-regular file.
TEST_F(BadInput, UnreadableSceneFileSaysSo) {
  fs::create_directories(path("dir.toml"));
  const CliResult r = run_cli({"run", path("dir.toml")});
  expect_all(r.output, {path("dir.toml"), "cannot"});
}

// Found by this suite: a run without snapshots (no output.snapshot_every nor
// snapshot_indentations) completes, then fails in write_xdmf ("no snapshots") and exits 1.
// Expected: exit 0, no XDMF (or an empty one). Fixed: the sidecar is skipped.
TEST_F(BadInput, RunWithoutSnapshotsSucceeds) {
  const std::string p = write("scene.toml", replace_line(kValid, "snapshot_every", ""));
  const CliResult r = run_cli({"run", p, "--out", path("out")});
  EXPECT_EQ(r.status, 0) << r.output;
}

TEST_F(BadInput, MissingBaseFile) {
  const std::string msg = load_error("base = \"nope.toml\"\n" + kValid);
  expect_all(msg, {path("nope.toml"), "cannot open the scene file"});
}

TEST_F(BadInput, MalformedToml) {
  const std::string text = replace_line(kValid, "dt = ", "dt = 1.843e-5 s");
  const int line = line_of(text, "dt = ");
  expect_all(load_error(text),
             {path("scene.toml") + ":" + std::to_string(line) + ":", "malformed TOML"});
  const CliResult r = run_bad(text);
  expect_all(r.output, {"scene.toml:" + std::to_string(line), "malformed TOML"});
}

TEST_F(BadInput, DuplicateKeyIsMalformed) {
  const std::string text = replace_line(kValid, "dt = ", "dt = 1e-5\ndt = 2e-5");
  expect_all(load_error(text),
             {path("scene.toml") + ":" + std::to_string(line_of(text, "dt = ") + 1) + ":",
              "malformed TOML"});
}

TEST_F(BadInput, UnknownKey) {
  const std::string text = replace_line(kValid, "dt = ", "dtt = 1.843e-5\ndt = 1.843e-5");
  const std::string where = path("scene.toml") + ":" + std::to_string(line_of(text, "dtt"));
  expect_all(load_error(text), {where, "unknown key 'run.dtt'", "[run]"});
  expect_all(run_bad(text).output, {where, "unknown key 'run.dtt'"});
}

TEST_F(BadInput, UnknownTable) {
  const std::string text = kValid + "[contacts.particle_particle]\nk_normal = 1.0\n";
  expect_all(load_error(text), {path("scene.toml") + ":", "unknown key 'contacts'"});
}

TEST_F(BadInput, WrongType) {
  const std::string text = replace_line(kValid, "dt = ", "dt = \"small\"");
  const std::string where = path("scene.toml") + ":" + std::to_string(line_of(text, "dt = "));
  expect_all(load_error(text), {where, "run.dt = ", "small", "expected a finite number > 0"});
  expect_all(run_bad(text).output, {where, "run.dt", "expected a finite number > 0"});
}

TEST_F(BadInput, WrongTypeArray) {
  const std::string text = replace_line(kValid, "box = ", "box = [0.0, 0.0, 2.0]");
  expect_all(load_error(text), {path("scene.toml") + ":" + std::to_string(line_of(text, "box = ")),
                                "domain.box", "expected an array of 4 finite numbers"});
}

TEST_F(BadInput, WrongChoice) {
  const std::string text = replace_line(kValid, "dt = ", "dt = 1.843e-5\nintegrator = \"rk4\"");
  expect_all(load_error(text),
             {path("scene.toml") + ":" + std::to_string(line_of(text, "integrator")),
              "run.integrator", "rk4", "one of \"symplectic_euler\" \"velocity_verlet\" \"gear\""});
}

// A run without the energy ledger is compiled for velocity Verlet only: another integrator is
// refused at the key, naming both; a value that is not a bool is refused as one.
TEST_F(BadInput, EnergyLedgerOffNeedsVelocityVerlet) {
  std::string text = replace_line(kValid, "dt = ", "dt = 1.843e-5\nintegrator = \"gear\"");
  text = replace_line(text, "snapshot_every = ", "snapshot_every = 5e-4\nenergy_ledger = false");
  expect_all(load_error(text),
             {path("scene.toml") + ":" + std::to_string(line_of(text, "energy_ledger")),
              "output.energy_ledger = false", "run.integrator = \"gear\"", "velocity_verlet"});
  const std::string not_bool =
      replace_line(kValid, "snapshot_every = ", "snapshot_every = 5e-4\nenergy_ledger = \"no\"");
  expect_all(load_error(not_bool), {"output.energy_ledger", "expected true or false"});
  const std::string vv =
      replace_line(kValid, "snapshot_every = ", "snapshot_every = 5e-4\nenergy_ledger = false");
  const CliResult r = run_cli({"run", write("scene.toml", vv), "--out", path("out")});
  EXPECT_EQ(r.status, 0) << r.output;
  expect_all(r.output, {"no energy ledger (output.energy_ledger = false)"});
}

// A missing required value names the table's line (where it should have been).
TEST_F(BadInput, MissingRequiredValue) {
  const std::string text = replace_line(kValid, "dt = ", "");
  const std::string where = path("scene.toml") + ":" + std::to_string(line_of(text, "[run]"));
  expect_all(load_error(text), {where, "run.dt is missing", "expected a finite number > 0"});
  expect_all(run_bad(text).output, {"run.dt is missing"});
}

TEST_F(BadInput, MissingRequiredTable) {
  std::string text = replace_line(kValid, "[domain]", "");
  text = replace_line(text, "box = ", "");
  expect_all(load_error(text), {path("scene.toml"), "domain is missing", "[domain]"});
}

// The message must contain "KEY = VALUE" with VALUE the number written (the reader may print it
// with more digits: -0.2476 as -0.24759999999999999), compared as a number to 1e-12 relative.
void expect_key_value(const std::string& msg, const std::string& key, double value) {
  const std::string head = key + " = ";
  const auto at = msg.find(head);
  ASSERT_NE(at, std::string::npos) << "message: " << msg << "\nmissing: " << head;
  const double shown = std::strtod(msg.c_str() + at + head.size(), nullptr);
  if (std::isnan(value))
    EXPECT_TRUE(std::isnan(shown)) << msg;
  else if (std::isinf(value))
    EXPECT_EQ(shown, value) << msg;
  else
    EXPECT_NEAR(shown, value, 1e-12 * std::abs(value)) << msg;
}

struct ValueCase {
  const char* line_start;  // the line of kValid to replace
  const char* replacement;
  const char* key;       // the full key the message must name
  const char* value;     // the value as written
  const char* expected;  // what the message must say was expected
};

// Zero or negative radius, stiffness, density or dt; E_r < 1; negative friction; NaN.
TEST_F(BadInput, OutOfRangeValues) {
  const std::vector<ValueCase> cases = {
      {"radius = ", "radius = 0.0", "particles.list[0].radius", "0", "a finite number > 0"},
      {"radius = ", "radius = -0.05", "particles.list[0].radius", "-0.05", "a finite number > 0"},
      {"k_normal = ", "k_normal = 0.0", "contact.particle_particle.k_normal", "0",
       "a finite number > 0"},
      {"k_normal = ", "k_normal = -3000.0", "contact.particle_particle.k_normal", "-3000",
       "a finite number > 0"},
      {"k_tangential = ", "k_tangential = -1.0", "contact.particle_particle.k_tangential", "-1",
       "a finite number > 0"},
      {"density = ", "density = 0.0", "particles.density", "0", "a finite number > 0"},
      {"density = ", "density = -0.2476", "particles.density", "-0.2476", "a finite number > 0"},
      {"dt = ", "dt = 0.0", "run.dt", "0", "a finite number > 0"},
      {"dt = ", "dt = -1.843e-5", "run.dt", "-1.843e-05", "a finite number > 0"},
      {"dt = ", "dt = nan", "run.dt", "nan", "a finite number > 0"},
      {"dt = ", "dt = inf", "run.dt", "inf", "a finite number > 0"},
      {"unload_ratio = ", "unload_ratio = 0.5", "contact.particle_particle.unload_ratio", "0.5",
       "a finite number >= 1 (E_r)"},
      {"friction = ", "friction = -0.1", "contact.particle_particle.friction", "-0.1",
       "a finite number >= 0"},
      {"duration = ", "duration = -1.0", "run.duration", "-1", "a finite number >= 0"},
  };
  for (const ValueCase& c : cases) {
    SCOPED_TRACE(c.replacement);
    const std::string text = replace_line(kValid, c.line_start, c.replacement);
    const std::string where =
        path("scene.toml") + ":" + std::to_string(line_of(text, c.replacement));
    const std::string msg = load_error(text);
    expect_all(msg, {where + ": " + std::string(c.key) + " = ",
                     std::string("is invalid: expected ") + c.expected});
    expect_key_value(msg, c.key, std::strtod(c.value, nullptr));
  }
  // And the command line exits non-zero with the same sentence (one case per kind of check).
  for (const char* repl : {"radius = 0.0", "unload_ratio = 0.5", "friction = -0.1"}) {
    SCOPED_TRACE(repl);
    const std::string start = std::string(repl).substr(0, std::string(repl).find('=') + 2);
    expect_all(run_bad(replace_line(kValid, start, repl)).output, {"is invalid: expected"});
  }
}

// The normal law's keys: the choice itself, the dashpot's restitution, the other law's key, and
// one normal law for every contact.
TEST_F(BadInput, NormalLawKeys) {
  const std::string dashpot = "normal_law = \"linear_dashpot\"\nrestitution = ";
  std::string text = replace_line(kValid, "unload_ratio = ", dashpot + "1.5");
  std::string msg = load_error(text);
  expect_all(msg, {path("scene.toml") + ":" + std::to_string(line_of(text, "restitution = 1.5")),
                   "contact.particle_particle.restitution = 1.5",
                   "is invalid: expected a number in (0, 1] (e)"});
  text = replace_line(kValid, "unload_ratio = ", "normal_law = \"hertz\"");
  expect_all(load_error(text), {"contact.particle_particle.normal_law = 'hertz'",
                                "expected one of \"walton_braun\" \"linear_dashpot\""});
  text = replace_line(kValid, "k_normal = ", "k_normal = 3000.0\nnormal_law = \"linear_dashpot\"");
  expect_all(load_error(text), {"contact.particle_particle.unload_ratio = ",
                                "no unload_ratio with normal_law = \"linear_dashpot\""});
  text = replace_line(kValid, "unload_ratio = ", dashpot + "0.5") +
         "[contact.particle_wall]\nnormal_law = \"walton_braun\"\n";
  expect_all(load_error(text), {"contact.particle_wall.normal_law differs",
                                "expected one normal law for every contact of a scene"});
  // Valid: the dashpot between disks and, inherited, at the walls and the punch.
  const vdem::Scene s =
      vdem::parse_scene(replace_line(kValid, "unload_ratio = ", dashpot + "0.5"), "x.toml");
  EXPECT_EQ(s.particle_wall.normal_law, vdem::NormalLawKind::linear_dashpot);
  EXPECT_EQ(s.particle_punch.restitution, 0.5);
}

TEST_F(BadInput, WallLawInheritsButIsCheckedToo) {
  const std::string text = kValid + "[contact.particle_wall]\nfriction = -0.36\n";
  const std::string msg = load_error(text);
  expect_all(msg, {path("scene.toml") + ":" + std::to_string(line_of(text, "friction = -0.36")),
                   "expected a finite number >= 0"});
  expect_key_value(msg, "contact.particle_wall.friction", -0.36);
}

TEST_F(BadInput, ParticleOutsideDomain) {
  const std::string text = replace_line(kValid, "position = [0.7", "position = [2.5, 0.05]");
  const CliResult r = run_bad(text);
  expect_all(r.output, {path("scene.toml"), "particle 1 at (2.5, 0.05)",
                        "is outside domain.box [0, 0, 2, 2]"});
}

// 0.05 in of overlap between two disks of radius 0.05 in: far beyond 1 % of a radius.
TEST_F(BadInput, OverlappingInitialParticles) {
  const std::string text = replace_line(kValid, "position = [0.7", "position = [0.55, 0.05]");
  const CliResult r = run_bad(text);
  expect_all(r.output, {path("scene.toml"), "particles 0 and 1 overlap by 0.05",
                        "expected at most run.max_initial_overlap = 0.01 of the smaller radius",
                        "particles.packing"});
}

// The same overlap with run.max_initial_overlap raised past it (a squeezed start) runs; one
// beyond the raised limit names the limit set.
TEST_F(BadInput, MaxInitialOverlapIsTheLimit) {
  // 0.01 in of overlap: 0.2 of the radius.
  const std::string text = replace_line(kValid, "position = [0.7", "position = [0.59, 0.05]");
  const std::string ok =
      replace_line(text, "duration = ", "duration = 1e-3\nmax_initial_overlap = 0.3");
  const CliResult good = run_cli({"run", write("scene.toml", ok), "--out", path("out")});
  EXPECT_EQ(good.status, 0) << good.output;
  const std::string tight =
      replace_line(text, "duration = ", "duration = 1e-3\nmax_initial_overlap = 0.1");
  const CliResult r = run_bad(tight);
  expect_all(r.output, {"expected at most run.max_initial_overlap = 0.1 of the smaller radius"});
}

// --packing would replace an explicit list: an error, not a silent replacement.
TEST_F(BadInput, PackingOptionWithAnExplicitList) {
  const CliResult r = run_cli(
      {"run", write("scene.toml", kValid), "--out", path("out"), "--packing", path("bed.h5")});
  EXPECT_NE(r.status, 0);
  expect_all(r.output, {path("scene.toml"), "--packing", "[[particles.list]]",
                        "expected a scene with [particles.generate] or particles.packing"});
}

// Within the tolerance (0.5 % of a radius) the overlap is accepted: the check is a tolerance,
// not "any overlap".
TEST_F(BadInput, SmallInitialOverlapIsAccepted) {
  const std::string text = replace_line(kValid, "position = [0.7", "position = [0.59975, 0.05]");
  const std::string p = write("scene.toml", text);
  const vdem::Scene s = vdem::load_scene(p);
  EXPECT_NO_THROW((void)vdem::scene_particles(s, {}));
}

TEST_F(BadInput, PunchWiderThanBox) {
  const std::string text =
      kValid + "[punch]\nwidth = 3.0\nheight = 0.5\nvelocity = [0.0, -0.5]\nbottom = 0.2\n";
  const std::string where = path("scene.toml") + ":" + std::to_string(line_of(text, "width = "));
  expect_all(load_error(text), {where, "punch.width = 3.0", "a punch narrower than the box"});
  expect_all(run_bad(text).output, {"punch.width = 3.0", "narrower than the box"});
}

TEST_F(BadInput, PunchOutsideBox) {
  const std::string text = kValid +
                           "[punch]\nwidth = 0.4\ncentre_x = 1.9\nheight = 0.5\n"
                           "velocity = [0.0, -0.5]\nbottom = 0.2\n";
  const std::string msg = load_error(text);
  expect_all(msg, {path("scene.toml") + ":" + std::to_string(line_of(text, "centre_x")),
                   "inside the box"});
  expect_key_value(msg, "punch.centre_x", 1.9);
}

}  // namespace
