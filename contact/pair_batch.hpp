// vdem — the hot contact loop as one kernel: a range of candidate disk pairs (i < j), read from
// structure-of-arrays particle data, evaluated with one ContactModel, each pair's loads written to
// its own slot. It fuses disk_disk (geometry.hpp), the model's laws and moment_update
// (moment_update.hpp) and is tested against exactly that composition (test_pair_batch.cpp).
//
// Why a fused kernel: the composition builds a Disk per side (seven loads), a ContactKinematics
// with quantities no law reads (m*, the lever vectors) and branches per pair. Here every pair runs
// the same branch-free arithmetic — min/max/selects only, one sqrt and one reciprocal (plus one
// division for R* when the model rolls) — so the loop vectorises; a pair that does not touch is
// computed and then masked. With the contact point in the middle of the overlap the algebra
// simplifies (SPEC §1, docs/conventions.md): with a_i = R_i - overlap/2, a_j = R_j - overlap/2,
//   v_t = (v_i - v_j).t - (a_i omega_i + a_j omega_j),
//   torque on i = -a_i f_s + couple,   torque on j = -a_j f_s - couple,
// because r_i x (f_n n + f_s t) = -a_i f_s and r_j x (...) = a_j f_s for unit n.
//
// Slots (PairLoads, one entry per pair in each array): force on i (x, y), torque on i, torque on
// j; j receives minus the force. A pair that does not touch writes zeros and a fresh history, and
// books the energy its springs held as dissipated (its history is lost; Simulation::release does
// the same for walls and the punch).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "../kernels/branchless.hpp"
#include "../kernels/neighbor_grid.hpp"
#include "../kernels/openmp.hpp"
#include "model.hpp"

namespace vdem {

// Particle arrays as the pair kernel reads them (all of length >= the largest index).
struct PairParticles {
  const double* x;      // [L]
  const double* y;      // [L]
  const double* vx;     // [L/T]
  const double* vy;     // [L/T]
  const double* omega;  // [1/T]
};

// The radii of each pair, indexed by pair like the loads: they change only when the list does,
// so they are laid out once per list (pair_radii) and streamed, not gathered from the particles
// at every evaluation, and the rolling law's R* = R_i R_j / (R_i + R_j) costs no division.
struct PairRadii {
  const double* ri;     // [L] > 0, radius of i
  const double* rj;     // [L] > 0, radius of j
  const double* r_eff;  // [L] R_i R_j / (R_i + R_j)
};

// Per-pair radii of `pairs` from the particle radii, into the three arrays (resized).
inline void pair_radii(const double* radius, const PairIndex* pairs, std::size_t n,
                       std::vector<double>& ri, std::vector<double>& rj,
                       std::vector<double>& r_eff) {
  ri.resize(n);
  rj.resize(n);
  r_eff.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    ri[k] = radius[pairs[k].i];
    rj[k] = radius[pairs[k].j];
    r_eff[k] = ri[k] * rj[k] / (ri[k] + rj[k]);
  }
}

struct PairBatchSummary {
  Dissipation dissipated;          // this evaluation's losses, including released springs
  std::size_t contacts = 0;        // touching pairs
  std::size_t coincident = 0;      // touching pairs with coincident centres (an error)
  double worst_overlap_ratio = 0;  // largest overlap / smaller radius among touching pairs
};

// Each pair's load, structure of arrays indexed by pair.
struct PairLoads {
  double* fx;        // [F] force on i, x
  double* fy;        // [F] force on i, y
  double* torque_i;  // [F L]
  double* torque_j;  // [F L]
};

namespace detail {

// A block of pairs' inputs, copied to contiguous arrays (L1-resident: 8 KB) so that the law
// arithmetic runs on whole vectors. The copy is scalar on purpose: on the machines measured
// (docs/performance.md) eight-wide gathers cost more than the loads they replace.
inline constexpr std::size_t pair_block = 128;
struct alignas(64) PairBlock {
  double dx[pair_block], dy[pair_block];    // [L] x_i - x_j
  double dvx[pair_block], dvy[pair_block];  // [L/T] v_i - v_j
  double wi[pair_block], wj[pair_block];    // [1/T]
};

[[gnu::noinline, gnu::optimize("no-tree-vectorize")]] inline void load_pair_block(
    const PairParticles& p, const PairIndex* __restrict pairs, std::size_t n,
    PairBlock& __restrict b) noexcept {
  for (std::size_t m = 0; m < n; ++m) {
    const std::uint32_t i = pairs[m].i, j = pairs[m].j;
    b.dx[m] = p.x[i] - p.x[j];
    b.dy[m] = p.y[i] - p.y[j];
    b.dvx[m] = p.vx[i] - p.vx[j];
    b.dvy[m] = p.vy[i] - p.vy[j];
    b.wi[m] = p.omega[i];
    b.wj[m] = p.omega[j];
  }
}

template <class Model>
inline void evaluate_pair_block(const typename Model::Coefficients& c, double dt,
                                const PairBlock& __restrict b, const PairRadii& r, std::size_t n,
                                const typename Model::History* __restrict h,
                                typename Model::History* __restrict next, const PairLoads& load,
                                PairBatchSummary& sum) noexcept {
  double* __restrict lfx = load.fx;
  double* __restrict lfy = load.fy;
  double* __restrict lti = load.torque_i;
  double* __restrict ltj = load.torque_j;
  const double* __restrict pri = r.ri;
  const double* __restrict prj = r.rj;
  const double* __restrict preff = r.r_eff;
  double loss_n = 0, loss_s = 0, loss_r = 0, worst = 0;
  std::size_t contacts = 0, coincident = 0;
  VDEM_PRAGMA(omp simd reduction(+ : loss_n, loss_s, loss_r, contacts, coincident)
                  reduction(max : worst))
  for (std::size_t m = 0; m < n; ++m) {
    const double ri = pri[m], rj = prj[m];
    const double dx = b.dx[m], dy = b.dy[m];
    const double reach = ri + rj;
    const double dist2 = dx * dx + dy * dy;
    const bool touch = !(dist2 >= reach * reach);  // NaN positions count as touching: caught
    const double dist = std::sqrt(dist2);
    const double inv = 1.0 / dist;
    const double nx = dx * inv, ny = dy * inv;
    const double overlap = reach - dist;
    const typename Model::History& old = h[m];
    // Written field by field: a History local copied at the end stops the vectoriser.
    typename Model::History& fresh = next[m];
    const auto nr = Model::NormalLaw::evaluate(c.normal, old.normal, overlap);
    const double fn = nr.force;
    double fs = 0, ti = 0, tj = 0, s_loss = 0, s_release = 0, r_loss = 0, r_release = 0;
    fresh.normal.max_overlap = touch ? nr.next.max_overlap : 0.0;
    if constexpr (Model::has_tangential) {
      const double ai = ri - 0.5 * overlap, aj = rj - 0.5 * overlap;
      const double vt = b.dvx[m] * -ny + b.dvy[m] * nx - (ai * b.wi[m] + aj * b.wj[m]);
      const auto tr = Model::TangentialLaw::evaluate(c.tangential, old.tangential, vt, fn, dt);
      fs = tr.force;
      fresh.tangential.force = touch ? tr.next.force : 0.0;
      s_loss = tr.dissipated;
      s_release = Model::TangentialLaw::stored_energy(c.tangential, old.tangential);
      ti = -ai * fs;
      tj = -aj * fs;
    }
    if constexpr (Model::has_rolling) {
      const double r_eff = preff[m];
      const auto rr =
          Model::RollingLaw::evaluate(c.rolling, old.rolling, b.wi[m] - b.wj[m], fn, r_eff, dt);
      fresh.rolling.moment = touch ? rr.next.moment : 0.0;
      r_loss = rr.dissipated;
      r_release = Model::RollingLaw::stored_energy(c.rolling, old.rolling, r_eff);
      ti += rr.torque;
      tj -= rr.torque;
    }
    lfx[m] = branchless::keep_if(touch, fn * nx - fs * ny);
    lfy[m] = branchless::keep_if(touch, fn * ny + fs * nx);
    lti[m] = branchless::keep_if(touch, ti);
    ltj[m] = branchless::keep_if(touch, tj);
    loss_n += touch ? nr.dissipated : 0.0;
    loss_s += touch ? s_loss : s_release;
    loss_r += touch ? r_loss : r_release;
    contacts += touch ? 1 : 0;
    coincident += (touch & (dist2 == 0)) ? 1 : 0;
    worst = branchless::max(worst, touch ? overlap / branchless::min(ri, rj) : 0.0);
  }
  sum.dissipated += Dissipation{loss_n, loss_s, loss_r};
  sum.contacts += contacts;
  sum.coincident += coincident;
  sum.worst_overlap_ratio = branchless::max(sum.worst_overlap_ratio, worst);
}

}  // namespace detail

// Evaluate pairs[begin, end): loads into slot k of `load`, the step's histories into next[k].
// Pure in the history (h is read, next written); a contact with coincident centres writes
// non-finite loads and is counted in `coincident` for the caller to report. The result depends on
// begin and end only through the blocks of detail::pair_block pairs summed in order.
template <class Model>
[[nodiscard]] inline PairBatchSummary evaluate_pairs(
    const typename Model::Coefficients& c, double dt, const PairParticles& p, const PairRadii& r,
    const PairIndex* pairs, const typename Model::History* h, typename Model::History* next,
    const PairLoads& load, std::size_t begin, std::size_t end) noexcept {
  PairBatchSummary sum;
  detail::PairBlock block;
  for (std::size_t base = begin; base < end; base += detail::pair_block) {
    const std::size_t n = std::min(detail::pair_block, end - base);
    detail::load_pair_block(p, pairs + base, n, block);
    const PairLoads at{load.fx + base, load.fy + base, load.torque_i + base, load.torque_j + base};
    const PairRadii rb{r.ri + base, r.rj + base, r.r_eff + base};
    detail::evaluate_pair_block<Model>(c, dt, block, rb, n, h + base, next + base, at, sum);
  }
  return sum;
}

}  // namespace vdem
