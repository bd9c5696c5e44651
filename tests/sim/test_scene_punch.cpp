// The composed punch on a tiny bed (160 disks): what can be checked exactly or against a
// conservation law. One deposition and three punch runs are shared by the tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "integrators/velocity_verlet.hpp"
#include "sim/build.hpp"
#include "sim/export.hpp"
#include "sim/h5io.hpp"
#include "sim/run.hpp"

namespace vdem {
namespace {

namespace fs = std::filesystem;

struct Runs {
  fs::path dir;
  Scene scene;
  std::string packing;
  RunSummary one, two;  // 1 and 2 threads
};

const Runs& runs() {
  static const Runs r = [] {
    Runs x;
    x.dir = fs::temp_directory_path() / ("vdem-test-punch-" + std::to_string(::getpid()));
    fs::remove_all(x.dir);
    x.scene = load_scene(VDEM_TEST_SCENE);
    RunOptions o;
    o.output_folder = (x.dir / "t1").string();
    o.threads = 1;
    (void)scene_particles(x.scene, o, &x.packing);  // deposits once
    o.packing = x.packing;
    x.one = run_scene(x.scene, o);
    o.output_folder = (x.dir / "t2").string();
    o.threads = 2;
    x.two = run_scene(x.scene, o);
    return x;
  }();
  return r;
}

double weight_of(const Particles& p, double g) {
  double w = 0;
  for (double m : p.mass) w += m * g;
  return w;
}

// The settled bed is in equilibrium: the walls carry its weight. Residual = sum of m a, which the
// settle criterion (every |v| + |omega| R < 0.01 in/s) bounds only loosely: 0.5 % of the weight.
TEST(ScenePunch, SettledBedWallsCarryTheWeight) {
  const Runs& r = runs();
  RunOptions o;
  o.packing = r.packing;
  Scene s = r.scene;
  s.punch.reset();
  Particles p = scene_particles(s, o);
  const double weight = weight_of(p, 386.4);
  const std::size_t n = p.size();
  auto sim = build_simulation<NoRollingModel, NoRollingModel>(s, std::move(p));
  sim.compute_forces(0);
  ASSERT_GT(sim.import_history(packing_history(r.packing)),
            n / 2);  // a settled bed: > 1 contact per disk
  sim.compute_forces(0);
  const Vec2 walls = sim.wall_force_on_particles();
  EXPECT_NEAR(walls.y() / weight, 1.0, 5e-3);
  EXPECT_NEAR(walls.x() / weight, 0.0, 5e-3);
}

// The energy ledger closes: kinetic + potential + stored + dissipated - (start + punch work) is
// a small fraction of the energy turned over. Velocity Verlet's work accounting is first order
// in dt at contact changes; 1e-3 of the turnover leaves a factor ~5 above what this run shows.
TEST(ScenePunch, EnergyBalanceResidualIsSmall) {
  const Runs& r = runs();
  ASSERT_GT(r.one.energy_scale, 0);
  EXPECT_LT(std::abs(r.one.energy_residual) / r.one.energy_scale, 1e-3);
}

// The same run on 1 and 2 threads is bitwise identical (fixed gather and reduction order).
TEST(ScenePunch, ResultsAreBitwiseIndependentOfThreadCount) {
  const Runs& r = runs();
  const auto a = h5::Reader::open(r.one.results), b = h5::Reader::open(r.two.results);
  for (const char* field : {"position", "velocity", "omega", "rotation"}) {
    const auto fa = a.read_frame(std::string("/particles/disks/") + field,
                                 a.frames("/particles/disks/position") - 1);
    const auto fb = b.read_frame(std::string("/particles/disks/") + field,
                                 b.frames("/particles/disks/position") - 1);
    ASSERT_EQ(fa.data.size(), fb.data.size());
    for (std::size_t k = 0; k < fa.data.size(); ++k)
      ASSERT_EQ(fa.data[k], fb.data[k]) << field << " " << k;
  }
  const auto la = a.read_series("/observables/load"), lb = b.read_series("/observables/load");
  ASSERT_EQ(la.value.data, lb.value.data);
}

// The load curve: written every observation step, indentation = punch travel exactly, load never
// negative (a frictionless punch only pushes), and the file reads back the run's numbers.
TEST(ScenePunch, LoadCurveWrittenAndReadBack) {
  const Runs& r = runs();
  const auto f = h5::Reader::open(r.one.results);
  const auto load = f.read_series("/observables/load");
  const auto ind = f.read_series("/observables/indentation");
  ASSERT_EQ(load.step, ind.step);
  // Step 0, every `observe` steps, and the last step.
  const auto total = std::size_t(std::llround(r.scene.duration / r.scene.dt));
  const auto observe = std::size_t(std::llround(r.scene.output.observe_every / r.scene.dt));
  const std::size_t expected = 1 + total / observe + (total % observe != 0);
  EXPECT_EQ(load.step.size(), expected);
  double max_load = 0;
  for (std::size_t k = 0; k < ind.step.size(); ++k) {
    EXPECT_NEAR(ind.value.data[k], 0.5 * ind.time[k], 1e-12);  // 0.5 in/s, from rest at t = 0
    if (k) {
      EXPECT_GT(ind.value.data[k], ind.value.data[k - 1]);
    }
    EXPECT_GE(load.value.data[k], 0.0);
    max_load = std::max(max_load, load.value.data[k]);
  }
  EXPECT_LE(max_load, r.one.max_load);  // sampled series vs every step
  EXPECT_GT(max_load, 0.0);
  EXPECT_EQ(f.attribute_int("/", "steps"), std::int64_t(r.one.steps));
  EXPECT_EQ(f.attribute_string("/", "status"), "complete");
  const auto radius = f.read("/particles/disks/radius");
  EXPECT_EQ(radius.data, h5::read_packing(r.packing).radius);
}

// Regression against a stored result of this scene (load at fixed indentations). Granular runs
// are chaotic: other compilers or flags change the packing, so the tolerance is 5 % of the
// largest stored load; with this build's flags the agreement is exact.
TEST(ScenePunch, RegressionAgainstStoredLoadCurve) {
  const Runs& r = runs();
  const auto f = h5::Reader::open(r.one.results);
  const auto load = f.read_series("/observables/load");
  const auto ind = f.read_series("/observables/indentation");
  std::ifstream in(VDEM_TEST_REFERENCE);
  if (std::getenv("VDEM_WRITE_REFERENCE")) {
    std::ofstream out(VDEM_TEST_REFERENCE);
    out.precision(17);
    out << "indentation,load\n";
    for (std::size_t k = 0; k < ind.step.size(); k += 4)
      out << ind.value.data[k] << "," << load.value.data[k] << "\n";
    GTEST_SKIP() << "reference written";
  }
  ASSERT_TRUE(in) << "missing " << VDEM_TEST_REFERENCE;
  std::string line;
  std::getline(in, line);
  std::vector<std::pair<double, double>> ref;
  double scale = 0;
  while (std::getline(in, line)) {
    std::istringstream is(line);
    double a, b;
    char comma;
    is >> a >> comma >> b;
    ref.push_back({a, b});
    scale = std::max(scale, std::abs(b));
  }
  ASSERT_GT(ref.size(), 5u);
  for (std::size_t k = 0, m = 0; k < ind.step.size() && m < ref.size(); k += 4, ++m) {
    EXPECT_NEAR(ind.value.data[k], ref[m].first, 1e-12);
    EXPECT_NEAR(load.value.data[k], ref[m].second, 0.05 * scale)
        << "at indentation " << ref[m].first;
  }
}

// The build configuration a stored hash holds for: the results' bits depend on the compiler, its
// version and the instruction set it targets (FMA contraction, vector widths of the reductions).
std::string build_config() {
  std::ostringstream os;
#if defined(__clang__)
  os << "clang-" << __clang_major__ << "." << __clang_minor__;
#elif defined(__GNUC__)
  os << "gcc-" << __GNUC__ << "." << __GNUC_MINOR__;
#else
  os << "other";
#endif
#if defined(__FMA__)
  os << "+fma";
#endif
#if defined(__AVX512F__)
  os << "+avx512f";
#elif defined(__AVX2__)
  os << "+avx2";
#endif
  return os.str();
}

// FNV-1a over the bytes of every observable series (step, time, value) and of the last snapshot
// of position, velocity, omega and rotation, in name order.
std::uint64_t results_hash(const h5::Reader& f) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&h](const auto& values) {
    for (const auto& v : values) {
      unsigned char bytes[sizeof v];
      std::memcpy(bytes, &v, sizeof v);
      for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
    }
  };
  for (const auto& name : f.children("/observables")) {
    const auto s = f.read_series("/observables/" + name);
    add(s.step);
    add(s.time);
    add(s.value.data);
  }
  for (const char* field : {"position", "velocity", "omega", "rotation"}) {
    const std::string g = std::string("/particles/disks/") + field;
    add(f.read_frame(g, f.frames(g) - 1).data);
  }
  return h;
}

// A stored hash of the run's datasets: any change of the results' bits in this configuration
// (a refactoring that was meant to change nothing) fails here. Stored with the configuration it
// was made in; another compiler or instruction set skips (the thread-count and resume tests still
// compare bits within the build). VDEM_WRITE_REFERENCE=1 rewrites it.
TEST(ScenePunch, DatasetsHashAsStored) {
  const Runs& r = runs();
  const std::uint64_t got = results_hash(h5::Reader::open(r.one.results));
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(got));
  if (std::getenv("VDEM_WRITE_REFERENCE")) {
    std::ofstream(VDEM_TEST_HASH) << build_config() << " " << hex << "\n";
    GTEST_SKIP() << "hash written";
  }
  std::ifstream in(VDEM_TEST_HASH);
  ASSERT_TRUE(in) << "missing " << VDEM_TEST_HASH;
  std::string config, stored;
  in >> config >> stored;
  if (config != build_config())
    GTEST_SKIP() << "hash stored for " << config << ", this build is " << build_config();
  EXPECT_EQ(stored, hex) << "the tiny punch's datasets changed";
}

}  // namespace
}  // namespace vdem

namespace vdem {
namespace {

// Options of a one-thread run from the shared bed into r.dir / folder.
RunOptions one_thread(const Runs& r, const std::string& folder) {
  RunOptions o;
  o.packing = r.packing;
  o.threads = 1;
  o.output_folder = (r.dir / folder).string();
  return o;
}

// Two results files hold the same run: every series of the first, every snapshot frame, every
// contact frame bitwise equal. `series` is how many series and snapshot fields that makes at
// least (the first file's ledger may be the shorter one of output.energy_ledger = false).
void expect_same_results(const std::string& first, const std::string& second,
                         std::size_t series = 16) {
  const auto a = h5::Reader::open(first), b = h5::Reader::open(second);
  std::size_t compared = 0;
  for (const auto& name : a.children("/observables")) {
    const auto sa = a.read_series("/observables/" + name),
               sb = b.read_series("/observables/" + name);
    ASSERT_EQ(sa.step, sb.step) << name;
    ASSERT_EQ(sa.value.data, sb.value.data) << name;
    ++compared;
  }
  for (const char* f : {"position", "velocity", "omega", "rotation", "indentation"}) {
    const std::string g = std::string("/particles/disks/") + f;
    const auto sa = a.read_series(g), sb = b.read_series(g);
    ASSERT_EQ(sa.step, sb.step) << f;
    ASSERT_EQ(sa.value.data, sb.value.data) << f;
    ++compared;
  }
  EXPECT_EQ(a.read_int("/particles/disks/id/value").data,
            b.read_int("/particles/disks/id/value").data);
  // The contact network: every dataset of both connectivity elements, bit for bit (the unused
  // slots hold NaN, which == would call different).
  std::size_t contacts = 0;
  for (const char* g : {"/connectivity/contacts/", "/connectivity/boundary_contacts/"})
    for (const char* d : {"value", "step", "time", "count", "point", "normal", "normal_force",
                          "tangential_force"}) {
      const auto da = a.read(std::string(g) + d), db = b.read(std::string(g) + d);
      ASSERT_EQ(da.shape, db.shape) << g << d;
      ASSERT_EQ(0, std::memcmp(da.data.data(), db.data.data(), 8 * da.data.size())) << g << d;
      if (std::string(d) == "count")
        for (double c : da.data) contacts += std::size_t(c);
    }
  EXPECT_GT(contacts, 0u);
  EXPECT_GE(compared, series);  // 11+ ledger and load series, 5 snapshot fields
}

// Checkpoints every 0.01 s; a run stopped and resumed must give results bitwise equal to the
// same scene run without a stop: every series, every snapshot frame, every contact frame. Two
// stops: at step 1500 (after the checkpoint at step 1086), and at the checkpoint's own step, where
// the stop's final frame comes after the checkpoint and is not one the uninterrupted run has.
TEST(ScenePunch, ResumeFromCheckpointEqualsUninterruptedBitwise) {
  const Runs& r = runs();
  Scene s = r.scene;
  s.checkpoint_every = 0.01;
  RunOptions o = one_thread(r, "ck-full");
  const RunSummary full = run_scene(s, o);
  const auto checkpoint_step = std::size_t(std::llround(s.checkpoint_every / s.dt));
  for (const std::size_t stop : {std::size_t(1500), checkpoint_step}) {
    SCOPED_TRACE("stopped at step " + std::to_string(stop));
    const std::string folder = "ck-stopped-" + std::to_string(stop);
    o.output_folder = (r.dir / folder).string();
    o.resume = false;
    o.stop_after_step = stop;
    EXPECT_THROW((void)run_scene(s, o), Error);
    ASSERT_TRUE(fs::exists(r.dir / folder / "tiny-punch.checkpoint.h5"));
    o.stop_after_step = 0;
    o.resume = true;
    const RunSummary resumed = run_scene(s, o);
    EXPECT_FALSE(fs::exists(r.dir / folder / "tiny-punch.checkpoint.h5"));  // removed when done
    EXPECT_EQ(resumed.steps, full.steps);
    EXPECT_EQ(resumed.energy_residual, full.energy_residual);
    expect_same_results(full.results, resumed.results);
  }
}

}  // namespace
}  // namespace vdem

namespace vdem {
namespace {

// Writing checkpoints changes nothing: the run with a checkpoint every 0.0002 s (every 11 steps,
// 197 of them) is bitwise the run without (the one-thread run shared by the tests). Forcing a
// list rebuild at each checkpoint, as the runs once did, fails this (the loads differ);
// at one checkpoint in 0.01 s the tiny bed shows no difference, so the spacing is dense.
TEST(ScenePunch, CheckpointsChangeNothingBitwise) {
  const Runs& r = runs();
  Scene s = r.scene;
  s.checkpoint_every = 0.0002;
  RunOptions o = one_thread(r, "ck-invariance");
  const RunSummary with = run_scene(s, o);
  EXPECT_EQ(with.steps, r.one.steps);
  EXPECT_EQ(with.energy_residual, r.one.energy_residual);
  expect_same_results(r.one.results, with.results);
}

// The tiny scene with friction and rolling resistance at the walls and the punch too, so that
// every side books every mechanism; `extra` is appended to its [output] table (the last one).
Scene frictional_sides(const std::string& extra) {
  std::ifstream in(VDEM_TEST_SCENE);
  std::stringstream text;
  text << in.rdbuf();
  std::string t = text.str();
  const std::string walls = "[contact.particle_wall]\nfriction = 0.0\n";
  const auto at = t.find(walls);
  EXPECT_NE(at, std::string::npos) << "the scene's wall law moved";
  t.replace(at, walls.size(),
            "[contact.particle_wall]\nfriction = 0.3\nk_rolling = 20.0\nrolling_friction = 0.1\n");
  const std::string contact = "[contact.particle_particle]\n";
  t.replace(t.find(contact), 0, "[contact]\nrolling_at_walls = true\n");
  return parse_scene(t + extra, VDEM_TEST_SCENE);
}

// Without the energy ledger the same laws run without their loss bookkeeping: the trajectory
// (every snapshot's positions, velocities, spins and rotations, the contact network, the load
// series) and the energy series it keeps are the ledger run's, bit for bit. The ledger run's
// losses of each mechanism are positive, so the bookkeeping skipped is not nothing; the file
// without it says so and has no series by mechanism and no residual.
TEST(ScenePunch, RunWithoutEnergyLedgerIsTheSameTrajectoryBitwise) {
  const Runs& r = runs();
  const Scene with = frictional_sides("");
  const Scene without = frictional_sides("energy_ledger = false\n");
  ASSERT_TRUE(with.output.energy_ledger);
  ASSERT_FALSE(without.output.energy_ledger);
  const RunSummary on = run_scene(with, one_thread(r, "ledger-on"));
  const RunSummary off = run_scene(without, one_thread(r, "ledger-off"));
  EXPECT_TRUE(on.energy_ledger);
  EXPECT_FALSE(off.energy_ledger);
  ASSERT_EQ(on.steps, off.steps);
  EXPECT_EQ(on.max_load, off.max_load);
  ASSERT_GT(on.max_load, 0);
  // load, indentation, kinetic, potential, work_punch, work_walls; 5 snapshot fields.
  expect_same_results(off.results, on.results, 11);
  const auto a = h5::Reader::open(on.results), b = h5::Reader::open(off.results);
  EXPECT_EQ(a.attribute_string("/", "energy_ledger"), "by mechanism");
  EXPECT_EQ(b.attribute_string("/", "energy_ledger"), "off");
  EXPECT_TRUE(a.has_attribute("/", "energy_residual"));
  EXPECT_FALSE(b.has_attribute("/", "energy_residual"));
  EXPECT_FALSE(b.has_attribute("/", "energy_scale"));
  for (const char* name :
       {"stored_normal", "stored_tangential", "stored_rolling", "dissipated_normal",
        "dissipated_sliding", "dissipated_rolling", "residual"}) {
    const std::string path = std::string("/observables/") + name;
    EXPECT_TRUE(a.exists(path)) << name;
    EXPECT_FALSE(b.exists(path)) << name;
  }
  for (const char* name : {"dissipated_normal", "dissipated_sliding", "dissipated_rolling"})
    EXPECT_GT(a.read_series(std::string("/observables/") + name).value.data.back(), 0) << name;
  EXPECT_GT(b.read_series("/observables/work_punch").value.data.back(), 0);
  // The ledger run closes its balance as the plain scene's does (the sides' new losses booked).
  ASSERT_GT(on.energy_scale, 0);
  EXPECT_LT(std::abs(on.energy_residual) / on.energy_scale, 1e-3);
}

// A finished run of half the duration, extended with --continue, is bitwise the full run. The
// half run ends at step 1085, off the observation grid (every 27 steps), so its final
// observation must not be carried over.
TEST(ScenePunch, ContinueAFinishedRunEqualsOneLongerRunBitwise) {
  const Runs& r = runs();
  RunOptions o = one_thread(r, "continued");
  o.duration = r.scene.duration / 2;
  const RunSummary half = run_scene(r.scene, o);
  ASSERT_LT(half.steps, r.one.steps);
  ASSERT_NE(half.steps % 27, 0u);
  o.duration = 0;
  EXPECT_THROW((void)run_scene(r.scene, o), Error);  // finished: refused without --continue
  o.extend = true;
  const RunSummary full = run_scene(r.scene, o);
  EXPECT_EQ(full.steps, r.one.steps);
  EXPECT_EQ(full.energy_residual, r.one.energy_residual);
  expect_same_results(r.one.results, full.results);
  o.duration = r.scene.duration / 2;  // shorter than what is there: refused, naming it
  try {
    (void)run_scene(r.scene, o);
    ADD_FAILURE() << "a --continue to a shorter duration was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("longer --duration"), std::string::npos) << e.what();
  }
}

// Any snapshot of a results file starts a new run: its particles are that frame's, bitwise; the
// final frame (the run's end state) also brings the contact springs of /restart.
TEST(ScenePunch, PackingFromAResultsFrame) {
  const Runs& r = runs();
  const auto file = h5::Reader::open(r.one.results);
  const std::size_t frames = file.frames("/particles/disks/position");
  ASSERT_GE(frames, 2u);
  RunOptions o;
  o.packing = r.one.results;
  for (std::size_t k : {std::size_t(0), frames - 1}) {
    o.frame = long(k);
    const Particles p = scene_particles(r.scene, o);
    const auto pos = file.read_frame("/particles/disks/position", k);
    const auto vel = file.read_frame("/particles/disks/velocity", k);
    ASSERT_EQ(pos.data.size(), 2 * p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(p.x[i], pos.data[2 * i]) << "frame " << k << " particle " << i;
      ASSERT_EQ(p.y[i], pos.data[2 * i + 1]);
      ASSERT_EQ(p.vx[i], vel.data[2 * i]);
      ASSERT_EQ(p.vy[i], vel.data[2 * i + 1]);
    }
  }
  o.frame = long(frames);
  EXPECT_THROW((void)scene_particles(r.scene, o), Error);
  o.frame = 0;
  o.packing.clear();
  EXPECT_THROW((void)scene_particles(r.scene, o), Error);  // --frame without --packing
}

}  // namespace
}  // namespace vdem
namespace vdem {
namespace {

// The LAMMPS dump and extended-XYZ exports, parsed back here as a reader of each documented
// format would: every snapshot's step, count and per-disk id, position, velocity, radius, spin
// and rotation equal the HDF5 values bitwise (17 significant digits round-trip a double).
TEST(ScenePunch, ExportsReadBackBitwise) {
  const Runs& r = runs();
  const auto file = h5::Reader::open(r.one.results);
  const std::size_t frames = file.frames("/particles/disks/position");
  const auto steps = file.read_int("/particles/disks/position/step").data;
  const auto radius = file.read("/particles/disks/radius").data;
  for (const char* fmt : {"lammps-dump", "xyz"}) {
    const fs::path out = r.dir / (std::string("export.") + fmt);
    ASSERT_EQ(export_results(r.one.results, out.string(), parse_export_format(fmt)), frames);
    std::ifstream in(out);
    std::string line;
    for (std::size_t k = 0; k < frames; ++k) {
      const auto pos = file.read_frame("/particles/disks/position", k).data;
      const auto vel = file.read_frame("/particles/disks/velocity", k).data;
      const auto omega = file.read_frame("/particles/disks/omega", k).data;
      const auto rot = file.read_frame("/particles/disks/rotation", k).data;
      const auto id = file.read_frame("/particles/disks/id", k).data;
      std::size_t n = 0;
      if (std::string(fmt) == "lammps-dump") {
        std::getline(in, line);
        ASSERT_EQ(line, "ITEM: TIMESTEP");
        std::getline(in, line);
        EXPECT_EQ(std::stoll(line), steps[k]);
        std::getline(in, line);
        ASSERT_EQ(line, "ITEM: NUMBER OF ATOMS");
        std::getline(in, line);
        n = std::stoul(line);
        std::getline(in, line);
        ASSERT_EQ(line.rfind("ITEM: BOX BOUNDS", 0), 0u);
        for (int b = 0; b < 3; ++b) std::getline(in, line);
        std::getline(in, line);
        ASSERT_EQ(line, "ITEM: ATOMS id type x y z vx vy vz radius omegaz rotation");
      } else {
        std::getline(in, line);
        n = std::stoul(line);
        std::getline(in, line);
        EXPECT_NE(line.find("step=" + std::to_string(steps[k])), std::string::npos) << line;
      }
      ASSERT_EQ(n, radius.size());
      for (std::size_t i = 0; i < n; ++i) {
        std::getline(in, line);
        std::istringstream is(line);
        std::string species;
        long long pid = 0, type = 0;
        double x, y, z, vx, vy, vz, rad, w, a;
        if (std::string(fmt) == "lammps-dump") {
          is >> pid >> type >> x >> y >> z >> vx >> vy >> vz >> rad >> w >> a;
          --pid;  // LAMMPS ids start at 1
        } else {
          is >> species >> x >> y >> z >> pid >> vx >> vy >> vz >> rad >> w >> a;
        }
        ASSERT_TRUE(is) << fmt << " line " << line;
        EXPECT_EQ(double(pid), id[i]);
        EXPECT_EQ(x, pos[2 * i]);
        EXPECT_EQ(y, pos[2 * i + 1]);
        EXPECT_EQ(vx, vel[2 * i]);
        EXPECT_EQ(vy, vel[2 * i + 1]);
        EXPECT_EQ(rad, radius[i]);
        EXPECT_EQ(w, omega[i]);
        EXPECT_EQ(a, rot[i]);
        EXPECT_EQ(z, 0.0);
        EXPECT_EQ(vz, 0.0);
      }
    }
    EXPECT_FALSE(std::getline(in, line)) << "trailing text in the " << fmt << " export";
  }
  EXPECT_THROW((void)parse_export_format("pdb"), Error);
}

}  // namespace
}  // namespace vdem
