// A long run: 1e6 velocity-Verlet steps of an elastic (E_r = 1), frictionless gas of disks in a
// closed box, no gravity. Nothing dissipates, so kinetic + stored energy must stay at its start
// value up to the integrator's error, which must neither grow secularly nor blow up.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "integrators/velocity_verlet.hpp"
#include "stability_common.hpp"

namespace {

using namespace vdem;
using namespace vdem::stability;
using Sim = Simulation<FrictionlessModel, FrictionlessModel>;

const SingleThread one_thread;

struct Touching {
  std::vector<char> pair, wall;
};

// Onsets of contact (disk-disk and disk-wall) between two states, counted independently of the
// Simulation from positions.
std::size_t onsets(const Particles& p, const Box& b, Touching& was) {
  const std::size_t n = p.size();
  std::size_t count = 0, k = 0;
  was.pair.resize(n * n, 0);
  was.wall.resize(4 * n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j, ++k) {
      const char now = std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j]) < p.radius[i] + p.radius[j];
      count += now && !was.pair[k];
      was.pair[k] = now;
    }
  for (std::size_t i = 0; i < n; ++i) {
    const double r = p.radius[i];
    const char now[4] = {p.y[i]<b.ymin + r, p.x[i]<b.xmin + r, p.x[i]> b.xmax - r, p.y[i]> b.ymax -
                         r};
    for (int w = 0; w < 4; ++w) {
      count += now[w] && !was.wall[4 * i + w];
      was.wall[4 * i + w] = now[w];
    }
  }
  return count;
}

// Bound, from the scheme: velocity Verlet is second order and symplectic, but a contact law that
// is piecewise linear (force continuous, stiffness jumping at onset) breaks the smooth-Hamiltonian
// argument at each onset and release. Inside a contact VV conserves a shadow energy that differs
// from the true one by a relative oscillation of amplitude (omega dt)^2 / 8 (linear spring);
// entering and leaving at a step-fraction set by the onset phase samples that oscillation, so
// each collision leaves an error of at most ~(omega dt)^2 / 8 of its energy, of either sign and
// uncorrelated between collisions. The energy error is then a random walk: after N collisions of
// typical energy E/n, ~ sqrt(N) (omega dt)^2 / 8 E/n. Asserted: 3 x that (a 3-sigma bound), and
// no secular growth beyond the same bound between the two halves of the run. With omega dt = 0.1
// (dt = 0.05 x the pair estimate 2/omega of the smallest disks).
TEST(LongRun, ElasticGasEnergyStaysBounded) {
  const Box box{0, 0, 0.5, 0.5};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<DiskSpec> d;
  for (int k = 0; k < 6; ++k) {
    const double a = 2 * M_PI * u(rng);
    d.push_back({0.1 + 0.15 * (k % 3), 0.15 + 0.2 * (k / 3), 0.0333 + (0.05 - 0.0333) * u(rng),
                 std::cos(a), std::sin(a)});
  }
  const Law law;  // K^n = 3000 lbf/in, E_r = 1, frictionless
  double rmin = 1;
  for (const auto& s : d) rmin = std::min(rmin, s.radius);
  const double dt_pair = pair_estimate(law, rmin).min();
  const double omega_dt = 0.1, dt = 0.5 * omega_dt * dt_pair;  // omega dt = 2 dt / dt_pair
  Sim sim(make_particles(d), box_walls(box), std::nullopt,
          config<FrictionlessModel, FrictionlessModel>(law, law, dt, box, 0.01));
  VelocityVerlet st;
  st.initialize(sim, 0);
  sim.reset_ledger();
  const auto energy = [&] {
    const EnergyLedger e = sim.ledger();
    return e.kinetic + e.stored.total();
  };
  const double e0 = energy();
  Touching was;
  (void)onsets(sim.particles(), box, was);
  const long steps = 1000000;
  std::size_t collisions = 0;
  double worst = 0, mean_first = 0, mean_second = 0;
  long samples = 0;
  for (long n = 0; n < steps; ++n) {
    st.step(sim, double(n) * dt, dt);
    collisions += onsets(sim.particles(), box, was);
    if (n % 100 == 0) {
      const double err = std::abs(energy() - e0) / e0;
      worst = std::max(worst, err);
      (n < steps / 2 ? mean_first : mean_second) += err;
      ++samples;
    }
  }
  mean_first /= double(samples / 2);
  mean_second /= double(samples - samples / 2);
  const double n_disks = double(d.size());
  const double bound = 3 * std::sqrt(double(collisions)) * omega_dt * omega_dt / 8 / n_disks;
  std::printf(
      "long run: %ld steps, dt = %.4g s (omega dt = %.2f), %zu collisions; max |dE|/E = "
      "%.3g, mean first half %.3g, second half %.3g; bound %.3g\n",
      steps, dt, omega_dt, collisions, worst, mean_first, mean_second, bound);
  EXPECT_TRUE(all_finite(sim.particles()));
  EXPECT_GT(collisions, 1000u);  // the gas actually collides: the bound is tested, not vacuous
  EXPECT_LT(worst, bound);
  EXPECT_LT(mean_second - mean_first, bound);
  // Nothing dissipates in this model: the ledger's dissipation terms stay exactly zero.
  EXPECT_EQ(sim.ledger().dissipated.total(), 0.0);
}

}  // namespace
