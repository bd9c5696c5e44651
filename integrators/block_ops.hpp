// vdem — the elementwise updates every stepper is made of, one DofBlock at a time.
// Each is a single flat loop over contiguous arrays with no aliasing between q, v and force, so
// the compiler vectorises it. Inverse mass 0 means a fixed or prescribed DOF: its velocity is
// never changed by a kick, and a drift moves it with whatever velocity the system prescribes.
#pragma once

#include <cstddef>
#include <span>
#include <utility>

#include "../kernels/openmp.hpp"
#include "system.hpp"

namespace vdem::integrators {

// Inside an OpenMP parallel region the loops below share their elements among the threads
// (orphaned `omp for`, static schedule, no barrier); outside one they run on the calling thread.
// Each element is updated alone, so the result is the same for any thread count.

// v <- v + h * force / m   (h [T])
inline void kick(const DofBlock& b, double h) noexcept {
  double* __restrict v = b.v;
  const double* __restrict w = b.inv_mass;
  const double* __restrict f = b.force;
  VDEM_PRAGMA(omp for simd schedule(static) nowait)
  for (std::size_t i = 0; i < b.n; ++i) v[i] += h * w[i] * f[i];
}

// v <- v + h * force / m, then q <- q + dt * v: kick then drift in one pass, element by element
// exactly as kick() followed by drift().
inline void kick_drift(const DofBlock& b, double h, double dt) noexcept {
  double* __restrict q = b.q;
  double* __restrict v = b.v;
  const double* __restrict w = b.inv_mass;
  const double* __restrict f = b.force;
  VDEM_PRAGMA(omp for simd schedule(static) nowait)
  for (std::size_t i = 0; i < b.n; ++i) {
    v[i] += h * w[i] * f[i];
    q[i] += dt * v[i];
  }
}

// This thread's contiguous share [begin, end) of n elements: n t / T to n (t + 1) / T for thread t
// of a team of T; outside a region, all of them. A SharedForceSystem may rely on it (see
// integrators/system.hpp).
[[nodiscard]] inline std::pair<std::size_t, std::size_t> thread_share(std::size_t n) noexcept {
#if defined(_OPENMP)
  const auto threads = std::size_t(omp_get_num_threads());
  const auto me = std::size_t(omp_get_thread_num());
  return {n * me / threads, n * (me + 1) / threads};
#else
  return {0, n};
#endif
}

// kick() and kick_drift() on elements [first, last) only, on the calling thread.
inline void kick_range(const DofBlock& b, double h, std::size_t first, std::size_t last) noexcept {
  double* __restrict v = b.v;
  const double* __restrict w = b.inv_mass;
  const double* __restrict f = b.force;
  VDEM_PRAGMA(omp simd)
  for (std::size_t i = first; i < last; ++i) v[i] += h * w[i] * f[i];
}
inline void kick_drift_range(const DofBlock& b, double h, double dt, std::size_t first,
                             std::size_t last) noexcept {
  double* __restrict q = b.q;
  double* __restrict v = b.v;
  const double* __restrict w = b.inv_mass;
  const double* __restrict f = b.force;
  VDEM_PRAGMA(omp simd)
  for (std::size_t i = first; i < last; ++i) {
    v[i] += h * w[i] * f[i];
    q[i] += dt * v[i];
  }
}

// kick_drift on this thread's share of the block's elements (thread_share), with no work-sharing
// construct: the elements each thread moves are known to the system it moves.
inline void kick_drift_share(const DofBlock& b, double h, double dt) noexcept {
  const auto [begin, end] = thread_share(b.n);
  kick_drift_range(b, h, dt, begin, end);
}

// The end of a velocity Verlet step on elements [first, last) of each block, and, when `drifts`,
// the start of the next, in one pass: v <- v + kick F/m, then v <- v + next_kick F/m and
// q <- q + dt v. Element by element it is kick() then kick_drift(): the same bits.
// A SharedForceSystem (system.hpp) calls it on each range of elements as soon as their forces
// are final, while they are in cache; `next_time` is the time of the evaluation the drift is for.
struct RangeKick {
  std::span<const DofBlock> blocks;
  double kick = 0;       // [T] this step's last half-kick
  bool drifts = false;   // whether the next step's kick and drift follow
  double next_kick = 0;  // [T]
  double dt = 0;         // [T] the next step's drift
  double next_time = 0;  // [T] the next evaluation's time (when drifts)
  void operator()(std::size_t first, std::size_t last) const noexcept {
    for (const DofBlock& b : blocks) {
      if (!drifts) {
        kick_range(b, kick, first, last);
        continue;
      }
      double* __restrict q = b.q;
      double* __restrict v = b.v;
      const double* __restrict w = b.inv_mass;
      const double* __restrict f = b.force;
      const double h = kick, h2 = next_kick, d = dt;
      VDEM_PRAGMA(omp simd)
      for (std::size_t i = first; i < last; ++i) {
        double vi = v[i];
        vi += h * w[i] * f[i];
        vi += h2 * w[i] * f[i];
        v[i] = vi;
        q[i] += d * vi;
      }
    }
  }
};

// Systems this large update their blocks with all threads: one parallel region per call.
inline constexpr std::size_t parallel_dofs = 8192;

[[nodiscard]] inline std::size_t total_dofs(std::span<const DofBlock> blocks) noexcept {
  std::size_t n = 0;
  for (const DofBlock& b : blocks) n += b.n;
  return n;
}

// Whether work over these blocks is shared among threads: only when there are several and the
// system is large enough to repay a parallel region. The test must stay outside the pragma: `omp
// parallel if (false)` still starts a one-thread team, ~1 us per call here, 30x the whole step of
// a two-disk collision; and on two threads a 400-disk punch step took 3.5x its one-thread time
// (bench_integrators WorkPrecision/punch_400/leapfrog/2, 28.1 against 8.0 ms per run).
[[nodiscard]] inline bool use_threads(std::span<const DofBlock> blocks) noexcept {
  return total_dofs(blocks) >= parallel_dofs && several_threads();
}

// f(block) for every block: with all threads (one parallel region) when use_threads, else on the
// calling thread.
template <class S, class F>
void on_all_blocks(S& s, F&& f) noexcept {
  const auto& blocks = s.dof_blocks();  // binds a returned-by-value container for the loop
  const std::span<const DofBlock> bs(blocks);
  run_region(use_threads(bs), [&] {
    for (const DofBlock& b : bs) f(b);
  });
}

template <class S>
void kick_all(S& s, double h) noexcept {
  on_all_blocks(s, [h](const DofBlock& b) { kick(b, h); });
}

template <class S>
void kick_drift_all(S& s, double h, double dt) noexcept {
  on_all_blocks(s, [h, dt](const DofBlock& b) { kick_drift(b, h, dt); });
}

}  // namespace vdem::integrators
