// Law sets per pair of types ([[contact.type_pair]]) and per type at the walls
// ([[contact.type_wall]]): each head-on impact of a scene with two types runs its own law set, and
// the critical time step is that of the stiffest, lightest entry.
//
// A Walton–Braun impact at speed v (no gravity, no friction) loads along K1 for a quarter period
// (pi/2) sqrt(m*/K1) to the largest overlap D = v sqrt(m*/K1), then unloads along K2 = E_r K1 for
// a quarter period (pi/2) sqrt(m*/K2) to the residual overlap (1 - 1/E_r) D, leaving at
// sqrt(K2/m*) D / E_r: the restitution is 1/sqrt(E_r) and the force acts for
// (pi/2) (sqrt(m*/K1) + sqrt(m*/K2)) (docs/physics.md). m* = m_i m_j / (m_i + m_j) for a pair,
// m for a wall.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "integrators/velocity_verlet.hpp"
#include "sim/build.hpp"
#include "sim/model.hpp"
#include "sim/run.hpp"
#include "sim/scene.hpp"
#include "tests/support/scene_number.hpp"

namespace vdem {
namespace {

using test::num;

struct Law {
  double k, unload_ratio;
};
// Types a (disk, rho = 1) and b (disk, rho = 3), radius 0.5. The pairs' law set is aa; ab and bb
// are [[contact.type_pair]] entries. The walls' law set is wall_a, and wall_b that of type b.
constexpr Law aa{1e4, 2}, ab{4e4, 4}, bb{2.5e4, 9}, wall_a{1e4, 1.5}, wall_b{3e4, 6.25};
constexpr double kRadius = 0.5, kSpeed = 1.0;
const double kMass[2] = {1.0 * M_PI * kRadius * kRadius, 3.0 * M_PI* kRadius* kRadius};

// Three pairs side by side on their own rows (a-a, a-b, b-b), each i moving at kSpeed towards its
// j at rest, one gap apart; two disks (a, b) falling onto the floor y = 0 at kSpeed.
std::string impacts_scene(double dt, double duration) {
  std::string s = R"([particles]
density = 1.0
[[particles.types]]
name = "a"
[[particles.types]]
name = "b"
density = 3.0
)";
  auto disk = [&](double x, double y, double vx, double vy, const char* type) {
    s += "[[particles.list]]\nposition = [" + num(x) + ", " + num(y) +
         "]\nradius = " + num(kRadius) + "\nvelocity = [" + num(vx) + ", " + num(vy) +
         "]\ntype = \"" + type + "\"\n";
  };
  const char* pair_types[3][2] = {{"a", "a"}, {"a", "b"}, {"b", "b"}};
  for (int r = 0; r < 3; ++r) {
    const double y = 3.0 + 2.0 * r;
    disk(1.0, y, kSpeed, 0, pair_types[r][0]);
    disk(2.0 + 0.01, y, 0, 0, pair_types[r][1]);
  }
  disk(5.0, kRadius + 0.01, 0, -kSpeed, "a");
  disk(7.0, kRadius + 0.01, 0, -kSpeed, "b");
  auto law = [&](const Law& l) {
    s += "k_normal = " + num(l.k) + "\nunload_ratio = " + num(l.unload_ratio) + "\n";
  };
  s += "[domain]\nbox = [-1.0, -1.0, 10.0, 10.0]\n[[walls]]\npoint = [0.0, 0.0]\n"
       "normal = [0.0, 1.0]\n[contact.particle_particle]\n";
  law(aa);
  s += "friction = 0.0\n[contact.particle_wall]\n";
  law(wall_a);
  s += "[[contact.type_pair]]\ntypes = [\"b\", \"a\"]\n";  // either order names the pair
  law(ab);
  s += "[[contact.type_pair]]\ntypes = [\"b\", \"b\"]\n";
  law(bb);
  s += "[[contact.type_wall]]\ntype = \"b\"\n";
  law(wall_b);
  s += "[run]\ndt = " + num(dt) + "\nduration = " + num(duration) + "\n";
  return s;
}

struct Expected {
  double restitution, duration;
};
Expected walton_braun(const Law& l, double m_eff) {
  const double w1 = std::sqrt(l.k / m_eff), w2 = std::sqrt(l.unload_ratio * l.k / m_eff);
  return {1 / std::sqrt(l.unload_ratio), M_PI_2 * (1 / w1 + 1 / w2)};
}

// Each impact's restitution and the time its disk's velocity changed (the force acted): at
// dt = 1/2000 of the shortest duration, velocity Verlet's error in the restitution is ~1e-5 (the
// kink at the turning point is met within a step), and the duration is found to within three steps
// (a step at each end, and rounding).
TEST(TypeLaws, EachPairOfTypesAndEachTypeAtTheWallImpactsWithItsOwnLawSet) {
  const double m_ab = kMass[0] * kMass[1] / (kMass[0] + kMass[1]);
  const Expected want[5] = {walton_braun(aa, kMass[0] / 2), walton_braun(ab, m_ab),
                            walton_braun(bb, kMass[1] / 2), walton_braun(wall_a, kMass[0]),
                            walton_braun(wall_b, kMass[1])};
  double shortest = want[0].duration, longest = 0;
  for (const Expected& e : want)
    shortest = std::min(shortest, e.duration), longest = std::max(longest, e.duration);
  const double dt = shortest / 2000;
  const double gap_time = 0.01 / kSpeed;  // before each contact starts
  const auto steps = std::size_t(std::ceil((gap_time + 1.2 * longest) / dt));
  const Scene s = parse_scene(impacts_scene(dt, double(steps) * dt), "impacts.toml");
  const Particles p0 = scene_particles(s, RunOptions{});
  for (std::size_t k = 0; k < p0.size(); ++k)
    ASSERT_NEAR(p0.mass[k], kMass[p0.type[k]], 1e-14 * kMass[p0.type[k]]);
  std::vector<double> first(5, -1), last(5, -1), out(5, 0);
  with_models(scene_laws(s), [&](auto pm, auto wm) {
    auto sim = build_simulation<decltype(pm), decltype(wm)>(s, p0);
    VelocityVerlet st;
    start_from_history(sim, st, {});
    // The moving disk of each impact (0, 2, 4: the pairs' i; 6, 7: the falling disks).
    const std::size_t mover[5] = {0, 2, 4, 6, 7};
    std::vector<double> v_before(5);
    auto speed = [&](int c) {
      const Particles& q = sim.particles();
      return c < 3 ? q.vx[mover[c]] : q.vy[mover[c]];
    };
    for (int c = 0; c < 5; ++c) v_before[c] = speed(c);
    for (std::size_t n = 1; n <= steps; ++n) {
      st.step(sim, double(n - 1) * dt, dt);
      for (int c = 0; c < 5; ++c) {
        const double v = speed(c);
        if (v != v_before[c]) {
          if (first[c] < 0) first[c] = double(n - 1) * dt;
          last[c] = double(n) * dt;
        }
        v_before[c] = v;
      }
    }
    const Particles& q = sim.particles();
    for (int c = 0; c < 3; ++c)  // relative speed of separation over that of approach
      out[c] = (q.vx[mover[c] + 1] - q.vx[mover[c]]) / kSpeed;
    for (int c = 3; c < 5; ++c) out[c] = q.vy[mover[c]] / kSpeed;
  });
  const char* name[5] = {"a-a", "a-b", "b-b", "a-wall", "b-wall"};
  for (int c = 0; c < 5; ++c) {
    EXPECT_NEAR(out[c], want[c].restitution, 1e-4) << name[c];
    EXPECT_NEAR(last[c] - first[c], want[c].duration, 3 * dt) << name[c];
  }
  // The five differ well beyond these tolerances: each impact ran its own law set.
  for (int c = 1; c < 5; ++c)
    EXPECT_GT(std::abs(want[c].restitution - want[c - 1].restitution), 1e-2) << name[c];
}

// The dense critical time step of each pair of types is 2 / sqrt(6 E_r K (1/m_i + 1/m_j)) (six
// contacts per disk, the unloading branch the stiffer); at a wall 2 / sqrt(E_r K / m). The report
// keeps the smallest of each: E_r K (1/m_i + 1/m_j) is 4e4, 2.13e5 and 1.5e5 / m_a for a-a, a-b
// and b-b (m_b = 3 m_a), so a-b; at the walls 1.5e4 / m_a for a, 6.25e4 / m_a for b. Exact to
// rounding.
TEST(TypeLaws, CriticalTimeStepIsThatOfTheStiffestLightestEntry) {
  const Scene s = parse_scene(impacts_scene(1e-6, 1e-6), "impacts.toml");
  const Particles p = scene_particles(s, RunOptions{});
  const StabilityReport r = stability_report(s, p);
  auto dense = [](const Law& l, double mi, double mj) {
    return 2 / std::sqrt(6 * l.unload_ratio * l.k * (1 / mi + 1 / mj));
  };
  const double pair[3] = {dense(aa, kMass[0], kMass[0]), dense(ab, kMass[0], kMass[1]),
                          dense(bb, kMass[1], kMass[1])};
  EXPECT_LT(pair[1], pair[0]);
  EXPECT_LT(pair[1], pair[2]);
  EXPECT_EQ(r.pair_types[0], 0u);
  EXPECT_EQ(r.pair_types[1], 1u);
  EXPECT_NEAR(r.limit(), pair[1], 1e-14 * pair[1]);
  EXPECT_NEAR(r.pair_dense.normal_unloading, pair[1], 1e-14 * pair[1]);
  const double wall[2] = {2 / std::sqrt(wall_a.unload_ratio * wall_a.k / kMass[0]),
                          2 / std::sqrt(wall_b.unload_ratio * wall_b.k / kMass[1])};
  EXPECT_LT(wall[1], wall[0]);
  EXPECT_EQ(r.wall_type, 1u);
  EXPECT_NEAR(r.wall.normal_unloading, wall[1], 1e-14 * wall[1]);
}

// The table each side resolves to: symmetric, the entries where the scene gives them and the
// side's law set elsewhere; the side runs every law an entry runs.
TEST(TypeLaws, ResolvedTableIsSymmetricAndInheritsTheSidesLawSet) {
  std::string text = impacts_scene(1e-6, 1e-6);
  // b-b gets friction (and K^s): the pair side then runs sliding, the other entries none.
  text.replace(text.find("types = [\"b\", \"b\"]\n"), 19,
               "types = [\"b\", \"b\"]\nfriction = 0.3\nk_tangential = 1e4\n");
  const Scene s = parse_scene(text, "impacts.toml");
  const PhaseLaws& l = resolve_model(s).run;
  ASSERT_EQ(l.types, 2u);
  ASSERT_EQ(l.pair_types.law.size(), 4u);
  EXPECT_EQ(l.pair_types.law[0].k_normal, aa.k);
  EXPECT_EQ(l.pair_types.law[1].k_normal, ab.k);
  EXPECT_EQ(l.pair_types.law[2].k_normal, ab.k);
  EXPECT_EQ(l.pair_types.law[3].unload_ratio, bb.unload_ratio);
  EXPECT_EQ(l.pair_types.law[1].friction, 0.0);  // inherited from [contact.particle_particle]
  EXPECT_EQ(l.pair_types.law[3].friction, 0.3);
  EXPECT_FALSE(l.pair_types.runs[1].sliding);
  EXPECT_TRUE(l.pair_types.runs[3].sliding);
  EXPECT_TRUE(l.sides.pairs.sliding);
  EXPECT_FALSE(l.sides.pairs.rolling);
  ASSERT_EQ(l.wall_types.law.size(), 2u);
  EXPECT_EQ(l.wall_types.law[0].k_normal, wall_a.k);
  EXPECT_EQ(l.wall_types.law[1].k_normal, wall_b.k);
  EXPECT_TRUE(l.punch_types.empty());
}

}  // namespace
}  // namespace vdem
