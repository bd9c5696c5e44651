// vdem — the particle pairs of a simulation: the Verlet list, the contact history carried from
// one list to the next, and the per-pair slots the fused pair kernel (contact/pair_batch.hpp)
// writes each evaluation: loads, next history, chunk summaries.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "contact/model.hpp"
#include "contact/pair_batch.hpp"
#include "contact/pair_gather.hpp"
#include "kernels/buffers.hpp"
#include "kernels/geometry.hpp"
#include "kernels/history_carry.hpp"
#include "kernels/neighbor_grid.hpp"
#include "particle_state.hpp"

namespace vdem {

template <class PairModel>
class PairContacts {
 public:
  static constexpr std::size_t chunk = 1024;  // pairs per work item and per summary
  // Lists longer than this write their load records past the caches (LoadStores::streamed): a
  // step of such a list streams ~200 B per pair (counted from the layout), more than the 32 MB
  // last-level cache of the machine measured, so the records were evicted before the gather read
  // them. BM_StepScaling, 4 alternating rounds: 1e5 disks 56.1 -> 50.5 ns, 1e6 61.8 -> 55.7, the
  // smaller sizes unchanged (docs/performance.md).
  static constexpr std::size_t stream_loads_above = std::size_t{1} << 17;

  using Coefficients = typename PairModel::Coefficients;

  // `params` for every pair, or with `type_params` (types x types, row-major, symmetric) each
  // pair's law set from its particles' types. A table of one distinct law set runs as `params`
  // does (the kernel for one law set, bitwise); otherwise each list build lays out the entry of
  // every pair beside its radii and the kernel reads its law set from the table.
  PairContacts(double skin, const typename PairModel::Params& params,
               std::span<const typename PairModel::Params> type_params = {}, std::size_t types = 1)
      : nb_(skin), coeff_(PairModel::prepare(params)), types_(types) {
    for (const auto& tp : type_params) {
      const Coefficients c = PairModel::prepare(tp);
      // Law sets of the same bits are the same entry (Coefficients hold doubles only).
      std::size_t e = 0;
      while (e < entries_.size() && std::memcmp(&entries_[e], &c, sizeof c) != 0) ++e;
      if (e == entries_.size()) entries_.push_back(c);
      type_entry_.push_back(std::uint16_t(e));
    }
    if (entries_.size() == 1) coeff_ = entries_.front();
    if (entries_.size() <= 1) entries_.clear(), type_entry_.clear();
  }
  // Whether pairs of different types run different law sets.
  [[nodiscard]] bool typed() const noexcept { return !entries_.empty(); }
  // The law set of pair k of the current list.
  [[nodiscard]] const Coefficients& coefficients(std::size_t k) const noexcept {
    return typed() ? entries_[pair_entry_[k]] : coeff_;
  }

  [[nodiscard]] std::span<const PairIndex> pairs() const noexcept { return nb_.pairs(); }
  [[nodiscard]] const VerletNeighbors& neighbors() const noexcept { return nb_; }
  [[nodiscard]] PairHistory<PairModel>& history() noexcept { return history_; }
  [[nodiscard]] const PairHistory<PairModel>& history() const noexcept { return history_; }
  [[nodiscard]] const PairLoadBuffer& loads() const noexcept { return loads_; }
  [[nodiscard]] std::span<const PairBatchSummary> summaries() const noexcept {
    return chunk_summary_;
  }
  [[nodiscard]] std::size_t chunks() const noexcept { return chunk_summary_.size(); }

  // A new list from the current positions, the history carried to the pairs it keeps (no reorder
  // during a run: the identity map). Every buffer keeps its memory from build to build
  // (kernels/buffers.hpp). A failed build (a particle outside the domain) carries nothing.
  [[nodiscard]] NeighborBuildResult rebuild(const Particles& p, const Box& domain) {
    const auto res = nb_.build(p.x, p.y, p.radius, domain);
    if (!res.ok) return res;
    const auto pairs = nb_.pairs();
    identity_.resize(p.size());
    for (std::size_t k = 0; k < identity_.size(); ++k) identity_[k] = std::uint32_t(k);
    // The carried history is written to next_ and swapped in. next_ and the loads need no
    // clearing: every evaluation writes each of their slots.
    next_.carry_from(history_,
                     carry_sources(std::span<const PairIndex>(old_pairs_)
                                       .first(std::min(old_pairs_.size(), history_.size())),
                                   pairs, identity_, carry_scratch_));
    swap(history_, next_);
    next_.resize(pairs.size());
    resize_reusing(old_pairs_, pairs.size());
    std::copy(pairs.begin(), pairs.end(), old_pairs_.begin());
    loads_.resize(pairs.size());
    load_stores_ = pairs.size() > stream_loads_above ? LoadStores::streamed : LoadStores::cached;
    pair_radii(p.radius.data(), pairs.data(), pairs.size(), ri_, rj_, r_eff_);
    if constexpr (needs_effective_mass<typename PairModel::NormalLaw>)
      pair_masses(p.mass.data(), pairs.data(), pairs.size(), m_eff_);
    if (typed()) {
      resize_reusing(pair_entry_, pairs.size());
      for (std::size_t k = 0; k < pairs.size(); ++k)
        pair_entry_[k] = p.type.empty()
                             ? type_entry_[0]
                             : type_entry_[p.type[pairs[k].i] * types_ + p.type[pairs[k].j]];
    }
    if (!adjacency_.build(pairs.data(), pairs.size(), p.size()))
      throw Error("internal: the neighbour list is not sorted by (i, j)");
    return res;
  }
  // One summary per chunk of the current list.
  void size_chunks() { chunk_summary_.resize((nb_.pairs().size() + chunk - 1) / chunk); }

  // The pairs of chunk ch through the fused kernel, into their own slots.
  void evaluate_chunk(std::size_t ch, const ParticleState& s, double dt) noexcept {
    const auto pairs = nb_.pairs();
    const std::size_t np = pairs.size();
    const PairParticles particles{s.packed.data(), s.p.omega.data()};
    const PairRadii radii{ri_.data(), rj_.data(), r_eff_.data(), m_eff_.data()};
    const std::size_t begin = ch * chunk, end = std::min(np, (ch + 1) * chunk);
    if (typed())
      chunk_summary_[ch] = evaluate_pairs<PairModel>(
          PairLawTable<PairModel>{entries_.data(), pair_entry_.data()}, dt, particles, radii,
          pairs.data(), history_.read(), next_.write(), loads_.data(), begin, end, load_stores_);
    else
      chunk_summary_[ch] =
          evaluate_pairs<PairModel>(coeff_, dt, particles, radii, pairs.data(), history_.read(),
                                    next_.write(), loads_.data(), begin, end, load_stores_);
  }
  // The pair loads (and weights) of particles [first, last) into their totals; false if one is
  // not finite.
  [[nodiscard]] bool gather(ParticleState& s, std::size_t first, std::size_t last) noexcept {
    return gather_pair_loads(adjacency_, loads_, s.weight_x.data(), s.weight_y.data(), first, last,
                             s.p.fx.data(), s.p.fy.data(), s.p.torque.data());
  }

  void commit() noexcept { swap(history_, next_); }  // PairHistory's own: one vector per field

  // Visit every pair touching at the current positions, with its slot and kinematics.
  template <class OnPair>
  void visit_touching(const Particles& p, OnPair&& on_pair) const {
    const auto pairs = nb_.pairs();
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (const auto g = disk_disk(disk_of(p, pairs[k].i), disk_of(p, pairs[k].j)); g.in_contact())
        on_pair(k, g.k);
  }

  // Only the overlap and R* are needed, not the whole contact geometry (the ledger runs every
  // output interval: with disk_disk it cost 1.9 % of a run). The same test and overlap as
  // disk_disk, R* from the per-pair table.
  template <class Add>
  void add_stored_energy(const Particles& p, Add&& add) const {
    if (typed()) {
      add_typed_stored_energy(p, add);
      return;
    }
    sum_stored_energy(
        p, add, [this](std::size_t) -> const auto& { return coeff_; });
  }
  // The same with each pair's law set. Out of line: the untyped sums above keep the code (and
  // the bits: the compiler's fused multiply-adds of the sum) they had without types.
  template <class Add>
  [[gnu::noinline]] void add_typed_stored_energy(const Particles& p, Add& add) const {
    sum_stored_energy(
        p, add, [this](std::size_t k) -> const auto& { return coefficients(k); });
  }
  // add(stored energy) of every touching pair, with pair k's coefficients coeffs(k).
  template <class Add, class Coeffs>
  void sum_stored_energy(const Particles& p, Add& add, Coeffs&& coeffs) const {
    const auto pairs = nb_.pairs();
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const std::uint32_t i = pairs[k].i, j = pairs[k].j;
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      const double reach = ri_[k] + rj_[k];
      const double dist2 = dx * dx + dy * dy;
      if (dist2 < reach * reach && dist2 > 0)
        add(PairModel::stored_energy(coeffs(k), history_.get(k), reach - std::sqrt(dist2),
                                     r_eff_[k]));
    }
  }

  // The pair check of an evaluation: coincident centres, or an overlap beyond the guard.
  [[nodiscard]] static bool ran_away(std::size_t coincident, double worst, double guard) noexcept {
    return coincident > 0 || worst > guard;
  }
  [[nodiscard]] bool any_ran_away(double guard) const noexcept {
    for (const PairBatchSummary& c : chunk_summary_)
      if (ran_away(c.coincident, c.worst_overlap_ratio, guard)) return true;
    return false;
  }

  // The first failing pair in list order, through the reference kernels, named in the error.
  [[noreturn]] void report_failure(const Particles& p, EvaluationPlace at, double guard) const {
    for (const PairIndex& q : nb_.pairs()) {
      const auto g = disk_disk(disk_of(p, q.i), disk_of(p, q.j));
      if (g.is_error()) fail_contact(p, at, q.i, q.j, to_string(g.status));
      const double rmin = std::min(p.radius[q.i], p.radius[q.j]);
      if (g.in_contact() && g.k.overlap / rmin > guard) {
        std::ostringstream os;
        os << "overlap " << g.k.overlap << " is " << g.k.overlap / rmin << " of the smaller radius "
           << rmin << ", beyond max_overlap_fraction = " << guard
           << " (time step too large or stiffness too small?)";
        fail_contact(p, at, q.i, q.j, os.str());
      }
    }
    throw Error("runaway at step " + std::to_string(at.step) +
                ": a pair failed in the contact loop but not in the reference kernels");
  }

 private:
  VerletNeighbors nb_;
  std::vector<PairIndex> old_pairs_;
  std::vector<std::uint32_t> identity_;
  HistoryCarryScratch carry_scratch_;
  PairHistory<PairModel> history_, next_;
  LoadStores load_stores_ = LoadStores::cached;  // of the current list
  PairLoadBuffer loads_;                         // per pair
  std::vector<double> ri_, rj_, r_eff_;          // per pair: PairRadii
  std::vector<double> m_eff_;                    // per pair, for a law that needs m*
  PairAdjacency adjacency_;                      // which pairs each particle gathers
  Coefficients coeff_;                           // the law set of every pair (untyped)
  std::size_t types_ = 1;                        // of the table below
  std::vector<Coefficients> entries_;            // typed: the distinct law sets
  std::vector<std::uint16_t> type_entry_;        // typed: per pair of types, index into entries_
  std::vector<std::uint16_t> pair_entry_;        // typed: per pair of the list, index into entries_
  std::vector<PairBatchSummary> chunk_summary_;
};

}  // namespace vdem
