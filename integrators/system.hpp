// vdem — what a time integrator sees of a mechanical system.
// A system is a set of scalar degrees of freedom grouped in blocks (e.g. x, y and angle of every
// disk), each block holding contiguous positions q, velocities v, inverse masses and forces.
// The stepper moves q and v; the system evaluates forces from the current q, v and time without
// committing any contact history, and commits once per accepted step.
#pragma once

#include <concepts>
#include <cstddef>
#include <span>

namespace vdem {

struct DofBlock {
  double* q = nullptr;               // [L] or [rad] positions
  double* v = nullptr;               // [L/T] or [1/T] velocities
  const double* inv_mass = nullptr;  // [1/M] or [1/(M L^2)]; 0 = fixed or prescribed
  const double* force = nullptr;     // [F] or [F L], filled by compute_forces
  std::size_t n = 0;
};

namespace integrators {
struct RangeKick;  // the end of a velocity Verlet step on a range of elements (block_ops.hpp)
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
// It applies `kick` (a RangeKick, integrators/block_ops.hpp) to each range of a partition of the
// elements once their forces are final, on whichever thread gathered them, unless the evaluation
// fails. When kick.drifts, the system may prepare its next evaluation (at kick.next_time) from each
// range at once: the next call must then be that evaluation, in the same region, with no change to
// q or v in between. An error is kept rather than thrown out of the region: every thread gets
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
