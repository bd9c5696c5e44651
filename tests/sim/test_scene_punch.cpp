// The composed punch on a tiny bed (160 disks): what can be checked exactly or against a
// conservation law. One deposition and three punch runs are shared by the tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "integrators/velocity_verlet.hpp"
#include "sim/build.hpp"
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

}  // namespace
}  // namespace vdem

namespace vdem {
namespace {

// Checkpoints every 0.01 s; a run stopped at step 1500 (after the checkpoint at step 1086) and
// resumed must give results bitwise equal to the same scene run without a stop: every series,
// every snapshot frame, every contact frame.
TEST(ScenePunch, ResumeFromCheckpointEqualsUninterruptedBitwise) {
  const Runs& r = runs();
  Scene s = r.scene;
  s.checkpoint_every = 0.01;
  RunOptions o;
  o.packing = r.packing;
  o.threads = 1;
  o.output_folder = (r.dir / "ck-full").string();
  const RunSummary full = run_scene(s, o);
  o.output_folder = (r.dir / "ck-stopped").string();
  o.stop_after_step = 1500;
  EXPECT_THROW((void)run_scene(s, o), Error);
  ASSERT_TRUE(fs::exists(r.dir / "ck-stopped" / "tiny-punch.checkpoint.h5"));
  o.stop_after_step = 0;
  o.resume = true;
  const RunSummary resumed = run_scene(s, o);
  EXPECT_FALSE(fs::exists(r.dir / "ck-stopped" / "tiny-punch.checkpoint.h5"));  // removed when done
  EXPECT_EQ(resumed.steps, full.steps);
  EXPECT_EQ(resumed.energy_residual, full.energy_residual);

  const auto a = h5::Reader::open(full.results), b = h5::Reader::open(resumed.results);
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
  const auto ca = a.children("/contacts"), cb = b.children("/contacts");
  ASSERT_EQ(ca, cb);
  for (const auto& frame : ca)
    for (const char* d : {"normal_force", "tangential_force"})
      ASSERT_EQ(a.read("/contacts/" + frame + "/" + d).data,
                b.read("/contacts/" + frame + "/" + d).data)
          << frame << " " << d;
  EXPECT_GE(compared, 16u);  // 11+ ledger and load series, 5 snapshot fields
}

}  // namespace
}  // namespace vdem
