// vdem — Coulomb-capped incremental tangential spring (paper eq. 7, SPEC §3).
// A scalar spring along t: f_s <- f_s - K^s (v_c . t) dt, then |f_s| <= tan(phi) f_n. On reaching
// the cap the spring is set to the cap, so no excess is stored.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "validate.hpp"

namespace vdem {

// Return mapping of an incremental capped spring, shared by the sliding and the rolling laws.
struct CappedSpring {
  double value;       // the spring's new value, |value| <= cap
  double excess_sq;   // trial^2 - value^2 >= 0; times 1/(2 k) it is the energy dissipated
};
[[nodiscard]] constexpr CappedSpring capped_increment(double old_value, double increment,
                                                      double cap) noexcept {
  const double trial = old_value + increment;
  const double value = std::clamp(trial, -cap, cap);
  return {value, trial * trial - value * value};
}

struct CoulombSpring {
  static constexpr bool enabled = true;
  struct Params {
    double k_tangential = 0;  // K^s [F/L]
    double friction = 0;      // tan(phi) [-], >= 0
    [[nodiscard]] std::string validate() const {
      if (auto m = require_positive("k_tangential", k_tangential); !m.empty()) return m;
      return require_non_negative("friction (tan phi)", friction);
    }
  };
  struct State {
    double force = 0;  // f_s [F], along t
  };
  struct Result {
    double force;  // [F] along t, on i
    State next;
    double dissipated;  // [F L] energy lost to sliding in this evaluation, >= 0
  };

  // v_t = v_c . t [L/T]; normal_force = f_n [F] >= 0; dt [T].
  [[nodiscard]] static constexpr Result evaluate(const Params& p, State s, double v_t,
                                                 double normal_force, double dt) noexcept {
    const CappedSpring c =
        capped_increment(s.force, -p.k_tangential * v_t * dt, p.friction * normal_force);
    return {c.value, {c.value}, 0.5 * c.excess_sq / p.k_tangential};
  }

  [[nodiscard]] static constexpr double stored_energy(const Params& p, State s) noexcept {
    return 0.5 * s.force * s.force / p.k_tangential;
  }
};

// The frictionless choice: no tangential force, no state, no code.
struct NoTangential {
  static constexpr bool enabled = false;
  struct Params {
    [[nodiscard]] std::string validate() const { return {}; }
  };
  struct State {};
};

}  // namespace vdem
