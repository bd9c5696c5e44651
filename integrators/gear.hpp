// vdem — Gear predictor–corrector for q'' = F(q, t)/m in Nordsieck form (Gear 1971; the DEM
// comparison of Kruggel-Emden et al. 2008). With K values per DOF (q, v, a and K-3 higher
// derivatives) the scheme is of order K-1 on smooth problems: GearPC<5> is "fourth order",
// GearPC<6> "fifth order". GearPC<3> reduces exactly to velocity Verlet.
//
// One step: predict every derivative by its Taylor series (the Pascal-triangle matrix), evaluate
// the force once at the predicted (q, v), then correct every derivative in proportion to the
// acceleration residual Delta = F/m - a_pred:
//   y^(k) += c_k (dt^2/2) k!/dt^k Delta,   k = 0 .. K-1,
// with Gear's coefficients for second-order equations and position-dependent forces. Forces
// that depend on velocity are evaluated at the predicted velocity.
//
// Start-up: `initialize` sets every derivative above the acceleration to zero, which is exact
// for free flight and for rest (how DEM runs start) but costs order on a smooth problem started
// mid-motion; `derivative(block, k)` lets a caller supply exact starting values.
// Not symplectic: on an oscillator its energy drifts (decays) slowly. A piecewise-linear contact
// law (a kink at onset and at the turning point) costs it its high order: see docs/integrators.md.
//
// Force evaluation: once per step at the predicted state (t + dt), then commit; the contact
// history committed is the one evaluated at the predicted state. `initialize` evaluates without
// committing.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "system.hpp"

namespace vdem {

namespace integrators {
// Gear's corrector coefficients c_0 .. c_{K-1} for second-order equations.
template <int K>
struct GearCoefficients;
template <>
struct GearCoefficients<3> {
  static constexpr std::array<double, 3> c{0.0, 1.0, 1.0};
};
template <>
struct GearCoefficients<4> {
  static constexpr std::array<double, 4> c{1.0 / 6, 5.0 / 6, 1.0, 1.0 / 3};
};
template <>
struct GearCoefficients<5> {
  static constexpr std::array<double, 5> c{19.0 / 120, 3.0 / 4, 1.0, 1.0 / 2, 1.0 / 12};
};
template <>
struct GearCoefficients<6> {
  static constexpr std::array<double, 6> c{3.0 / 20,  251.0 / 360, 1.0,
                                           11.0 / 18, 1.0 / 6,     1.0 / 60};
};
}  // namespace integrators

template <int K>
struct GearPC {
  static_assert(K >= 3 && K <= 6, "Gear predictor-corrector with 3 to 6 values");
  static constexpr int order = K - 1;
  static constexpr int values = K;
  static constexpr const char* name = K == 5   ? "gear4"
                                      : K == 6 ? "gear5"
                                      : K == 4 ? "gear3"
                                               : "gear2";

  // Evaluates forces at the start state (no commit), sets a = F/m and zeroes the higher
  // derivatives. Sizes the derivative arrays from the system's blocks.
  template <MechanicalSystem S>
  void initialize(S& s, double t) {
    s.compute_forces(t);
    const auto& blocks = s.dof_blocks();
    const std::span<const DofBlock> bs(blocks);
    for (auto& d : derivs_) d.assign(bs.size(), {});
    for (std::size_t b = 0; b < bs.size(); ++b) {
      for (auto& d : derivs_) d[b].assign(bs[b].n, 0.0);
      double* a = derivs_[0][b].data();
      for (std::size_t i = 0; i < bs[b].n; ++i) a[i] = bs[b].inv_mass[i] * bs[b].force[i];
    }
  }

  // d^k q / dt^k of one block, k = 2 .. K-1 (k = 2 is the acceleration). Valid after initialize.
  [[nodiscard]] std::span<double> derivative(std::size_t block, int k) {
    return derivs_[static_cast<std::size_t>(k - 2)][block];
  }

  template <MechanicalSystem S>
  void step(S& s, double t, double dt) {
    const auto& blocks = s.dof_blocks();
    const std::span<const DofBlock> bs(blocks);
    for (std::size_t b = 0; b < bs.size(); ++b) predict(bs[b], b, dt);
    s.compute_forces(t + dt);
    s.commit();
    for (std::size_t b = 0; b < bs.size(); ++b) correct(bs[b], b, dt);
  }

 private:
  static constexpr int H = K - 2;  // stored derivatives: a, and K-3 above it

  // Taylor coefficients dt^j / j!.
  static std::array<double, K> powers(double dt) {
    std::array<double, K> p{};
    p[0] = 1;
    for (int j = 1; j < K; ++j) p[j] = p[j - 1] * dt / j;
    return p;
  }

  // Pointers to the K arrays of one block: q, v and the stored derivatives (unused ones null).
  std::array<double*, 6> arrays(const DofBlock& blk, std::size_t b) {
    std::array<double*, 6> y{};
    y[0] = blk.q;
    y[1] = blk.v;
    for (int k = 0; k < H; ++k) y[k + 2] = derivs_[k][b].data();
    return y;
  }

  void predict(const DofBlock& blk, std::size_t b, double dt) {
    const auto y = arrays(blk, b);
    predict_kernel(blk.n, powers(dt), y[0], y[1], y[2], y[3], y[4], y[5]);
  }

  // Separate __restrict parameters (not an array of pointers) let the compiler vectorise.
  static void predict_kernel(std::size_t n, const std::array<double, K> p, double* __restrict y0,
                             double* __restrict y1, double* __restrict y2, double* __restrict y3,
                             double* __restrict y4, double* __restrict y5) noexcept {
    for (std::size_t i = 0; i < n; ++i) {
      std::array<double, K> y{};
      y[0] = y0[i];
      y[1] = y1[i];
      y[2] = y2[i];
      if constexpr (K > 3) y[3] = y3[i];
      if constexpr (K > 4) y[4] = y4[i];
      if constexpr (K > 5) y[5] = y5[i];
      // y^(k) <- sum_{j >= k} y^(j) dt^(j-k)/(j-k)!, in increasing k so each uses old values.
      for (int k = 0; k < K; ++k)
        for (int j = k + 1; j < K; ++j) y[k] += y[j] * p[j - k];
      y0[i] = y[0];
      y1[i] = y[1];
      y2[i] = y[2];
      if constexpr (K > 3) y3[i] = y[3];
      if constexpr (K > 4) y4[i] = y[4];
      if constexpr (K > 5) y5[i] = y[5];
    }
  }

  void correct(const DofBlock& blk, std::size_t b, double dt) {
    constexpr auto c = integrators::GearCoefficients<K>::c;
    // Scale of the correction of y^(k): c_k (dt^2/2) k! / dt^k.
    std::array<double, K> g{};
    double fact = 1, dtk = 1;
    for (int k = 0; k < K; ++k) {
      if (k > 0) {
        fact *= k;
        dtk *= dt;
      }
      g[k] = c[k] * 0.5 * dt * dt * fact / dtk;
    }
    const auto y = arrays(blk, b);
    correct_kernel(blk.n, g, blk.inv_mass, blk.force, y[0], y[1], y[2], y[3], y[4], y[5]);
  }

  static void correct_kernel(std::size_t n, const std::array<double, K> g,
                             const double* __restrict w, const double* __restrict f,
                             double* __restrict y0, double* __restrict y1, double* __restrict y2,
                             double* __restrict y3, double* __restrict y4,
                             double* __restrict y5) noexcept {
    for (std::size_t i = 0; i < n; ++i) {
      const double delta = w[i] * f[i] - y2[i];
      y0[i] += g[0] * delta;
      y1[i] += g[1] * delta;
      y2[i] += g[2] * delta;
      if constexpr (K > 3) y3[i] += g[3] * delta;
      if constexpr (K > 4) y4[i] += g[4] * delta;
      if constexpr (K > 5) y5[i] += g[5] * delta;
    }
  }

  // derivs_[k][block][i] = d^(k+2) q_i / dt^(k+2)
  std::array<std::vector<std::vector<double>>, H> derivs_{};
};

using Gear4 = GearPC<5>;  // "fourth-order" Gear, 5 values
using Gear5 = GearPC<6>;  // "fifth-order" Gear, 6 values

}  // namespace vdem
