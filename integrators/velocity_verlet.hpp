// vdem — velocity Verlet (kick-drift-kick):
//   v_{n+1/2} = v_n + dt/2 F_n/m,   q_{n+1} = q_n + dt v_{n+1/2},
//   F_{n+1} = F(q_{n+1}, v_{n+1/2}, t + dt),   v_{n+1} = v_{n+1/2} + dt/2 F_{n+1}/m.
// Same positions as leapfrog, synchronous velocities. Second order for position-dependent forces;
// a velocity-dependent force sees v_{n+1/2} (the usual DEM compromise), which costs order in the
// velocity-dependent part. Exact for a constant force. Symplectic, dt_crit = 2/omega.
//
// Force evaluation: once per step, after the drift, then commit; the force array must survive
// untouched until the next step, whose first half-kick reuses it. `initialize` evaluates at the
// start state without committing.
#pragma once

#include "block_ops.hpp"
#include "system.hpp"

namespace vdem {

struct VelocityVerlet {
  static constexpr int order = 2;
  static constexpr const char* name = "velocity_verlet";

  template <MechanicalSystem S>
  void initialize(S& s, double t) {
    s.compute_forces(t);
  }

  template <MechanicalSystem S>
  void step(S& s, double t, double dt) {
    integrators::kick_drift_all(s, 0.5 * dt, dt);
    s.compute_forces(t + dt);
    s.commit();
    integrators::kick_all(s, 0.5 * dt);
  }
};

}  // namespace vdem
