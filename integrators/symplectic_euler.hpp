// vdem — symplectic (semi-implicit) Euler, kick then drift:
//   v_{n+1} = v_n + dt F(q_n, v_n, t_n) / m,   q_{n+1} = q_n + dt v_{n+1}.
// First order in q and v read at the same time t_n (the velocity it carries is the leapfrog
// half-step velocity mislabelled as t_n; see leapfrog.hpp for the second-order reading of the
// very same update). Symplectic: bounded energy error for a stable dt, dt_crit = 2/omega.
//
// Force evaluation: once per step, at the end state (q_{n+1}, v_{n+1}, t + dt), then commit; the
// next step starts from those forces. `initialize` evaluates at the start state without
// committing (no step has been accepted yet).
#pragma once

#include "block_ops.hpp"
#include "system.hpp"

namespace vdem {

struct SymplecticEuler {
  static constexpr int order = 1;
  static constexpr const char* name = "symplectic_euler";

  template <MechanicalSystem S>
  void initialize(S& s, double t) {
    s.compute_forces(t);
  }

  template <MechanicalSystem S>
  void step(S& s, double t, double dt) {
    integrators::kick_drift_all(s, dt, dt);
    s.compute_forces(t + dt);
    s.commit();
  }
};

}  // namespace vdem
