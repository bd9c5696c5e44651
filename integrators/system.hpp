// vdem — what a time integrator sees of a mechanical system.
// A system is a set of scalar degrees of freedom grouped in blocks (e.g. x, y and angle of every
// disk), each block holding contiguous positions q, velocities v, inverse masses and forces.
// The stepper moves q and v; the system evaluates forces from the current q, v and time without
// committing any contact history, and commits once per accepted step.
#pragma once

#include <concepts>
#include <cstddef>
#include <span>

#include "../kernels/openmp.hpp"

namespace vdem {

struct DofBlock {
  double* q = nullptr;               // [L] or [rad] positions
  double* v = nullptr;               // [L/T] or [1/T] velocities
  const double* inv_mass = nullptr;  // [1/M] or [1/(M L^2)]; 0 = fixed or prescribed
  const double* force = nullptr;     // [F] or [F L], filled by compute_forces
  std::size_t n = 0;
};

namespace integrators {

// The end of a velocity Verlet step on elements [first, last) of each block, and, when `drifts`,
// the start of the next, in one pass: v <- v + kick F/m, then v <- v + next_kick F/m and
// q <- q + dt v. Element by element it is block_ops.hpp's kick() then kick_drift(): the same bits.
// A SharedForceSystem (below) calls it on each range of elements as soon as their forces are final,
// while they are in cache; `next_time` is the time of the evaluation the drift is for.
struct RangeKick {
  std::span<const DofBlock> blocks;
  double kick = 0;       // [T] this step's last half-kick
  bool drifts = false;   // whether the next step's kick and drift follow
  double next_kick = 0;  // [T]
  double dt = 0;         // [T] the next step's drift
  double next_time = 0;  // [T] the next evaluation's time (when drifts)
  void operator()(std::size_t first, std::size_t last) const noexcept {
    for (const DofBlock& b : blocks) {
      double* __restrict q = b.q;
      double* __restrict v = b.v;
      const double* __restrict w = b.inv_mass;
      const double* __restrict f = b.force;
      const double h = kick, h2 = next_kick, d = dt;
      if (drifts) {
        VDEM_PRAGMA(omp simd)
        for (std::size_t i = first; i < last; ++i) {
          double vi = v[i];
          vi += h * w[i] * f[i];
          vi += h2 * w[i] * f[i];
          v[i] = vi;
          q[i] += d * vi;
        }
      } else {
        VDEM_PRAGMA(omp simd)
        for (std::size_t i = first; i < last; ++i) v[i] += h * w[i] * f[i];
      }
    }
  }
};

}  // namespace integrators

template <class S>
concept MechanicalSystem = requires(S& s, double t) {
  { s.dof_blocks() } -> std::convertible_to<std::span<const DofBlock>>;
  s.compute_forces(t);  // forces at time t from the current q and v; evaluates, never commits
  s.commit();           // accept the contact history of the last compute_forces
};

// Optionally, a system whose force evaluation runs inside a parallel region that the stepper
// opens, and which takes the end of the step into it, so that a step costs one region and one
// pass over the elements after the forces: every thread of the region calls
// compute_forces_shared(t, kick), which shares its loops among them and ends with a barrier.
// It applies `kick` (a RangeKick) to each range of a partition of the elements once their
// forces are final, on whichever thread gathered them, unless the evaluation fails. When
// kick.drifts, the system may prepare its next evaluation (at kick.next_time) from each range
// at once: the next call must then be that evaluation, in the same region, with no change to q
// or v in between. An error is kept rather than thrown out of the region: every thread gets
// false, and rethrow_shared_failure(), called after the region, throws it. Called outside any
// region, it runs on one thread. Before the first call of a region, each thread may have moved
// its integrators::thread_share of every block with no barrier after: the system may read those
// elements on that thread at once, and synchronises before reading others.
template <class S>
concept SharedForceSystem = MechanicalSystem<S> &&
    requires(S& s, double t, const integrators::RangeKick& kick) {
  { s.compute_forces_shared(t, kick) } -> std::same_as<bool>;
  s.rethrow_shared_failure();
};

}  // namespace vdem
