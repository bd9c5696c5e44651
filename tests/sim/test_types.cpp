// Particle types: masses per particle from its type's material, the types of generated disks,
// the species the results record, and a stack of disks of two types on a floor under gravity
// against its modal solution.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "integrators/velocity_verlet.hpp"
#include "sim/build.hpp"
#include "sim/h5io.hpp"
#include "sim/model.hpp"
#include "sim/run.hpp"
#include "sim/scene.hpp"
#include "tests/support/scene_number.hpp"

namespace vdem {
namespace {

using test::num;

// Unit disks stacked on the floor y = 0 at x = 1, alternately light (disk mass model, rho = 1)
// and heavy (sphere mass model, rho = 3) from the bottom. Linear
// springs K everywhere (Walton–Braun with E_r = 1 is K delta on loading and unloading),
// frictionless, gravity g. `y` are the centres, `vy` the velocities.
constexpr double kK = 1e5, kG = 10;
std::string stack_scene(const std::vector<double>& y, double dt, double duration) {
  std::string s = R"([particles]
density = 1.0
[[particles.types]]
name = "light"
[[particles.types]]
name = "heavy"
mass_model = "sphere"
density = 3.0
)";
  const char* types[] = {"light", "heavy", "light"};
  for (std::size_t k = 0; k < y.size(); ++k)
    s += "[[particles.list]]\nposition = [1.0, " + num(y[k]) + "]\nradius = 1.0\ntype = \"" +
         types[k] + "\"\n";
  s += R"([domain]
box = [-2.0, -1.0, 4.0, 10.0]
[[walls]]
point = [0.0, 0.0]
normal = [0.0, 1.0]
[contact.particle_particle]
k_normal = )" +
       num(kK) +
       R"(
friction = 0.0
[run]
dt = )" +
       num(dt) + "\nduration = " + num(duration) + "\ngravity = [0.0, " + num(-kG) + "]\n";
  return s;
}

TEST(Types, MassesComeFromEachParticlesType) {
  const Scene s = parse_scene(stack_scene({1, 3, 5}, 1e-4, 0), "stack.toml");
  const SceneModel m = resolve_model(s);
  ASSERT_EQ(m.materials.size(), 2u);
  const Particles p = scene_particles(s, m, RunOptions{});
  ASSERT_EQ(p.type, (std::vector<std::uint32_t>{0, 1, 0}));
  // m = rho pi R^2 (thickness 1), I = m R^2 / 2; sphere: m = 4/3 rho pi R^3, I = 2/5 m R^2.
  const double light = M_PI, heavy = 4.0 / 3.0 * 3.0 * M_PI;
  const double mass[] = {light, heavy, light}, inertia[] = {light / 2, 0.4 * heavy, light / 2};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(p.mass[k], mass[k], 1e-14 * mass[k]) << k;
    EXPECT_NEAR(1 / p.inv_inertia[k], inertia[k], 1e-14 * inertia[k]) << k;
  }
  // A weight density is divided by |g| for every type.
  std::string w = stack_scene({1, 3, 5}, 1e-4, 0);
  w.replace(w.find("density = 1.0"), 13, "density = 1.0\ndensity_meaning = \"weight\"");
  const Particles q = scene_particles(parse_scene(w, "weight.toml"), RunOptions{});
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(q.mass[k], mass[k] / kG, 1e-14 * mass[k]) << k;
}

// The pattern repeats in generation order; the mix gives each type its exact share (largest
// remainder), shuffled, the same for the same seed.
TEST(Types, GeneratedDisksGetThePatternOrTheMixCounts) {
  GeneratedParticles g;
  g.count = 10;
  g.type_pattern = {1, 0, 2};
  EXPECT_EQ(generated_types(g), (std::vector<std::uint32_t>{1, 0, 2, 1, 0, 2, 1, 0, 2, 1}));
  g.type_pattern.clear();
  g.type_mix = {1.0, 2.0, 0.5};  // shares 2.857, 5.714, 1.429: floors 2, 5, 1, then 0.857, 0.714
  const auto t = generated_types(g);
  const std::size_t counts[] = {std::size_t(std::count(t.begin(), t.end(), 0u)),
                                std::size_t(std::count(t.begin(), t.end(), 1u)),
                                std::size_t(std::count(t.begin(), t.end(), 2u))};
  EXPECT_EQ(counts[0], 3u);
  EXPECT_EQ(counts[1], 6u);
  EXPECT_EQ(counts[2], 1u);
  EXPECT_EQ(generated_types(g), t);
  g.seed = 2;
  EXPECT_NE(generated_types(g), t);  // 10!/(3! 6! 1!) = 840 orders: another seed moves them
}

// The stack's small oscillation about its equilibrium: a light disk (m1 = pi) on the floor, a
// heavy one (m2 = 4 pi) on it. With u the displacements of the two centres from equilibrium,
// M u'' = -K u with M = diag(m1, m2) and K = [[2k, -k], [-k, k]] (the floor spring and the pair
// spring). Its eigenvalues w^2 = lambda solve m1 m2 lambda^2 - k (m1 + 2 m2) lambda + k^2 = 0,
// the mode of lambda is (1, (2k - lambda m1) / k), and from rest at u0 the exact motion is
// u(t) = sum_i phi_i (phi_i^T M u0) cos(w_i t) for the M-normalised modes phi_i.
// Velocity Verlet is linear, so it keeps the modes apart and moves each like x'' = -w^2 x, whose
// positions from rest are exactly x0 cos(n theta) with cos(theta) = 1 - (w dt)^2 / 2: the discrete
// solution, matched to rounding (the centres are ~3, the amplitude 3e-5: 1e-16 x 3 / 3e-5 per
// step, well under 1e-8 of the amplitude over the run). Against the continuous solution the error
// is the phase lag n (theta - w dt) ~ (w dt)^3 n / 24 = (w dt)^2 w t / 24 of each mode: the
// bound, and its second order in dt, are checked too.
struct StackRun {
  double err_discrete = 0, err_continuous = 0, bound = 0, amplitude = 0;
};
StackRun run_stack(double w_dt) {
  const double m[2] = {M_PI, 4.0 * M_PI}, k = kK;
  const double b = k * (m[0] + 2 * m[1]), disc = std::sqrt(b * b - 4 * m[0] * m[1] * k * k);
  const double lambda[2] = {(b - disc) / (2 * m[0] * m[1]), (b + disc) / (2 * m[0] * m[1])};
  double w[2], phi[2][2];  // phi[i] = mode i, M-normalised
  for (int i = 0; i < 2; ++i) {
    w[i] = std::sqrt(lambda[i]);
    const double v[2] = {1, (2 * k - lambda[i] * m[0]) / k};
    const double norm = std::sqrt(m[0] * v[0] * v[0] + m[1] * v[1] * v[1]);
    phi[i][0] = v[0] / norm, phi[i][1] = v[1] / norm;
  }
  // Equilibrium: the floor carries both weights, the pair the upper one.
  const double d_floor = (m[0] + m[1]) * kG / k, d_pair = m[1] * kG / k;
  const double y_eq[2] = {1 - d_floor, 3 - d_floor - d_pair};
  const double u0[2] = {1e-5, -3e-5};  // overlaps stay >= 1.2e-3 (d_pair = 1.26e-3)
  const double dt = w_dt / w[1];
  const double duration = 4 * 2 * M_PI / w[0];  // four periods of the slow mode
  const auto steps = std::size_t(std::llround(duration / dt));
  const Scene s = parse_scene(
      stack_scene({y_eq[0] + u0[0], y_eq[1] + u0[1]}, dt, double(steps) * dt), "stack.toml");
  const Particles p = scene_particles(s, RunOptions{});
  for (std::size_t j = 0; j < 2; ++j) EXPECT_NEAR(p.mass[j], m[j], 1e-14 * m[j]);
  double c[2];  // modal amplitudes phi_i^T M u0
  for (int i = 0; i < 2; ++i) c[i] = phi[i][0] * m[0] * u0[0] + phi[i][1] * m[1] * u0[1];
  StackRun out;
  out.amplitude = std::max(std::abs(u0[0]), std::abs(u0[1]));
  with_models(scene_laws(s), [&](auto pm, auto wm) {
    auto sim = build_simulation<decltype(pm), decltype(wm)>(s, p);
    VelocityVerlet st;
    start_from_history(sim, st, {});
    for (std::size_t n = 1; n <= steps; ++n) {
      st.step(sim, double(n - 1) * dt, dt);
      for (int j = 0; j < 2; ++j) {
        double discrete = 0, exact = 0;
        for (int i = 0; i < 2; ++i) {
          const double theta = std::acos(1 - 0.5 * (w[i] * dt) * (w[i] * dt));
          discrete += phi[i][j] * c[i] * std::cos(double(n) * theta);
          exact += phi[i][j] * c[i] * std::cos(w[i] * double(n) * dt);
        }
        const double u = sim.particles().y[std::size_t(j)] - y_eq[j];
        out.err_discrete = std::max(out.err_discrete, std::abs(u - discrete));
        out.err_continuous = std::max(out.err_continuous, std::abs(u - exact));
      }
    }
  });
  // Phase lag of each mode, times its largest displacement.
  for (int i = 0; i < 2; ++i)
    out.bound += std::pow(w[i] * dt, 2) * w[i] * duration / 24 *
                 std::max(std::abs(phi[i][0] * c[i]), std::abs(phi[i][1] * c[i]));
  return out;
}

TEST(Types, TwoTypeStackFollowsItsModalSolution) {
  const StackRun a = run_stack(0.02), b = run_stack(0.01);
  for (const StackRun& r : {a, b}) {
    EXPECT_LT(r.err_discrete, 1e-8 * r.amplitude);
    // The phase-lag bound plus its next order (a 10 % margin covers the (w dt)^4 terms).
    EXPECT_LT(r.err_continuous, 1.1 * r.bound);
  }
  // Second order: halving dt quarters the error against the continuous solution (order 2 +-
  // 0.1: the discrete residue is 1e-8 of the amplitude, far below either error).
  const double order = std::log2(a.err_continuous / b.err_continuous);
  EXPECT_NEAR(order, 2.0, 0.1) << a.err_continuous << " " << b.err_continuous;
}

// The results name each disk's type: /particles/disks/species indexes /parameters/species_names.
TEST(Types, ResultsRecordTheSpeciesOfEveryDisk) {
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("vdem_types_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::remove_all(dir);
  std::string text = stack_scene({1, 3, 5}, 1e-4, 1e-3);
  text = "name = \"stack\"\n" + text + "[output]\nfolder = \"" + dir.string() +
         "\"\nsnapshot_every = 5e-4\n";
  RunOptions o;
  o.verbosity = 0;
  o.threads = 1;
  const RunSummary r = run_scene(parse_scene(text, "stack.toml"), o);
  const h5::Reader f = h5::Reader::open(r.results);
  EXPECT_EQ(f.read_int("/particles/disks/species").data, (std::vector<std::int64_t>{0, 1, 0}));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vdem
