// vdem — linear spring–dashpot normal law (Kelvin–Voigt), with a restitution coefficient e:
//   f_n = max(0, k_n delta + gamma_n d(delta)/dt),  gamma_n = 2 zeta sqrt(m* k_n),
//   zeta = -ln e / sqrt(pi^2 + ln^2 e),
// so that an unclamped head-on impact m* delta'' + gamma_n delta' + k_n delta = 0 rebounds with
// e = exp(-pi zeta / sqrt(1 - zeta^2)) for any pair mass. The force is clamped non-tensile: late in
// a rebound the dashpot would pull, and there the contact carries no force (the clamped impact
// rebounds a little faster than e; docs/conventions.md gives the exact solution).
// It is LAMMPS's `pair_style granular` with `hooke k_n ... damping tsuji limit_damping`: tsuji's
// eta_n = alpha sqrt(m* k_n) with alpha = 2 zeta, and limit_damping is the clamp.
// No history: the force depends on the overlap, its rate and m* alone.
#pragma once

#include <cmath>
#include <numbers>

#include "../kernels/branchless.hpp"
#include "context.hpp"
#include "state_fields.hpp"

namespace vdem {

struct LinearDashpotNormal {
  static constexpr bool enabled = true;
  // Beyond the overlap, the law reads its rate and the pair's effective mass m*.
  static constexpr LawNeeds needs{.overlap_rate = true, .effective_mass = true};

  struct Params {
    double k_normal = 0;     // k_n [F/L]
    double restitution = 1;  // e [-], in (0, 1]; 1 is the undamped linear spring
    // zeta [-] in [0, 1): gamma_n / (2 sqrt(m* k_n)).
    [[nodiscard]] double damping_ratio() const noexcept {
      const double l = std::log(restitution);
      return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
    }
  };
  struct Coefficients {
    double k_normal;       // k_n [F/L]
    double damping_scale;  // 2 zeta sqrt(k_n) [sqrt(F/L)]: gamma_n = damping_scale sqrt(m*)
  };
  [[nodiscard]] static Coefficients prepare(const Params& p) noexcept {
    return {p.k_normal, 2 * p.damping_ratio() * std::sqrt(p.k_normal)};
  }
  struct State {};
  struct Result {
    double force;  // [F] >= 0, along n (repulsive)
    State next;
    double dissipated;  // [F L] energy lost in the dashpot over the step ending now, >= 0
  };

  // overlap = delta [L]; overlap_rate = d(delta)/dt [L/T] (= -v_n); m_eff = m* [M]; dt [T].
  // The loss is that of the step ending now, with the overlap moving at the rate given: the
  // dissipation rate is (f_n - k_n delta) d(delta)/dt, gamma_n rate^2 while the dashpot pushes and
  // -k_n delta rate while the clamp holds (the spring's energy is released unused).
  //  - compressing (rate > 0): gamma_n rate min(rate dt, delta), the in-contact part of the step
  //    only, so a contact that began within the step books only what it dissipated;
  //  - opening: the rate at the middle of the step, delta_mid = delta - rate dt / 2, times dt
  //    (the midpoint rule across the clamp's onset).
  // Exact for a constant rate away from the clamp's onset, second order in dt there; never
  // negative. Branch-free (selects only).
  [[nodiscard]] static Result evaluate(const Coefficients& c, State, double overlap,
                                       double overlap_rate, double m_eff, double dt) noexcept {
    const double gamma = c.damping_scale * std::sqrt(m_eff);
    const double damping = gamma * overlap_rate;
    const double f = branchless::max(0.0, branchless::mul_add(c.k_normal, overlap, damping));
    const double travel = overlap_rate * dt;
    const double closing = damping * branchless::min(travel, overlap);
    const double mid = overlap - 0.5 * travel;
    const double opening = branchless::max(damping, -c.k_normal * mid) * travel;
    return {f, {}, branchless::max(0.0, overlap_rate > 0 ? closing : opening)};
  }
  [[nodiscard]] static Result evaluate(const Params& p, State s, double overlap,
                                       double overlap_rate, double m_eff, double dt) noexcept {
    return evaluate(prepare(p), s, overlap, overlap_rate, m_eff, dt);
  }
  [[nodiscard]] static Result evaluate(const Coefficients& c, State s,
                                       const ContactContext& k) noexcept {
    return evaluate(c, s, k.overlap, k.overlap_rate, k.m_eff, k.dt);
  }

  // Energy held by the spring at overlap delta > 0: k_n delta^2 / 2 (the dashpot holds none).
  [[nodiscard]] static constexpr double elastic_energy(const Coefficients& c, State,
                                                       double overlap) noexcept {
    return 0.5 * c.k_normal * overlap * overlap;
  }
};

}  // namespace vdem
