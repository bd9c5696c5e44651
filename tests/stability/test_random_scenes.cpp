// Random valid small scenes never produce NaN or infinity, and never trip the runaway guards:
// random radii (ratio up to 10), positions without initial overlap, velocities, every contact
// parameter within its valid range, gravity, and a dt anywhere below the run's own refusal
// threshold (run.dt_safety x the dense estimate of vdem::stability_report, the production check).
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "integrators/velocity_verlet.hpp"
#include "sim/error.hpp"
#include "sim/run.hpp"
#include "sim/scene.hpp"
#include "stability_common.hpp"

namespace {

using namespace vdem;
using namespace vdem::stability;

const SingleThread one_thread;

double log_uniform(double lo, double hi) {
  const int k = *rc::gen::inRange(0, 1 << 20);
  return lo * std::pow(hi / lo, double(k) / double(1 << 20));
}
double uniform(double lo, double hi) {
  const int k = *rc::gen::inRange(0, 1 << 20);
  return lo + (hi - lo) * double(k) / double(1 << 20);
}

// rolling: 0 = no rolling law, 1 = K^m > 0, 2 = either.
ContactLaw random_law(int rolling) {
  ContactLaw l;
  l.k_normal = log_uniform(1e2, 1e5);
  l.unload_ratio = log_uniform(1, 1000);
  l.k_tangential = l.k_normal * log_uniform(0.1, 2);
  l.friction = *rc::gen::element(0.0, uniform(0, 1));
  const double km = log_uniform(1, 1e4);
  l.k_rolling = rolling == 0 ? 0.0 : rolling == 1 ? km : *rc::gen::element(0.0, km);
  l.rolling_friction = uniform(0, 1);
  if (*rc::gen::arbitrary<bool>()) {
    l.rolling_lever_scale = 0;
    l.rolling_lever_fixed = log_uniform(0.01, 1);
  }
  return l;
}

template <class Model>
typename Model::Params to_params(const ContactLaw& l) {
  Law s;
  s.k_normal = l.k_normal;
  s.unload_ratio = l.unload_ratio;
  s.k_tangential = l.k_tangential;
  s.friction = l.friction;
  s.k_rolling = l.k_rolling;
  s.rolling_friction = l.rolling_friction;
  s.lever_scale = l.rolling_lever_scale;
  s.lever_fixed = l.rolling_lever_fixed;
  return params<Model>(s);
}

template <class PM, class WM>
void run_case(const Scene& s, const Particles& p, double g, double dt, double skin) {
  const Box box{s.domain[0], s.domain[1], s.domain[2], s.domain[3]};
  typename Simulation<PM, WM>::Config cfg;
  cfg.pair = to_params<PM>(s.particle_particle);
  cfg.wall = cfg.punch = to_params<WM>(s.particle_wall);
  cfg.gravity = {0, -g};
  cfg.dt = dt;
  cfg.skin = skin;
  cfg.domain = box;
  Simulation<PM, WM> sim(p, box_walls(box), std::nullopt, cfg);
  VelocityVerlet st;
  const int steps = 300;
  try {
    st.initialize(sim, 0);
    for (int k = 0; k < steps; ++k) st.step(sim, k * dt, dt);
  } catch (const Error& e) {
    RC_FAIL(std::string("valid scene stopped: ") + e.what());
  }
  RC_ASSERT(all_finite(sim.particles()));
  const EnergyLedger e = sim.ledger();
  RC_ASSERT(std::isfinite(e.kinetic + e.potential + e.stored.total() + e.dissipated.total()));
  // Dissipation is never negative (each mechanism).
  RC_ASSERT(e.dissipated.normal >= 0);
  RC_ASSERT(e.dissipated.sliding >= 0);
  RC_ASSERT(e.dissipated.rolling >= 0);
}

// The overlap a collision can reach is bounded by the speeds allowed here: relative speed
// <= 2 v_max + 2 sqrt(2 g H), delta_max = v_rel sqrt(m*/K^n) <= v_rel sqrt(m_max/(2 K^n)); both
// terms are capped at 0.05 r_min sqrt(K^n/m_max) so that delta_max <= 0.15 r_min < 0.5 R*
// (R* >= r_min/2 for any pair; R* = R for a wall): a valid scene, not a runaway by design. The
// static overlap under the weight of every disk above, n m_max g / K^n, is kept below 0.05 r_min.
RC_GTEST_PROP(RandomScenes, StayFinite, ()) {
  const Box box{0, 0, 1, 1};
  Scene s;
  s.file = "random";
  s.density = log_uniform(0.01, 10);
  s.domain = {box.xmin, box.ymin, box.xmax, box.ymax};
  s.rolling_at_walls = *rc::gen::arbitrary<bool>();
  s.particle_particle = random_law(2);
  s.particle_wall = random_law(s.rolling_at_walls ? 1 : 0);
  const double r_lo = log_uniform(0.01, 0.05);
  const double r_hi = r_lo * log_uniform(1, 10);
  const int n = *rc::gen::inRange(2, 11);
  // Positions by rejection: inside the box, clear of every other disk.
  for (int tries = 0; int(s.particles.size()) < n && tries < 2000; ++tries) {
    ExplicitParticle e;
    e.radius = uniform(r_lo, std::min(r_hi, 0.2));
    e.position = {uniform(e.radius, 1 - e.radius), uniform(e.radius, 1 - e.radius)};
    bool clear = true;
    for (const auto& o : s.particles)
      clear &= std::hypot(o.position[0] - e.position[0], o.position[1] - e.position[1]) >=
               o.radius + e.radius;
    if (clear) s.particles.push_back(e);
  }
  RC_PRE(s.particles.size() >= 2u);
  double r_min = 1, m_max = 0;
  for (const auto& e : s.particles) {
    r_min = std::min(r_min, e.radius);
    m_max = std::max(m_max, s.density * M_PI * e.radius * e.radius);
  }
  const double k_min = std::min(s.particle_particle.k_normal, s.particle_wall.k_normal);
  const double v_cap = 0.05 * r_min * std::sqrt(k_min / m_max);
  double g = uniform(0, 386.4);
  g = std::min(g, v_cap * v_cap / 2);                                            // fall of H = 1
  g = std::min(g, 0.05 * r_min * k_min / (double(s.particles.size()) * m_max));  // static
  s.gravity = {0, -g};
  for (auto& e : s.particles) {
    const double a = uniform(0, 2 * M_PI), v = uniform(0, v_cap);
    e.velocity = {v * std::cos(a), v * std::sin(a)};
    e.omega = uniform(-1, 1) * v_cap / e.radius;
  }
  // dt below the production refusal threshold.
  const Particles p = scene_particles(s, RunOptions{});
  const StabilityReport rep = stability_report(s, p);
  const double dt = uniform(0.05, 1.0) * s.dt_safety * rep.limit();
  RC_ASSERT(dt > 0);

  // The models production would run (sim/run.cpp choose_pair / choose_wall): no rolling law
  // where K^m = 0.
  if (s.particle_particle.k_rolling > 0) {
    if (s.rolling_at_walls)
      run_case<PaperModel, PaperModel>(s, p, g, dt, 0.4 * r_lo);
    else
      run_case<PaperModel, NoRollingModel>(s, p, g, dt, 0.4 * r_lo);
  } else {
    if (s.rolling_at_walls)
      run_case<NoRollingModel, PaperModel>(s, p, g, dt, 0.4 * r_lo);
    else
      run_case<NoRollingModel, NoRollingModel>(s, p, g, dt, 0.4 * r_lo);
  }
}

}  // namespace
