// The fused hot-loop kernel (contact/pair_batch.hpp) against the composition it replaces:
// disk_disk + ContactModel::evaluate + moment_update per pair, and for a pair that stops touching
// the energy its springs held. Random batches mix touching and separated pairs, random histories,
// every model, lengths that are not a multiple of the block, and particles shared between pairs.
// Tolerance: the two compute the same formulas in different association (n = d (1/|d|) against
// d/|d|, |d|^2 with or without a fused multiply-add, the torque as -a_i f_s against r_i x F with
// |n|^2 = 1 assumed), so each value may differ by a few ulps of the largest term it is made of.
// The overlap R_i + R_j - |d| carries a few ulps of R_i + R_j (not of the overlap), so a force
// may differ by K2 * 1e-13 (R_i + R_j) beyond 1e-12 of itself; torques by that times the levers.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "contact/model.hpp"
#include "contact/pair_batch.hpp"
#include "contact/pair_gather.hpp"
#include "kernels/geometry.hpp"
#include "kernels/moment_update.hpp"
#include "random_contact.hpp"

namespace vdem {
namespace {

using testing::random_history;
using testing::random_params;
using testing::random_unit;
using testing::random_vec;
using testing::uniform;

struct Scene {
  std::vector<double> x, y, vx, vy, omega, radius, mass;
  std::vector<PairIndex> pairs;
  mutable std::vector<double> ri, rj, r_eff, m_eff;  // per pair, laid out by radii()
  mutable std::vector<PackedKinematics> packed;      // laid out by view()
  [[nodiscard]] PairParticles view() const {
    packed.resize(x.size());
    pack_kinematics(x.data(), y.data(), vx.data(), vy.data(), 0, x.size(), packed.data());
    return {packed.data(), omega.data()};
  }
  [[nodiscard]] PairRadii radii() const {
    pair_radii(radius.data(), pairs.data(), pairs.size(), ri, rj, r_eff);
    pair_masses(mass.data(), pairs.data(), pairs.size(), m_eff);
    return {ri.data(), rj.data(), r_eff.data(), m_eff.data()};
  }
  [[nodiscard]] Disk disk(std::uint32_t k) const {
    return {{x[k], y[k]}, {vx[k], vy[k]}, omega[k], radius[k], mass[k]};
  }
};

// n_pairs pairs over few particles: a particle appears in several pairs, about 1 in 4 pairs is
// separated (the rest overlap by up to 20 % of the smaller radius).
Scene random_scene(std::size_t n_pairs) {
  Scene s;
  const std::size_t n = 2 * n_pairs;
  for (std::size_t k = 0; k < n; ++k) {
    s.radius.push_back(uniform(0.2, 2));
    s.mass.push_back(testing::log_uniform(0.1, 10));
    const Vec2 p = random_vec(3), v = random_vec(3);
    s.x.push_back(p.x());
    s.y.push_back(p.y());
    s.vx.push_back(v.x());
    s.vy.push_back(v.y());
    s.omega.push_back(uniform(-5, 5));
  }
  // Place j of each pair relative to i so that the pair touches, or not.
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const auto i = std::uint32_t(k), j = std::uint32_t(n_pairs + k);
    const double reach = s.radius[i] + s.radius[j];
    const bool separated = *rc::gen::inRange(0, 4) == 0;
    const double gap = separated ? -uniform(1e-6, 0.3) * reach
                                 : uniform(1e-4, 0.2) * std::min(s.radius[i], s.radius[j]);
    const Vec2 d = (reach - gap) * random_unit();
    s.x[j] = s.x[i] - d.x();
    s.y[j] = s.y[i] - d.y();
    s.pairs.push_back({i, j});
  }
  return s;
}

// The laws of Model taken from the PaperModel's Params or History (both have normal, tangential
// and rolling parts): Out is Model::Params or Model::History. A linear spring-dashpot takes K^n
// and a random restitution, and has no normal history.
template <class Model>
constexpr bool dashpot = std::is_same_v<typename Model::NormalLaw, LinearDashpotNormal>;
template <class Model, class Out, class In>
Out narrowed(const In& in) {
  Out out{};
  if constexpr (!dashpot<Model>)
    out.normal = in.normal;
  else if constexpr (std::is_same_v<Out, typename Model::Params>)
    out.normal = {in.normal.k_normal, uniform(0.05, 1)};
  if constexpr (Model::has_tangential) out.tangential = in.tangential;
  if constexpr (Model::has_rolling) out.rolling = in.rolling;
  return out;
}

// With `typed`, the kernel runs a table of law sets (PairLawTable), each pair its own entry: two
// random law sets and one that compiles the model's tangential and rolling laws but runs none
// (K^s = tan(phi) = 0, K^m = 0), as a type pair without them has; each pair is checked against
// the composition with its own entry's parameters.
template <class Model>
void check_against_composition(bool typed = false) {
  const std::size_t n_pairs = *rc::gen::inRange<std::size_t>(1, 3 * detail::pair_block + 7);
  const Scene s = random_scene(n_pairs);
  std::vector<PaperModel::Params> paper{random_params()};
  if (typed) {
    paper.push_back(random_params());
    PaperModel::Params inert = random_params();
    inert.tangential = {0.0, 0.0};
    inert.rolling.k_rolling = 0;
    paper.push_back(inert);
  }
  const bool inert_entry_runs = typed && (Model::has_tangential || Model::has_rolling);
  std::vector<typename Model::Params> entry;
  std::vector<typename Model::Coefficients> coeff;
  for (const auto& pp : paper) {
    entry.push_back(narrowed<Model, typename Model::Params>(pp));
    coeff.push_back(Model::prepare(entry.back()));
  }
  std::vector<std::uint16_t> pair_entry(n_pairs, 0);
  if (typed)
    for (auto& e : pair_entry) e = std::uint16_t(*rc::gen::inRange<int>(0, int(entry.size())));
  const double dt = uniform(1e-6, 1e-3);
  PairHistory<Model> history(n_pairs), next_history(n_pairs);
  std::vector<typename Model::History> h(n_pairs);
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const double reach = s.radius[s.pairs[k].i] + s.radius[s.pairs[k].j];
    PaperModel::History ph = random_history(paper[pair_entry[k]], uniform(1e-4, 0.2) * reach);
    if (typed && pair_entry[k] == 2) ph.tangential.force = ph.rolling.moment = 0;  // never moved
    h[k] = narrowed<Model, typename Model::History>(ph);
    history.set(k, h[k]);
    if constexpr (!dashpot<Model>)
      RC_ASSERT(history.get(k).normal.max_overlap == h[k].normal.max_overlap);
  }
  std::vector<PackedPairLoad> load(n_pairs, {-1.0, -1.0, -1.0, -1.0});
  const PairBatchSummary got =
      typed ? evaluate_pairs<Model>(PairLawTable<Model>{coeff.data(), pair_entry.data()}, dt,
                                    s.view(), s.radii(), s.pairs.data(), history.read(),
                                    next_history.write(), load.data(), 0, n_pairs)
            : evaluate_pairs<Model>(coeff[0], dt, s.view(), s.radii(), s.pairs.data(),
                                    history.read(), next_history.write(), load.data(), 0, n_pairs);
  std::vector<typename Model::History> next(n_pairs);
  for (std::size_t k = 0; k < n_pairs; ++k) next[k] = next_history.get(k);
  Dissipation want;
  double loss_tol = 0;
  std::size_t contacts = 0;
  double worst = 0;
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const PairIndex q = s.pairs[k];
    const auto& prm = entry[pair_entry[k]];
    // The inert entry: no law beyond the normal one acts, exactly (the springs stay at 0 and
    // their losses are 0: the spring's increment K dt v and its cap tan(phi) f_n are both 0).
    if (inert_entry_runs && pair_entry[k] == 2) {
      if constexpr (Model::has_tangential) RC_ASSERT(next_history.get(k).tangential.force == 0.0);
      if constexpr (Model::has_rolling) RC_ASSERT(next_history.get(k).rolling.moment == 0.0);
    }
    const auto g = disk_disk(s.disk(q.i), s.disk(q.j));
    const double l[4] = {load[k].fx, load[k].fy, load[k].torque_i, load[k].torque_j};
    if (!g.in_contact()) {
      RC_ASSERT(l[0] == 0.0 && l[1] == 0.0 && l[2] == 0.0 && l[3] == 0.0);
      RC_ASSERT(Model::is_fresh(next[k]));
      const double r_eff = g.k.r_eff > 0
                               ? g.k.r_eff
                               : s.radius[q.i] * s.radius[q.j] / (s.radius[q.i] + s.radius[q.j]);
      const StoredEnergy e = Model::stored_energy(prm, h[k], 0.0, r_eff);
      want.sliding += e.tangential;
      want.rolling += e.rolling;
      continue;
    }
    ++contacts;
    worst = std::max(worst, g.k.overlap / std::min(s.radius[q.i], s.radius[q.j]));
    const auto r = Model::evaluate(prm, h[k], g.k, dt);
    const PairBodyLoads b = moment_update(r.load, g.k.r_i, g.k.r_j);
    const double reach = s.radius[q.i] + s.radius[q.j];
    // The dashpot's rate: (v_i - v_j).n against v_c.n, a few ulps of the speeds (up to ~20).
    double k_max = 0, damping_tol = 0;
    if constexpr (dashpot<Model>) {
      k_max = prm.normal.k_normal;
      damping_tol = 1e-13 * 20 * Model::prepare(prm).normal.damping_scale * std::sqrt(g.k.m_eff);
    } else {
      k_max = prm.normal.k_unload();
    }
    const double f_tol = 1e-12 * (std::abs(r.load.force.x()) + std::abs(r.load.force.y())) +
                         1e-13 * k_max * reach + damping_tol;
    const double t_tol = f_tol * reach + 1e-12 * std::abs(r.load.couple);
    RC_ASSERT(std::abs(l[0] - b.i.force.x()) <= f_tol);
    RC_ASSERT(std::abs(l[1] - b.i.force.y()) <= f_tol);
    RC_ASSERT(std::abs(l[2] - b.i.torque) <= t_tol);
    RC_ASSERT(std::abs(l[3] - b.j.torque) <= t_tol);
    if constexpr (!dashpot<Model>)
      RC_ASSERT(std::abs(next[k].normal.max_overlap - r.next.normal.max_overlap) <= 1e-13 * reach);
    if constexpr (Model::has_tangential)
      RC_ASSERT(std::abs(next[k].tangential.force - r.next.tangential.force) <= f_tol);
    if constexpr (Model::has_rolling)
      RC_ASSERT(std::abs(next[k].rolling.moment - r.next.rolling.moment) <= f_tol);
    // Energies: a force error times the step's displacement scale (overlap, slip) bounds them.
    loss_tol += f_tol * (reach + dt * 20) + 1e-12 * r.dissipated.total();
    want += r.dissipated;
  }
  RC_ASSERT(got.contacts == contacts);
  RC_ASSERT(got.coincident == 0u);
  RC_ASSERT(std::abs(got.worst_overlap_ratio - worst) <= 1e-12 * worst);
  // Sums of non-negative terms in another order, plus each term's own tolerance.
  const double sum_tol = loss_tol + 1e-12 * want.total();
  RC_ASSERT(std::abs(got.dissipated.normal - want.normal) <= sum_tol);
  RC_ASSERT(std::abs(got.dissipated.sliding - want.sliding) <= sum_tol);
  RC_ASSERT(std::abs(got.dissipated.rolling - want.rolling) <= sum_tol);
}

RC_GTEST_PROP(PairBatch, PaperModelMatchesTheComposedKernels, ()) {
  check_against_composition<PaperModel>();
}
RC_GTEST_PROP(PairBatch, NoRollingModelMatchesTheComposedKernels, ()) {
  check_against_composition<NoRollingModel>();
}
RC_GTEST_PROP(PairBatch, FrictionlessModelMatchesTheComposedKernels, ()) {
  check_against_composition<FrictionlessModel>();
}
// A law with no history and other needs (rate, m*) runs through the same kernel.
RC_GTEST_PROP(PairBatch, DashpotModelMatchesTheComposedKernels, ()) {
  check_against_composition<DashpotModel>();
}
RC_GTEST_PROP(PairBatch, DashpotNoRollingModelMatchesTheComposedKernels, ()) {
  check_against_composition<DashpotNoRollingModel>();
}
RC_GTEST_PROP(PairBatch, DashpotFrictionlessModelMatchesTheComposedKernels, ()) {
  check_against_composition<DashpotFrictionlessModel>();
}
// A table of law sets, each pair its own (a type pair's), against the composition per pair.
RC_GTEST_PROP(PairBatch, TypedPaperModelMatchesTheComposedKernelsPerPair, ()) {
  check_against_composition<PaperModel>(true);
}
RC_GTEST_PROP(PairBatch, TypedNoRollingModelMatchesTheComposedKernelsPerPair, ()) {
  check_against_composition<NoRollingModel>(true);
}
RC_GTEST_PROP(PairBatch, TypedDashpotModelMatchesTheComposedKernelsPerPair, ()) {
  check_against_composition<DashpotModel>(true);
}

// The ledger switch touches only the bookkeeping: Model and Model::WithoutLedger write the same
// loads and histories, bit for bit, and the same contact counts; only the ledger-off run books no
// dissipation. The random histories make most touching pairs slip or unload (and about 1 in 4
// pairs releases its springs), so the ledger-on losses are positive: a switch that changed
// nothing, or that also skipped a law, fails. With `typed`, two random law sets in a table
// (PairLawTable), each pair its own entry.
template <class Model>
void check_ledger_off_is_the_same_dynamics(bool typed = false) {
  using Off = typename Model::WithoutLedger;
  static_assert(Model::books_losses && !Off::books_losses);
  const std::size_t n = *rc::gen::inRange<std::size_t>(8, 3 * detail::pair_block + 7);
  const Scene s = random_scene(n);
  std::vector<PaperModel::Params> paper{random_params()};
  if (typed) paper.push_back(random_params());
  std::vector<typename Model::Coefficients> c_on;
  std::vector<typename Off::Coefficients> c_off;
  for (const auto& pp : paper) {
    const auto prm = narrowed<Model, typename Model::Params>(pp);
    c_on.push_back(Model::prepare(prm));
    c_off.push_back(Off::prepare(prm));
  }
  std::vector<std::uint16_t> pair_entry(n, 0);
  if (typed)
    for (auto& e : pair_entry) e = std::uint16_t(*rc::gen::inRange<int>(0, int(paper.size())));
  PairHistory<Model> h_on(n), next_on(n);
  PairHistory<Off> h_off(n), next_off(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double reach = s.radius[s.pairs[k].i] + s.radius[s.pairs[k].j];
    const auto h = random_history(paper[pair_entry[k]], uniform(1e-4, 0.2) * reach);
    h_on.set(k, narrowed<Model, typename Model::History>(h));
    h_off.set(k, narrowed<Off, typename Off::History>(h));
  }
  const double dt = uniform(1e-6, 1e-3);
  std::vector<PackedPairLoad> on(n), off(n);
  const auto s_on = typed
                        ? evaluate_pairs<Model>(PairLawTable<Model>{c_on.data(), pair_entry.data()},
                                                dt, s.view(), s.radii(), s.pairs.data(),
                                                h_on.read(), next_on.write(), on.data(), 0, n)
                        : evaluate_pairs<Model>(c_on[0], dt, s.view(), s.radii(), s.pairs.data(),
                                                h_on.read(), next_on.write(), on.data(), 0, n);
  const auto s_off = typed ? evaluate_pairs<Off>(PairLawTable<Off>{c_off.data(), pair_entry.data()},
                                                 dt, s.view(), s.radii(), s.pairs.data(),
                                                 h_off.read(), next_off.write(), off.data(), 0, n)
                           : evaluate_pairs<Off>(c_off[0], dt, s.view(), s.radii(), s.pairs.data(),
                                                 h_off.read(), next_off.write(), off.data(), 0, n);
  RC_ASSERT(std::memcmp(on.data(), off.data(), n * sizeof(PackedPairLoad)) == 0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto a = next_on.get(k);
    const auto b = next_off.get(k);
    static_assert(sizeof a == sizeof b);
    RC_ASSERT(std::memcmp(&a, &b, sizeof a) == 0);
  }
  RC_ASSERT(s_on.contacts == s_off.contacts);
  RC_ASSERT(s_on.coincident == s_off.coincident);
  RC_ASSERT(std::bit_cast<std::uint64_t>(s_on.worst_overlap_ratio) ==
            std::bit_cast<std::uint64_t>(s_off.worst_overlap_ratio));
  RC_ASSERT(s_off.dissipated.normal == 0.0 && s_off.dissipated.sliding == 0.0 &&
            s_off.dissipated.rolling == 0.0);
  if (s_on.contacts > 0) RC_ASSERT(s_on.dissipated.total() > 0);
}

RC_GTEST_PROP(PairBatch, LedgerOffPaperModelWritesTheSameLoadsAndHistories, ()) {
  check_ledger_off_is_the_same_dynamics<PaperModel>();
}
RC_GTEST_PROP(PairBatch, LedgerOffNoRollingModelWritesTheSameLoadsAndHistories, ()) {
  check_ledger_off_is_the_same_dynamics<NoRollingModel>();
}
RC_GTEST_PROP(PairBatch, LedgerOffDashpotModelWritesTheSameLoadsAndHistories, ()) {
  check_ledger_off_is_the_same_dynamics<DashpotModel>();
}
RC_GTEST_PROP(PairBatch, LedgerOffTypedPaperModelWritesTheSameLoadsAndHistories, ()) {
  check_ledger_off_is_the_same_dynamics<PaperModel>(true);
}
RC_GTEST_PROP(PairBatch, LedgerOffTypedDashpotModelWritesTheSameLoadsAndHistories, ()) {
  check_ledger_off_is_the_same_dynamics<DashpotModel>(true);
}

// The model's own evaluation (the rigid sides' path): the same load and next history, and no
// dissipation booked.
template <class Model>
void check_ledger_off_model() {
  using Off = typename Model::WithoutLedger;
  const PaperModel::Params paper = random_params();
  const auto prm = narrowed<Model, typename Model::Params>(paper);
  const Scene s = random_scene(16);
  std::size_t touching = 0;
  double lost = 0;
  for (const PairIndex& q : s.pairs) {
    const auto g = disk_disk(s.disk(q.i), s.disk(q.j));
    if (!g.in_contact()) continue;
    ++touching;
    const auto h = random_history(paper, uniform(1e-4, 0.2) * (s.radius[q.i] + s.radius[q.j]));
    const auto on = Model::evaluate(prm, narrowed<Model, typename Model::History>(h), g.k, 1e-4);
    const auto off = Off::evaluate(prm, narrowed<Off, typename Off::History>(h), g.k, 1e-4);
    RC_ASSERT(std::memcmp(&on.load, &off.load, sizeof on.load) == 0);
    RC_ASSERT(std::memcmp(&on.next, &off.next, sizeof on.next) == 0);
    RC_ASSERT(off.dissipated.total() == 0.0);
    lost += on.dissipated.total();
  }
  if (touching > 0) RC_ASSERT(lost > 0);
}
RC_GTEST_PROP(PairBatch, LedgerOffPaperModelEvaluatesTheSameLoadWithoutLosses, ()) {
  check_ledger_off_model<PaperModel>();
}
RC_GTEST_PROP(PairBatch, LedgerOffDashpotModelEvaluatesTheSameLoadWithoutLosses, ()) {
  check_ledger_off_model<DashpotModel>();
}

// A range [begin, end) evaluates exactly those pairs and leaves every other slot untouched.
// The block copy (four pairs at a time from the packed records, then the rest one by one) gives
// exactly the differences and rates a plain scalar copy gives: the same subtraction per component.
RC_GTEST_PROP(PairBatch, BlockCopyIsThePlainDifferenceBitwise, ()) {
  const std::size_t n = *rc::gen::inRange<std::size_t>(1, detail::pair_block + 1);
  const Scene s = random_scene(n);
  std::vector<PairIndex> pairs = s.pairs;  // also pairs in any order, repeated particles
  for (auto& q : pairs) q = {q.i, std::uint32_t(*rc::gen::inRange<std::size_t>(0, 2 * n))};
  auto b = std::make_unique<detail::PairBlock>();
  detail::load_pair_block(s.view(), pairs.data(), n, *b);
  for (std::size_t m = 0; m < n; ++m) {
    const std::uint32_t i = pairs[m].i, j = pairs[m].j;
    RC_ASSERT(b->dx[m] == s.x[i] - s.x[j]);
    RC_ASSERT(b->dy[m] == s.y[i] - s.y[j]);
    RC_ASSERT(b->dvx[m] == s.vx[i] - s.vx[j]);
    RC_ASSERT(b->dvy[m] == s.vy[i] - s.vy[j]);
    RC_ASSERT(b->wi[m] == s.omega[i]);
    RC_ASSERT(b->wj[m] == s.omega[j]);
  }
}

// Streamed (non-temporal) load stores write the same records as plain ones, and the same
// histories and sums: only the way the stores reach memory differs.
RC_GTEST_PROP(PairBatch, StreamedLoadStoresWriteTheSameBits, ()) {
  const std::size_t n = *rc::gen::inRange<std::size_t>(1, 3 * detail::pair_block + 7);
  const Scene s = random_scene(n);
  const PaperModel::Params prm = random_params();
  PairHistory<PaperModel> h(n), next_a(n), next_b(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double reach = s.radius[s.pairs[k].i] + s.radius[s.pairs[k].j];
    h.set(k, random_history(prm, uniform(1e-4, 0.2) * reach));
  }
  std::vector<PackedPairLoad> a(n), b(n);
  const auto c = PaperModel::prepare(prm);
  const auto sa = evaluate_pairs<PaperModel>(c, 1e-4, s.view(), s.radii(), s.pairs.data(), h.read(),
                                             next_a.write(), a.data(), 0, n, LoadStores::cached);
  const auto sb = evaluate_pairs<PaperModel>(c, 1e-4, s.view(), s.radii(), s.pairs.data(), h.read(),
                                             next_b.write(), b.data(), 0, n, LoadStores::streamed);
  RC_ASSERT(std::memcmp(a.data(), b.data(), n * sizeof(PackedPairLoad)) == 0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto x = next_a.get(k), y = next_b.get(k);
    RC_ASSERT(std::memcmp(&x, &y, sizeof x) == 0);
  }
  RC_ASSERT(sa.dissipated.total() == sb.dissipated.total());
  RC_ASSERT(sa.contacts == sb.contacts);
}

TEST(PairBatch, EvaluatesOnlyItsRange) {
  Scene s;
  for (int k = 0; k < 4; ++k) {
    s.x.push_back(0.0 + 1.9 * k);
    s.y.push_back(0);
    s.vx.push_back(0);
    s.vy.push_back(0);
    s.omega.push_back(0);
    s.radius.push_back(1);
    s.mass.push_back(1);
  }
  s.pairs = {{0, 1}, {1, 2}, {2, 3}};
  const auto c = PaperModel::prepare({{1e3, 2}, {1e3, 0.5}, {10, 0.1, 1, 0}});
  PairHistory<PaperModel> h(3), next(3);
  for (std::size_t k = 0; k < 3; ++k) next.set(k, {{7}, {7}, {7}});
  std::vector<PackedPairLoad> load(3, {7.0, 7.0, 7.0, 7.0});
  const auto sum = evaluate_pairs<PaperModel>(c, 1e-4, s.view(), s.radii(), s.pairs.data(),
                                              h.read(), next.write(), load.data(), 1, 2);
  EXPECT_EQ(sum.contacts, 1u);
  EXPECT_NEAR(load[1].fx, -1e3 * 0.1, 1e-12);  // K1 overlap, pushing i = 1 towards -x
  for (std::size_t k : {0, 2}) {
    EXPECT_EQ(load[k].fx, 7.0) << k;
    EXPECT_EQ(load[k].fy, 7.0) << k;
    EXPECT_EQ(load[k].torque_i, 7.0) << k;
    EXPECT_EQ(load[k].torque_j, 7.0) << k;
  }
  for (std::size_t k : {0, 2}) {
    EXPECT_EQ(next.get(k).normal.max_overlap, 7.0) << k;
    EXPECT_EQ(next.get(k).tangential.force, 7.0) << k;
    EXPECT_EQ(next.get(k).rolling.moment, 7.0) << k;
  }
  EXPECT_NEAR(next.get(1).normal.max_overlap, 0.1, 1e-15);
}

// Coincident centres in contact are counted, not hidden.
TEST(PairBatch, CountsCoincidentCentres) {
  Scene s{{1, 1}, {2, 2}, {0, 0}, {0, 0}, {0, 0}, {0.5, 0.5}, {1, 1}, {{0, 1}}, {}, {}, {}, {}, {}};
  const auto c = NoRollingModel::prepare({{1e3, 2}, {1e3, 0.5}, {}});
  PairHistory<NoRollingModel> h(1), next(1);
  PackedPairLoad load{};
  const auto sum = evaluate_pairs<NoRollingModel>(c, 1e-4, s.view(), s.radii(), s.pairs.data(),
                                                  h.read(), next.write(), &load, 0, 1);
  EXPECT_EQ(sum.coincident, 1u);
  EXPECT_EQ(sum.contacts, 1u);
}

// The gather against a brute-force scatter: every pair, in list order, adds its load to i and
// minus its force and its torque_j to j. Both sum each particle's terms in pair order, so the
// results are equal bitwise (signs of zero included), for any split of the particles into ranges.
// The density runs from ~1 pair per particle (every one in a fixed row, most slots pads) to ~15
// (most in the long-row lists); start values are sometimes -0.0 and +0.0, which a pad must keep.
RC_GTEST_PROP(PairBatch, GatherIsTheScatterInPairOrderBitwise, ()) {
  const auto n = *rc::gen::inRange<std::size_t>(1, 60);
  const int one_in = *rc::gen::inRange(2, 40);
  std::vector<PairIndex> pairs;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (*rc::gen::inRange(0, one_in) == 0) pairs.push_back({i, j});
  const std::size_t np = pairs.size();
  PairLoadBuffer load;
  load.resize(np);
  RC_ASSERT(load.pairs() == np);
  for (std::size_t q = 0; q < np; ++q)
    load[q] = {uniform(-9, 9), uniform(-9, 9), uniform(-9, 9), uniform(-9, 9)};
  auto start = [] {
    const int kind = *rc::gen::inRange(0, 4);
    return kind == 0 ? -0.0 : kind == 1 ? 0.0 : uniform(-1, 1);
  };
  std::vector<double> fx0(n), fy0(n);
  for (std::size_t k = 0; k < n; ++k) fx0[k] = start(), fy0[k] = start();
  std::vector<double> want_x = fx0, want_y = fy0, want_t(n, 0.0);
  for (std::size_t q = 0; q < np; ++q) {
    const auto [i, j] = pairs[q];
    want_x[i] += load[q].fx, want_y[i] += load[q].fy, want_t[i] += load[q].torque_i;
    want_x[j] -= load[q].fx, want_y[j] -= load[q].fy, want_t[j] += load[q].torque_j;
  }
  PairAdjacency adj;
  RC_ASSERT(adj.build(pairs.data(), np, n));
  std::vector<double> fx(n, -7), fy(n, -7), tq(n, -7);
  const std::size_t split = *rc::gen::inRange<std::size_t>(0, n + 1);
  RC_ASSERT(gather_pair_loads(adj, load, fx0.data(), fy0.data(), 0, split, fx.data(), fy.data(),
                              tq.data()));
  RC_ASSERT(gather_pair_loads(adj, load, fx0.data(), fy0.data(), split, n, fx.data(), fy.data(),
                              tq.data()));
  auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  for (std::size_t k = 0; k < n; ++k) {
    RC_ASSERT(bits(fx[k]) == bits(want_x[k]));
    RC_ASSERT(bits(fy[k]) == bits(want_y[k]));
    RC_ASSERT(bits(tq[k]) == bits(want_t[k]));
  }
  if (np > 0) {  // a non-finite load is reported by the range that holds its particle
    load[0].torque_j = std::numeric_limits<double>::infinity();
    const std::uint32_t j = pairs[0].j;
    RC_ASSERT(!gather_pair_loads(adj, load, fx0.data(), fy0.data(), j, j + 1, fx.data(), fy.data(),
                                 tq.data()));
  }
}

// The rows: up to side_slots pairs a side in pair order and the pads after them; more on either
// side and the particle takes the lists. Particle 0 is i in 5 pairs (long row), 5 is j in 5 (long
// row), 1 is i in (1, 2) and j in (0, 1), 6 is in no pair.
TEST(PairBatch, AdjacencyRowsHoldTheSidesInPairOrderAndThePads) {
  const std::vector<PairIndex> pairs = {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5},
                                        {1, 2}, {1, 5}, {2, 5}, {3, 5}, {4, 5}};
  PairAdjacency adj;
  ASSERT_TRUE(adj.build(pairs.data(), pairs.size(), 7));
  constexpr std::size_t row = PairAdjacency::row;
  const std::uint32_t jp = 10, ip = 11, lr = PairAdjacency::long_row;
  EXPECT_EQ(adj.slots[0], lr);
  EXPECT_EQ(adj.slots[row * 5], lr);
  const std::vector<std::uint32_t> one(adj.slots.begin() + row, adj.slots.begin() + 2 * row);
  EXPECT_EQ(one, (std::vector<std::uint32_t>{0, jp, jp, jp, 5, 6, ip, ip}));
  const std::vector<std::uint32_t> six(adj.slots.begin() + 6 * row, adj.slots.end());
  EXPECT_EQ(six, (std::vector<std::uint32_t>{jp, jp, jp, jp, ip, ip, ip, ip}));
}

// The columns hold what set put in, resize keeps the old slots and zeroes the new ones, and
// carry_from takes each slot from its source (a fresh history for no_old_pair).
TEST(PairBatch, HistoryColumnsKeepCarryAndFreshen) {
  PairHistory<PaperModel> old(3);
  for (std::size_t k = 0; k < 3; ++k) old.set(k, {{1.0 + k}, {-2.0 - k}, {3.0 + k}});
  old.resize(4);
  EXPECT_EQ(old.get(1).tangential.force, -3.0);
  EXPECT_EQ(old.get(3).normal.max_overlap, 0.0);
  EXPECT_EQ(old.get(3).rolling.moment, 0.0);
  PairHistory<PaperModel> carried;
  const std::vector<std::uint32_t> source = {2, no_old_pair, 0};
  carried.carry_from(old, source);
  ASSERT_EQ(carried.size(), 3u);
  EXPECT_EQ(carried.get(0).normal.max_overlap, 3.0);
  EXPECT_EQ(carried.get(0).tangential.force, -4.0);
  EXPECT_EQ(carried.get(0).rolling.moment, 5.0);
  EXPECT_EQ(carried.get(1).normal.max_overlap, 0.0);
  EXPECT_EQ(carried.get(1).tangential.force, 0.0);
  EXPECT_EQ(carried.get(1).rolling.moment, 0.0);
  EXPECT_EQ(carried.get(2).rolling.moment, 3.0);
  PairHistory<FrictionlessModel> normal_only(2);  // no tangential or rolling column
  FrictionlessModel::History h{};
  h.normal.max_overlap = 0.5;
  normal_only.set(1, h);
  EXPECT_EQ(normal_only.get(1).normal.max_overlap, 0.5);
  EXPECT_EQ(normal_only.read().column.size(), 1u);
  // A law without history (the linear spring-dashpot) has no column; slots are still counted.
  PairHistory<DashpotNoRollingModel> dashpot(3);
  EXPECT_EQ(dashpot.read().column.size(), 1u);  // the sliding spring's only
  PairHistory<DashpotFrictionlessModel> none(3);
  EXPECT_EQ(none.read().column.size(), 0u);
  EXPECT_EQ(none.size(), 3u);
  PairHistory<DashpotFrictionlessModel> none_old(1);
  none.carry_from(none_old, source);
  EXPECT_EQ(none.size(), 3u);
}

TEST(PairBatch, AdjacencyRefusesAnUnsortedList) {
  const std::vector<PairIndex> pairs = {{0, 2}, {0, 1}};
  PairAdjacency adj;
  EXPECT_FALSE(adj.build(pairs.data(), pairs.size(), 3));
}

}  // namespace
}  // namespace vdem
