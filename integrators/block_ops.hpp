// vdem — the elementwise updates every stepper is made of, one DofBlock at a time.
// Each is a single flat loop over contiguous arrays with no aliasing between q, v and force, so
// the compiler vectorises it. Inverse mass 0 means a fixed or prescribed DOF: its velocity is
// never changed by a kick, and a drift moves it with whatever velocity the system prescribes.
#pragma once

#include <cstddef>
#include <span>

#include "system.hpp"

namespace vdem::integrators {

// v <- v + h * force / m   (h [T])
inline void kick(const DofBlock& b, double h) noexcept {
  double* __restrict v = b.v;
  const double* __restrict w = b.inv_mass;
  const double* __restrict f = b.force;
  for (std::size_t i = 0; i < b.n; ++i) v[i] += h * w[i] * f[i];
}

// q <- q + h * v   (h [T])
inline void drift(const DofBlock& b, double h) noexcept {
  double* __restrict q = b.q;
  const double* __restrict v = b.v;
  for (std::size_t i = 0; i < b.n; ++i) q[i] += h * v[i];
}

template <class S>
void kick_all(S& s, double h) noexcept {
  const auto& blocks = s.dof_blocks();  // binds a returned-by-value container for the loop
  for (const DofBlock& b : std::span<const DofBlock>(blocks)) kick(b, h);
}

template <class S>
void drift_all(S& s, double h) noexcept {
  const auto& blocks = s.dof_blocks();
  for (const DofBlock& b : std::span<const DofBlock>(blocks)) drift(b, h);
}

}  // namespace vdem::integrators
