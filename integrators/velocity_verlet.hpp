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

#include <span>

#include "../kernels/openmp.hpp"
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
    if constexpr (SharedForceSystem<S>) {
      // The whole step in one parallel region. Each thread kicks and drifts its thread_share of
      // every block, and the system synchronises before it reads other threads' elements (the
      // SharedForceSystem contract); the last kick shares the elements as kick_all does. Every
      // element is updated alone, so the result is the same.
      const auto& blocks = s.dof_blocks();
      const std::span<const DofBlock> bs(blocks);
      auto whole_step = [&] {
        for (const DofBlock& b : bs) integrators::kick_drift_share(b, 0.5 * dt, dt);
        if (s.compute_forces_shared(t + dt)) {
          VDEM_PRAGMA_THREADS(omp single nowait)
          s.commit();
          for (const DofBlock& b : bs) integrators::kick(b, 0.5 * dt);
        }
      };
      run_region(integrators::use_threads(bs), whole_step);
      s.rethrow_shared_failure();
    } else {
      integrators::kick_drift_all(s, 0.5 * dt, dt);
      s.compute_forces(t + dt);
      s.commit();
      integrators::kick_all(s, 0.5 * dt);
    }
  }
};

}  // namespace vdem
