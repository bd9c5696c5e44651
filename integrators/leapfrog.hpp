// vdem — leapfrog, the usual DEM central-difference scheme:
//   v_{n+1/2} = v_{n-1/2} + (dt_{n-1} + dt_n)/2 F(q_n, v_{n-1/2}, t_n) / m,
//   q_{n+1}   = q_n + dt_n v_{n+1/2}.
// The system's velocity array holds the HALF-STEP velocity v_{n+1/2} after a step to t_{n+1}
// (the synchronous velocity is v + dt/2 F/m, i.e. velocity_verlet.hpp). The first kick is half a
// step (dt_{-1} = 0), which is what makes positions second order from exact initial data; with
// a full first kick the same loop is symplectic Euler (first order).
// Second order in q; exact for a constant force (q_n = q_0 + v_0 t + a t^2/2 to round-off).
// Symplectic, dt_crit = 2/omega.
//
// Force evaluation: once per step, at (q_{n+1}, v_{n+1/2}, t + dt), then commit; for an
// incremental tangential spring v_{n+1/2} dt is exactly q_{n+1} - q_n. `initialize` evaluates at
// the start state without committing.
#pragma once

#include "block_ops.hpp"
#include "system.hpp"

namespace vdem {

struct Leapfrog {
  static constexpr int order = 2;
  static constexpr const char* name = "leapfrog";

  template <MechanicalSystem S>
  void initialize(S& s, double t) {
    previous_dt_ = 0;
    s.compute_forces(t);
  }

  template <MechanicalSystem S>
  void step(S& s, double t, double dt) {
    integrators::kick_drift_all(s, 0.5 * (previous_dt_ + dt), dt);
    s.compute_forces(t + dt);
    s.commit();
    previous_dt_ = dt;
  }

 private:
  double previous_dt_ = 0;  // [T] length of the last accepted step; 0 before the first
};

}  // namespace vdem
