// vdem — the hot contact loop as one kernel: a range of candidate disk pairs (i < j), read from
// structure-of-arrays particle data, evaluated with one ContactModel, each pair's loads written to
// its own slot. The model's parameters are one law set for every pair, or a table of law sets
// with an entry per pair (PairLawTable: pairs of particle types); the law loops are the same. It
// fuses disk_disk (geometry.hpp), the model's laws and moment_update (moment_update.hpp) and is
// tested against exactly that composition (test_pair_batch.cpp).
//
// Why a fused kernel: the composition builds a Disk per side (seven loads), a ContactKinematics
// with quantities no law reads (m*, the lever vectors) and branches per pair. Here every pair runs
// the same branch-free arithmetic — min/max/selects only, one sqrt, one reciprocal and one
// division (the overlap ratio; R* is laid out per pair) — so the loops vectorise; a pair that does
// not touch is computed and then masked. With the contact point in the middle of the overlap the
// algebra simplifies (docs/conventions.md): with a_i = R_i - overlap/2, a_j = R_j - overlap/2,
//   v_t = (v_i - v_j).t - (a_i omega_i + a_j omega_j),
//   torque on i = -a_i f_s + couple,   torque on j = -a_j f_s - couple,
// because r_i x (f_n n + f_s t) = -a_i f_s and r_j x (...) = a_j f_s for unit n.
//
// Slots (PackedPairLoad, one 32-byte record per pair): force on i (x, y), torque on i, torque on j;
// j receives minus the force. A pair that does not touch writes zeros and a fresh history, and
// books the energy its springs held as dissipated (its history is lost; RigidSides::release does
// the same for walls and the punch). It needs no code of its own: with its normal force, sliding
// and rolling rates masked to zero, each spring's cap is zero and the capped update releases it
// whole, its loss (m^2 / 2k, the stored energy) the same bits as stored_energy gives.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include "../kernels/branchless.hpp"
#include "../kernels/buffers.hpp"
#include "../kernels/double4.hpp"
#include "../kernels/neighbor_grid.hpp"
#include "../kernels/simd.hpp"
#include "model.hpp"
#include "pair_history.hpp"

namespace vdem {

// Position and velocity of one particle, packed so that one 32-byte load brings all four: the
// pair kernel's copy then takes x_i - x_j, y_i - y_j, vx_i - vx_j and vy_i - vy_j with one
// vector subtraction per pair and transposes four pairs at a time (pack_kinematics fills it from
// the structure-of-arrays particle data before each evaluation).
struct alignas(32) PackedKinematics {
  double x, y;    // [L]
  double vx, vy;  // [L/T]
};

// out[k] = {x[k], y[k], vx[k], vy[k]} for k in [begin, end).
inline void pack_kinematics(const double* __restrict x, const double* __restrict y,
                            const double* __restrict vx, const double* __restrict vy,
                            std::size_t begin, std::size_t end,
                            PackedKinematics* __restrict out) noexcept {
  for (std::size_t k = begin; k < end; ++k) out[k] = {x[k], y[k], vx[k], vy[k]};
}

// Particle data as the pair kernel reads them (all of length >= the largest index).
struct PairParticles {
  const PackedKinematics* xv;  // positions and velocities (pack_kinematics)
  const double* omega;         // [1/T]
};

// The radii of each pair, indexed by pair like the loads: they change only when the list does,
// so they are laid out once per list (pair_radii) and streamed, not gathered from the particles
// at every evaluation, and the rolling law's R* = R_i R_j / (R_i + R_j) costs no division.
struct PairRadii {
  const double* ri;               // [L] > 0, radius of i
  const double* rj;               // [L] > 0, radius of j
  const double* r_eff;            // [L] R_i R_j / (R_i + R_j)
  const double* m_eff = nullptr;  // [M] m_i m_j / (m_i + m_j), for a law that needs it
};

// Per-pair radii of `pairs` from the particle radii, into the three arrays (resized).
inline void pair_radii(const double* radius, const PairIndex* pairs, std::size_t n,
                       std::vector<double>& ri, std::vector<double>& rj,
                       std::vector<double>& r_eff) {
  resize_reusing(ri, n);
  resize_reusing(rj, n);
  resize_reusing(r_eff, n);
  for (std::size_t k = 0; k < n; ++k) {
    ri[k] = radius[pairs[k].i];
    rj[k] = radius[pairs[k].j];
    r_eff[k] = ri[k] * rj[k] / (ri[k] + rj[k]);
  }
}

// Per-pair effective masses m* = m_i m_j / (m_i + m_j) of `pairs` (resized), laid out with the
// radii for a normal law that needs m* (needs_effective_mass).
inline void pair_masses(const double* mass, const PairIndex* pairs, std::size_t n,
                        std::vector<double>& m_eff) {
  resize_reusing(m_eff, n);
  for (std::size_t k = 0; k < n; ++k) {
    const double mi = mass[pairs[k].i], mj = mass[pairs[k].j];
    m_eff[k] = mi * mj / (mi + mj);
  }
}

struct PairBatchSummary {
  Dissipation dissipated;          // this evaluation's losses, including released springs (zero
                                   // for a model without the ledger: Model::books_losses)
  std::size_t contacts = 0;        // touching pairs
  std::size_t coincident = 0;      // touching pairs with coincident centres (an error)
  double worst_overlap_ratio = 0;  // largest overlap / smaller radius among touching pairs
};

// One pair's load, a 32-byte record per pair: the gather reads a pair's whole load with one
// vector load (as four separate arrays it was four loads from four cache lines).
struct alignas(32) PackedPairLoad {
  double fx, fy;    // [F] force on i; j receives minus it
  double torque_i;  // [F L]
  double torque_j;  // [F L]
};

// How evaluate_pairs writes the load records: `cached` (plain stores), or `streamed`
// (non-temporal stores, past the caches, where the machine has them): for a list whose step
// streams more data than the caches hold, the records would be evicted before the gather reads
// them, and a plain store first reads each line it writes. The same bits either way.
enum class LoadStores { cached, streamed };

// The loads of a list of n pairs (slot k is pair k), followed by the two records that the
// gather's unused slots read (PairAdjacency). Adding them changes no sum's bits: x + (-0.0) is x
// for every x, -0.0 included. The j side subtracts the force, so its pad's force is +0.0.
class PairLoadBuffer {
 public:
  static constexpr PackedPairLoad j_pad{0.0, 0.0, -0.0, -0.0};
  static constexpr PackedPairLoad i_pad{-0.0, -0.0, -0.0, -0.0};
  void resize(std::size_t n_pairs) {
    resize_reusing(slots_, n_pairs + 2);
    slots_[n_pairs] = j_pad;
    slots_[n_pairs + 1] = i_pad;
  }
  [[nodiscard]] std::size_t pairs() const noexcept {
    return slots_.empty() ? 0 : slots_.size() - 2;
  }
  [[nodiscard]] PackedPairLoad* data() noexcept { return slots_.data(); }
  [[nodiscard]] const PackedPairLoad* data() const noexcept { return slots_.data(); }
  [[nodiscard]] PackedPairLoad& operator[](std::size_t k) noexcept { return slots_[k]; }
  [[nodiscard]] const PackedPairLoad& operator[](std::size_t k) const noexcept { return slots_[k]; }

 private:
  std::vector<PackedPairLoad> slots_;
};

// A table of law sets for a list of pairs whose particles have types: the distinct law sets
// (`entries`, as prepared by Model::prepare) and, per pair of the list (indexed like the loads and
// laid out with the PairRadii when the list is built), the entry of its pair of types. A pair
// whose entry does not run a law the model compiles (K^s = 0 or K^m = 0) gets exactly zero force,
// torque and loss from it (tangential_coulomb.hpp, rolling_spring.hpp).
template <class Model>
struct PairLawTable {
  const typename Model::Coefficients* entries;
  const std::uint16_t* pair_entry;  // per pair: index into entries
};

namespace detail {

inline constexpr std::size_t pair_block = 128;  // pairs per block of the kernel

// A law set as the doubles it is made of (every law's Coefficients holds doubles only).
template <class Model>
inline constexpr std::size_t coefficient_count = sizeof(typename Model::Coefficients) /
                                                 sizeof(double);
template <class Model>
using CoefficientArray = std::array<double, coefficient_count<Model>>;
// The block's law sets by column (field f of pair m at f * pair_block + m), so that the law loops
// load each field of consecutive pairs as one vector (as an array of structures the loops were
// left scalar). The law loops take pair m's coefficients of one law through law_part: the one law
// set of an untyped list, or that law's columns of the block rebuilt into its Coefficients (only
// its own fields: rebuilding the whole law set per law left it to the stack).
template <class Model>
struct BlockLaws {
  using Coefficients = typename Model::Coefficients;
  static_assert(std::is_trivially_copyable_v<Coefficients> &&
                sizeof(Coefficients) == sizeof(CoefficientArray<Model>));
  const double* __restrict column;  // coefficient_count<Model> x pair_block
};
// Part 0, 1, 2: the normal, tangential, rolling law of Model; its fields follow those of the
// parts before it in Model::Coefficients (doubles only, empty laws taking no space).
template <class Model, std::size_t Part>
using LawOf =
    std::tuple_element_t<Part, std::tuple<typename Model::NormalLaw, typename Model::TangentialLaw,
                                          typename Model::RollingLaw>>;
template <class Model, std::size_t Part>
inline constexpr std::size_t law_fields = std::is_empty_v<typename LawOf<Model, Part>::Coefficients>
                                              ? 0
                                              : sizeof(typename LawOf<Model, Part>::Coefficients) /
                                                    sizeof(double);
template <std::size_t Part, class Model>
[[nodiscard]] inline const auto& law_part(const typename Model::Coefficients& c,
                                          std::size_t) noexcept {
  if constexpr (Part == 0)
    return c.normal;
  else if constexpr (Part == 1)
    return c.tangential;
  else
    return c.rolling;
}
template <std::size_t Part, class Model>
[[nodiscard]] inline auto law_part(const BlockLaws<Model>& c, std::size_t m) noexcept {
  static_assert(law_fields<Model, 0> + law_fields<Model, 1> + law_fields<Model, 2> ==
                coefficient_count<Model>);
  constexpr std::size_t first = Part == 0   ? 0
                                : Part == 1 ? law_fields<Model, 0>
                                            : law_fields<Model, 0> + law_fields<Model, 1>;
  std::array<double, law_fields<Model, Part>> a;
  for (std::size_t f = 0; f < a.size(); ++f) a[f] = c.column[(first + f) * pair_block + m];
  return std::bit_cast<typename LawOf<Model, Part>::Coefficients>(a);
}

// A block of pairs' inputs, copied to contiguous arrays (L1-resident: 6 KB) so that the law
// arithmetic runs on whole vectors. The copy is not left to the vectoriser on purpose: on the
// machines measured (docs/performance.md) eight-wide gathers cost more than the loads they
// replace. With GCC or Clang it loads each side's packed record whole, subtracts, and transposes
// four pairs into four vector stores; the subtraction is the same per component, so the block is
// bitwise that of the scalar copy, which takes the rest (and everything with other compilers).
struct alignas(64) PairBlock {
  double dx[pair_block], dy[pair_block];    // [L] x_i - x_j
  double dvx[pair_block], dvy[pair_block];  // [L/T] v_i - v_j
  double wi[pair_block], wj[pair_block];    // [1/T]
};
// The block's loads as the vector loop writes them, one array per component (a record written
// from the `omp simd` loop becomes one scalar store per component and lane); store_pair_loads
// transposes them into the PackedPairLoad records.
struct alignas(64) PairBlockLoads {
  double fx[pair_block], fy[pair_block];  // [F]
  double ti[pair_block], tj[pair_block];  // [F L]
};

#if defined(__clang__)
[[gnu::noinline]]  // Clang has no optimize attribute
#else
[[gnu::noinline, gnu::optimize("no-tree-vectorize")]]
#endif
inline void
load_pair_block(const PairParticles& p, const PairIndex* __restrict pairs, std::size_t n,
                PairBlock& __restrict b) noexcept {
  std::size_t m = 0;
  const PackedKinematics* __restrict xv = p.xv;
  const double* __restrict w = p.omega;
#if VDEM_HAVE_DOUBLE4
  using simd4::Double4, simd4::shuffle;
  static_assert(sizeof(PackedKinematics) == sizeof(Double4));
  auto at = [xv](std::uint32_t k) { return simd4::load(xv + k); };  // aligned: one load
  for (; m + 4 <= n; m += 4) {
    // d_k = (dx, dy, dvx, dvy) of pair m + k; then rows to columns.
    const Double4 d0 = at(pairs[m].i) - at(pairs[m].j);
    const Double4 d1 = at(pairs[m + 1].i) - at(pairs[m + 1].j);
    const Double4 d2 = at(pairs[m + 2].i) - at(pairs[m + 2].j);
    const Double4 d3 = at(pairs[m + 3].i) - at(pairs[m + 3].j);
    const Double4 even01 = shuffle<0, 4, 2, 6>(d0, d1);  // dx0 dx1 dvx0 dvx1
    const Double4 odd01 = shuffle<1, 5, 3, 7>(d0, d1);   // dy0 dy1 dvy0 dvy1
    const Double4 even23 = shuffle<0, 4, 2, 6>(d2, d3);
    const Double4 odd23 = shuffle<1, 5, 3, 7>(d2, d3);
    simd4::store(b.dx + m, shuffle<0, 1, 4, 5>(even01, even23));
    simd4::store(b.dvx + m, shuffle<2, 3, 6, 7>(even01, even23));
    simd4::store(b.dy + m, shuffle<0, 1, 4, 5>(odd01, odd23));
    simd4::store(b.dvy + m, shuffle<2, 3, 6, 7>(odd01, odd23));
    for (std::size_t q = m; q < m + 4; ++q) {
      b.wi[q] = w[pairs[q].i];
      b.wj[q] = w[pairs[q].j];
    }
  }
#endif
  for (; m < n; ++m) {
    const PackedKinematics& a = xv[pairs[m].i];
    const PackedKinematics& c = xv[pairs[m].j];
    b.dx[m] = a.x - c.x;
    b.dy[m] = a.y - c.y;
    b.dvx[m] = a.vx - c.vx;
    b.dvy[m] = a.vy - c.vy;
    b.wi[m] = w[pairs[m].i];
    b.wj[m] = w[pairs[m].j];
  }
}

// What the first loop of evaluate_pair_block hands to the second, per pair of the block.
struct alignas(64) PairBlockContact {
  double nx[pair_block], ny[pair_block];  // [-] unit normal from j to i
  double overlap[pair_block];             // [L] R_i + R_j - |d|
  double fn[pair_block];                  // [F] normal force, 0 where the pair does not touch
  std::uint64_t touch[pair_block];        // all ones if the pair touches, else 0
};

// The laws on a block, in two vector loops: the geometry and the normal law, then the tangential
// and rolling laws and the loads. As one loop its body was ~210 AVX2 instructions per four pairs
// with 55 stack references (spills) and a sqrt and two divisions on its critical path; split,
// the first has none and the second few (each now fits the registers and the out-of-order
// window). The kernel harness measured 0.888 of the one-loop time, bitwise the same
// results (docs/performance.md): every value is the same expression, only stored and reloaded
// between the loops.
template <class Model, class Laws>
inline void evaluate_pair_block(const Laws& c, double dt, const PairBlock& __restrict b,
                                const PairRadii& r, std::size_t n,
                                const typename PairHistory<Model>::Read& h,
                                const typename PairHistory<Model>::Write& next,
                                PairBlockContact& __restrict g, PairBlockLoads& __restrict load,
                                PairBatchSummary& sum) noexcept {
  using Normal = typename Model::NormalLaw;
  // Local copies of the column pointers: loop-invariant for the vectoriser, which does not hoist
  // them out of the referenced structs.
  const typename PairHistory<Model>::Read hist = h;
  const typename PairHistory<Model>::Write next_hist = next;
  constexpr std::size_t first_tangential = Model::normal_fields;
  constexpr std::size_t first_rolling = first_tangential + Model::tangential_fields;
  double* __restrict lfx = load.fx;
  double* __restrict lfy = load.fy;
  double* __restrict lti = load.ti;
  double* __restrict ltj = load.tj;
  const double* __restrict pri = r.ri;
  const double* __restrict prj = r.rj;
  const double* __restrict preff = r.r_eff;
  const double* __restrict pmeff = r.m_eff;
  double loss_n = 0, loss_s = 0, loss_r = 0, worst = 0;
  std::size_t contacts = 0, coincident = 0;
  VDEM_PRAGMA(omp simd reduction(+ : loss_n, contacts, coincident) reduction(max : worst))
  for (std::size_t m = 0; m < n; ++m) {
    const double ri = pri[m], rj = prj[m];
    const double dx = b.dx[m], dy = b.dy[m];
    const double reach = ri + rj;
    const double dist2 = dx * dx + dy * dy;
    const bool touch = !(dist2 >= reach * reach);  // NaN positions count as touching: caught
    const double dist = std::sqrt(dist2);
    const double inv = 1.0 / dist;
    const double overlap = reach - dist;
    ContactContext k;  // only what the normal law reads (needs_of<Normal>) is filled
    k.overlap = overlap, k.dt = dt;
    if constexpr (needs_overlap_rate<Normal>)
      k.overlap_rate = -(b.dvx[m] * dx + b.dvy[m] * dy) * inv;
    if constexpr (needs_effective_mass<Normal>) k.m_eff = pmeff[m];
    const auto old_normal = load_state<typename Normal::State, 0>(hist, m);
    const auto nr = Normal::evaluate(law_part<0, Model>(c, m), old_normal, k);
    store_state<typename Normal::State, 0>(next_hist, m, touch, nr.next);
    g.nx[m] = dx * inv;
    g.ny[m] = dy * inv;
    g.overlap[m] = overlap;
    g.fn[m] = branchless::keep_if(touch, nr.force);  // 0 for a pair that does not touch
    g.touch[m] = touch ? ~std::uint64_t{0} : 0;
    if constexpr (Model::books_losses) loss_n += touch ? nr.dissipated : 0.0;
    contacts += touch ? 1 : 0;
    coincident += (touch & (dist2 == 0)) ? 1 : 0;
    worst = branchless::max(worst, touch ? overlap / branchless::min(ri, rj) : 0.0);
  }
  VDEM_PRAGMA(omp simd reduction(+ : loss_s, loss_r))
  for (std::size_t m = 0; m < n; ++m) {
    const bool touch = g.touch[m] != 0;
    const double nx = g.nx[m], ny = g.ny[m], fn = g.fn[m];
    double fs = 0, ai = 0, aj = 0, ti = 0, tj = 0, s_loss = 0, r_loss = 0;
    // The tangential and rolling laws' context: f_n, and what their needs flags ask for.
    using Tangential = typename Model::TangentialLaw;
    using Rolling = typename Model::RollingLaw;
    ContactContext k;
    k.normal_force = fn, k.dt = dt, k.overlap = g.overlap[m];
    if constexpr (Model::has_tangential) {
      using State = typename Tangential::State;
      const State old = load_state<State, first_tangential>(hist, m);
      ai = pri[m] - 0.5 * k.overlap, aj = prj[m] - 0.5 * k.overlap;
      if constexpr (needs_of<Tangential>.tangential_velocity)
        k.v_t = branchless::keep_if(touch,
                                    b.dvx[m] * -ny + b.dvy[m] * nx - (ai * b.wi[m] + aj * b.wj[m]));
      const auto tr = Tangential::evaluate(law_part<1, Model>(c, m), old, k);
      fs = tr.force;
      store_state<State, first_tangential>(next_hist, m, touch, tr.next);
      if constexpr (Model::books_losses) s_loss = tr.dissipated;
      ti = -ai * fs;
      tj = -aj * fs;
    }
    if constexpr (Model::has_rolling) {
      using State = typename Rolling::State;
      const State old = load_state<State, first_rolling>(hist, m);
      if constexpr (needs_of<Rolling>.effective_radius) k.r_eff = preff[m];
      if constexpr (needs_of<Rolling>.relative_spin)
        k.omega_rel = branchless::keep_if(touch, b.wi[m] - b.wj[m]);
      const auto rr = Rolling::evaluate(law_part<2, Model>(c, m), old, k);
      store_state<State, first_rolling>(next_hist, m, touch, rr.next);
      if constexpr (Model::books_losses) r_loss = rr.dissipated;
      // -a f_s + couple as one explicit multiply-add: written a*b + c*d, the compiler fuses one of
      // the two products, and which one changed with code elsewhere in the loop (the loss sums).
      ti = branchless::mul_add(-ai, fs, rr.torque);
      tj = branchless::mul_add(-aj, fs, -rr.torque);
    }
    lfx[m] = branchless::keep_if(touch, fn * nx - fs * ny);
    lfy[m] = branchless::keep_if(touch, fn * ny + fs * nx);
    lti[m] = branchless::keep_if(touch, ti);
    ltj[m] = branchless::keep_if(touch, tj);
    if constexpr (Model::books_losses) loss_s += s_loss, loss_r += r_loss;
  }
  if constexpr (Model::books_losses) sum.dissipated += Dissipation{loss_n, loss_s, loss_r};
  sum.contacts += contacts;
  sum.coincident += coincident;
  sum.worst_overlap_ratio = branchless::max(sum.worst_overlap_ratio, worst);
}

// The block's loads into records: four pairs at a time by a 4 x 4 transpose (exact moves), the
// rest one by one.
#if defined(__clang__)
[[gnu::noinline]]
#else
[[gnu::noinline, gnu::optimize("no-tree-vectorize")]]
#endif
inline void
store_pair_loads(const PairBlockLoads& __restrict l, std::size_t n, PackedPairLoad* __restrict out,
                 LoadStores stores) noexcept {
  std::size_t m = 0;
#if VDEM_HAVE_DOUBLE4
  using simd4::Double4, simd4::shuffle;
  static_assert(sizeof(PackedPairLoad) == sizeof(Double4));
  auto put = [stores](PackedPairLoad* to, Double4 v) {
#if defined(__AVX__)
    if (stores == LoadStores::streamed) {  // 32-byte aligned: alignas(PackedPairLoad)
      _mm256_stream_pd(reinterpret_cast<double*>(to), __m256d(v));
      return;
    }
#endif
    simd4::store(to, v);
  };
  for (; m + 4 <= n; m += 4) {
    const Double4 fx = simd4::load(l.fx + m), fy = simd4::load(l.fy + m);
    const Double4 ti = simd4::load(l.ti + m), tj = simd4::load(l.tj + m);
    const Double4 f02 = shuffle<0, 4, 2, 6>(fx, fy);  // fx0 fy0 fx2 fy2
    const Double4 f13 = shuffle<1, 5, 3, 7>(fx, fy);  // fx1 fy1 fx3 fy3
    const Double4 t02 = shuffle<0, 4, 2, 6>(ti, tj);
    const Double4 t13 = shuffle<1, 5, 3, 7>(ti, tj);
    put(out + m, shuffle<0, 1, 4, 5>(f02, t02));
    put(out + m + 1, shuffle<0, 1, 4, 5>(f13, t13));
    put(out + m + 2, shuffle<2, 3, 6, 7>(f02, t02));
    put(out + m + 3, shuffle<2, 3, 6, 7>(f13, t13));
  }
#else
  (void)stores;
#endif
  for (; m < n; ++m) out[m] = {l.fx[m], l.fy[m], l.ti[m], l.tj[m]};
}

// The kernel over pairs[begin, end) in blocks; laws(base, n) gives the law source of the block of
// n pairs from base.
template <class Model, class BlockLawsOf>
[[nodiscard]] inline PairBatchSummary evaluate_pair_blocks(
    BlockLawsOf&& laws, double dt, const PairParticles& p, const PairRadii& r,
    const PairIndex* pairs, const typename PairHistory<Model>::Read& h,
    const typename PairHistory<Model>::Write& next, PackedPairLoad* load, std::size_t begin,
    std::size_t end, LoadStores stores) noexcept {
  PairBatchSummary sum;
  detail::PairBlock block;
  detail::PairBlockContact block_contact;
  detail::PairBlockLoads block_loads;
  for (std::size_t base = begin; base < end; base += detail::pair_block) {
    const std::size_t n = std::min(detail::pair_block, end - base);
    detail::load_pair_block(p, pairs + base, n, block);
    const PairRadii rb{r.ri + base, r.rj + base, r.r_eff + base,
                       r.m_eff ? r.m_eff + base : nullptr};
    detail::evaluate_pair_block<Model>(laws(base, n), dt, block, rb, n, h.from(base),
                                       next.from(base), block_contact, block_loads, sum);
    detail::store_pair_loads(block_loads, n, load + base, stores);
  }
#if defined(__AVX__)
  if (stores == LoadStores::streamed) _mm_sfence();  // the records visible to any thread next
#endif
  return sum;
}
}  // namespace detail

// Evaluate pairs[begin, end): loads into slot k of `load` (written as `stores` says), the step's
// histories into next[k].
// Pure in the history (h is read, next written); a contact with coincident centres writes
// non-finite loads and is counted in `coincident` for the caller to report. The result depends on
// begin and end only through the blocks of detail::pair_block pairs summed in order.
template <class Model>
[[nodiscard]] inline PairBatchSummary evaluate_pairs(
    const typename Model::Coefficients& c, double dt, const PairParticles& p, const PairRadii& r,
    const PairIndex* pairs, const typename PairHistory<Model>::Read& h,
    const typename PairHistory<Model>::Write& next, PackedPairLoad* load, std::size_t begin,
    std::size_t end, LoadStores stores = LoadStores::cached) noexcept {
  return detail::evaluate_pair_blocks<Model>(
      [&c](std::size_t, std::size_t) -> const typename Model::Coefficients& { return c; }, dt, p, r,
      pairs, h, next, load, begin, end, stores);
}

// The same with each pair's law set from `table`: the block's entries are copied by column first
// (detail::BlockLaws), then the law loops run as for one law set. Out of line (it runs once per
// chunk of pairs), so that the vectorisation check of tests/contact finds it by name.
template <class Model>
[[nodiscard, gnu::noinline]] PairBatchSummary evaluate_pairs(
    const PairLawTable<Model>& table, double dt, const PairParticles& p, const PairRadii& r,
    const PairIndex* pairs, const typename PairHistory<Model>::Read& h,
    const typename PairHistory<Model>::Write& next, PackedPairLoad* load, std::size_t begin,
    std::size_t end, LoadStores stores = LoadStores::cached) noexcept {
  constexpr std::size_t fields = detail::coefficient_count<Model>;
  alignas(64) double column[fields * detail::pair_block];
  auto laws = [&](std::size_t base, std::size_t n) {
    // Each field read from the entry in memory as the double it is (a copy of the whole entry
    // goes through the stack as one 64-byte store, which the field loads cannot be forwarded
    // from). The typed step still takes 2.3x the untyped one (BM_StepTyped / BM_Step, one core):
    // this copy and the law loops reading columns instead of one law set.
    for (std::size_t m = 0; m < n; ++m) {
      const auto* e =
          reinterpret_cast<const unsigned char*>(&table.entries[table.pair_entry[base + m]]);
      for (std::size_t f = 0; f < fields; ++f)
        std::memcpy(&column[f * detail::pair_block + m], e + f * sizeof(double), sizeof(double));
    }
    return detail::BlockLaws<Model>{column};
  };
  return detail::evaluate_pair_blocks<Model>(laws, dt, p, r, pairs, h, next, load, begin, end,
                                             stores);
}

}  // namespace vdem
