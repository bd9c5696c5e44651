// vdem — the rigid sides of a simulation: fixed half-plane walls and the moving punch. Candidate
// contacts are the particles within R + skin of a side at each list build, their history keyed
// by (particle, side) and carried from build to build; each evaluation writes every candidate's
// load, next history and dissipation into its own slot. A model without the ledger
// (WallModel::books_losses false) books no dissipation: the slots stay zero and are not summed.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "contact/model.hpp"
#include "energy_ledger.hpp"
#include "kernels/geometry.hpp"
#include "particle_state.hpp"
#include "punch.hpp"

namespace vdem {

template <class WallModel>
class RigidSides {
 public:
  using History = typename WallModel::History;
  using Coefficients = typename WallModel::Coefficients;
  struct Laws {
    typename WallModel::Params wall, punch;
    double dt = 0;                   // [T]
    double max_overlap_ratio = 0.5;  // runaway guard: overlap / R
    // Per particle type (empty: wall and punch for every type): a disk's contacts with the walls
    // and with the punch run its type's law set.
    std::vector<typename WallModel::Params> wall_types, punch_types;
  };
  struct WallCandidate {
    std::uint32_t particle;
    std::uint32_t wall;
  };
  struct Load {  // load of a wall or punch contact on its particle
    double fx = 0, fy = 0, torque = 0;
  };
  // The wall and punch candidates of particles [first, last) (both lists are sorted by particle),
  // as ranges of candidate indices.
  struct Ranges {
    std::size_t wall_begin, wall_end, punch_begin, punch_end;
  };
  // Sums over the candidates [0, walls) and [0, punch), in candidate order.
  struct Head {
    std::size_t walls = 0, punch = 0;
    Dissipation wall_dissipated;
    Vec2 wall_force = Vec2::Zero(), on_particles = Vec2::Zero();
  };
  // The evaluation's totals over every candidate.
  struct Sums {
    Dissipation dissipated;  // walls then punch
    Vec2 wall_force = Vec2::Zero();
    Vec2 punch_force = Vec2::Zero();  // of the particles on the punch
    double work_punch = 0;            // of the punch on the particles over dt
  };

  RigidSides(std::vector<HalfPlane> walls, std::optional<PunchBody> punch, const Laws& laws)
      : walls_(std::move(walls)),
        punch_(punch),
        laws_(laws),
        wall_coeff_(per_type(laws.wall, laws.wall_types)),
        punch_coeff_(per_type(laws.punch, laws.punch_types)) {}

  [[nodiscard]] const std::vector<HalfPlane>& walls() const noexcept { return walls_; }
  [[nodiscard]] const std::optional<PunchBody>& punch() const noexcept { return punch_; }
  [[nodiscard]] const std::vector<WallCandidate>& wall_candidates() const noexcept {
    return wall_cand_;
  }
  [[nodiscard]] const std::vector<std::uint32_t>& punch_candidates() const noexcept {
    return punch_cand_;
  }
  [[nodiscard]] std::vector<History>& wall_history() noexcept { return wall_history_; }
  [[nodiscard]] const std::vector<History>& wall_history() const noexcept { return wall_history_; }
  [[nodiscard]] std::vector<History>& punch_history() noexcept { return punch_history_; }
  [[nodiscard]] const std::vector<History>& punch_history() const noexcept {
    return punch_history_;
  }
  [[nodiscard]] const std::vector<Load>& wall_loads() const noexcept { return wall_load_; }
  [[nodiscard]] const std::vector<Load>& punch_loads() const noexcept { return punch_load_; }

  // The punch's travel between times `since` and t.
  [[nodiscard]] double punch_travel(double since, double t) const noexcept {
    if (!punch_) return 0;
    return (punch_->offset(t) - punch_->offset(since)).norm();
  }

  // New candidate lists at time t; each candidate keeps the history it had.
  void rebuild(const Particles& p, double t, double skin) {
    const std::size_t n = p.size();
    auto& wc = scratch_.wall_cand;
    auto& wh = scratch_.history;
    wc.clear();
    wh.clear();
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t w = 0; w < walls_.size(); ++w) {
        const double gap = (Vec2{p.x[k], p.y[k]} - walls_[w].point).dot(walls_[w].normal);
        if (gap < p.radius[k] + skin) {
          wc.push_back({std::uint32_t(k), std::uint32_t(w)});
          wh.push_back(find_wall_history(std::uint32_t(k), std::uint32_t(w)));
        }
      }
    }
    std::swap(wall_cand_, wc);
    std::swap(wall_history_, wh);
    wall_next_.assign(wall_cand_.size(), {});
    wall_load_.assign(wall_cand_.size(), {});
    wall_dissipated_.assign(wall_cand_.size(), {});
    auto& pc = scratch_.punch_cand;
    auto& ph = scratch_.history;
    pc.clear();
    ph.clear();
    if (punch_) {
      const auto v = punch_->vertices(t);
      for (std::size_t k = 0; k < n; ++k) {
        Disk d = disk_of(p, k);
        d.radius += skin;
        const auto g = disk_convex_polygon(d, v, {});
        if (g.status != GeometryStatus::separated) {
          pc.push_back(std::uint32_t(k));
          ph.push_back(find_punch_history(std::uint32_t(k)));
        }
      }
    }
    std::swap(punch_cand_, pc);
    std::swap(punch_history_, ph);
    punch_next_.assign(punch_cand_.size(), {});
    punch_load_.assign(punch_cand_.size(), {});
    punch_dissipated_.assign(punch_cand_.size(), {});
  }

  [[nodiscard]] Ranges ranges(std::size_t first, std::size_t last) const noexcept {
    auto wall_at = [this](std::size_t k) {
      return std::size_t(
          std::lower_bound(wall_cand_.begin(), wall_cand_.end(), k,
                           [](const WallCandidate& a, std::size_t b) { return a.particle < b; }) -
          wall_cand_.begin());
    };
    auto punch_at = [this](std::size_t k) {
      return std::size_t(std::lower_bound(punch_cand_.begin(), punch_cand_.end(), k) -
                         punch_cand_.begin());
    };
    return {wall_at(first), wall_at(last), punch_at(first), punch_at(last)};
  }

  // Forget the last evaluation's failure.
  void clear_failure() noexcept {
    if (failure_) failure_ = nullptr;
    failure_key_ = std::numeric_limits<std::size_t>::max();
  }
  [[nodiscard]] bool failed() const noexcept {
    return failure_key_ != std::numeric_limits<std::size_t>::max();
  }
  void rethrow_failure() {
    if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
  }

  // The contacts of candidates r at time t, each into its own slots (load, next history,
  // dissipation); may run on several threads at once for disjoint r. A failure is kept with its
  // place in the serial order (every wall candidate, then every punch candidate), and the earliest
  // is the one kept: the error a one-thread run gives.
  void evaluate(const Particles& p, EvaluationPlace at, const Ranges& r) noexcept {
    std::size_t place = r.wall_begin;
    try {
      for (std::size_t c = r.wall_begin; c < r.wall_end; ++c, ++place) {
        const std::size_t k = wall_cand_[c].particle;
        const std::uint32_t w = wall_cand_[c].wall;
        contact(p, at, k, disk_half_plane(disk_of(p, k), walls_[w]), law_of(wall_coeff_, p, k),
                wall_history_[c], wall_next_[c], wall_load_[c], wall_dissipated_[c],
                -1 - std::int64_t(w));
      }
      if (!punch_ || r.punch_begin == r.punch_end) return;
      const auto v = punch_->vertices(at.time);
      const RigidMotion motion{Vec2{punch_->centre_x, punch_->bottom0} + punch_->offset(at.time),
                               punch_->velocity, 0};
      place = wall_cand_.size() + r.punch_begin;
      for (std::size_t c = r.punch_begin; c < r.punch_end; ++c, ++place) {
        const std::size_t k = punch_cand_[c];
        contact(p, at, k, disk_convex_polygon(disk_of(p, k), v, motion), law_of(punch_coeff_, p, k),
                punch_history_[c], punch_next_[c], punch_load_[c], punch_dissipated_[c], punch_tag);
      }
    } catch (...) {
#pragma omp critical(vdem_side_failure)
      if (place < failure_key_) {
        failure_key_ = place;
        failure_ = std::current_exception();
      }
    }
  }

  // The loads of candidates r added to their particles, in candidate order, walls then punch:
  // each particle's sum in the order of the serial loop. False if any of these particles' totals
  // is not finite.
  [[nodiscard]] bool add_loads(Particles& p, const Ranges& r) const noexcept {
    bool finite = true;
    auto add = [&](std::size_t k, const Load& l) {
      p.fx[k] += l.fx;
      p.fy[k] += l.fy;
      p.torque[k] += l.torque;
      finite =
          finite && std::isfinite(p.fx[k]) && std::isfinite(p.fy[k]) && std::isfinite(p.torque[k]);
    };
    for (std::size_t c = r.wall_begin; c < r.wall_end; ++c)
      add(wall_cand_[c].particle, wall_load_[c]);
    for (std::size_t c = r.punch_begin; c < r.punch_end; ++c) add(punch_cand_[c], punch_load_[c]);
    return finite;
  }

  // The sums over the first candidates r (r starting at candidate 0), as far as the serial order
  // of sum() allows: the walls' dissipation and reaction, the punch force. The thread of the first
  // particles takes them while its candidates' data are in its cache; sum() goes on from them over
  // the rest. On the 2-core VM the sums of one thread over all candidates moved them between the
  // cores at every step (thread 0's side contacts took 8.96 us against 4.69 for all of them on one
  // thread, docs/performance.md).
  void sum_head(const Ranges& r) noexcept {
    head_ = {};
    add_walls(head_, r.wall_end);
    add_punch_force(head_, r.punch_end);
  }
  // The evaluation's sums (one thread), in candidate order: wall reaction, punch force, the
  // punch's work, their dissipation; from the head, each sum the same chain of additions as over
  // every candidate.
  [[nodiscard]] Sums sum() const noexcept {
    Head h = head_;
    Sums s;
    add_walls(h, wall_cand_.size());
    s.dissipated = h.wall_dissipated;
    s.wall_force = h.wall_force;
    if (!punch_) return s;
    if constexpr (WallModel::books_losses)
      for (std::size_t c = 0; c < punch_cand_.size(); ++c) s.dissipated += punch_dissipated_[c];
    add_punch_force(h, punch_cand_.size());
    s.punch_force = -h.on_particles;
    s.work_punch = h.on_particles.dot(punch_->velocity) * laws_.dt;
    return s;
  }

  // The particle of each candidate, for a check of the particles with side loads.
  template <class F>
  void for_each_particle(F&& f) const {
    for (const WallCandidate& c : wall_cand_) f(std::size_t(c.particle));
    for (const std::uint32_t k : punch_cand_) f(std::size_t(k));
  }

  void commit() noexcept {
    std::swap(wall_history_, wall_next_);
    std::swap(punch_history_, punch_next_);
  }

  // Visit every side contact touching at the current positions (the punch at time t).
  template <class OnWall, class OnPunch>
  void visit_touching(const Particles& p, double t, OnWall&& on_wall, OnPunch&& on_punch) const {
    for (std::size_t c = 0; c < wall_cand_.size(); ++c)
      if (const auto g =
              disk_half_plane(disk_of(p, wall_cand_[c].particle), walls_[wall_cand_[c].wall]);
          g.in_contact())
        on_wall(c, g.k);
    if (!punch_) return;
    const auto v = punch_->vertices(t);
    for (std::size_t c = 0; c < punch_cand_.size(); ++c)
      if (const auto g = disk_convex_polygon(disk_of(p, punch_cand_[c]), v, {}); g.in_contact())
        on_punch(c, g.k);
  }

  template <class Add>
  void add_stored_energy(const Particles& p, double t, Add&& add) const {
    visit_touching(
        p, t,
        [&](std::size_t c, const ContactKinematics& g) {
          add(WallModel::stored_energy(law_of(wall_coeff_, p, wall_cand_[c].particle),
                                       wall_history_[c], g.overlap, g.r_eff));
        },
        [&](std::size_t c, const ContactKinematics& g) {
          add(WallModel::stored_energy(law_of(punch_coeff_, p, punch_cand_[c]), punch_history_[c],
                                       g.overlap, g.r_eff));
        });
  }

 private:
  // h's wall sums carried on over the wall candidates [h.walls, end), in order.
  void add_walls(Head& h, std::size_t end) const noexcept {
    for (; h.walls < end; ++h.walls) {
      if constexpr (WallModel::books_losses) h.wall_dissipated += wall_dissipated_[h.walls];
      h.wall_force += Vec2{wall_load_[h.walls].fx, wall_load_[h.walls].fy};
    }
  }
  // h's punch force carried on over the punch candidates [h.punch, end), in order.
  void add_punch_force(Head& h, std::size_t end) const noexcept {
    for (; h.punch < end; ++h.punch)
      h.on_particles += Vec2{punch_load_[h.punch].fx, punch_load_[h.punch].fy};
  }

  // One side contact of particle k.
  template <class Geometry>
  void contact(const Particles& p, EvaluationPlace at, std::size_t k, const Geometry& g,
               const Coefficients& coeff, const History& h, History& next, Load& load,
               Dissipation& dissipated, std::int64_t tag) const {
    if constexpr (WallModel::books_losses) dissipated = {};
    if (!g.in_contact()) {
      if constexpr (WallModel::books_losses)
        if (!WallModel::is_fresh(h)) release(coeff, h, p.radius[k], dissipated);
      next = {};
      load = {};
      if (g.is_error()) fail_contact(p, at, std::int64_t(k), tag, to_string(g.status));
      return;
    }
    if (g.k.overlap / g.k.r_eff > laws_.max_overlap_ratio) {
      std::ostringstream os;
      os << "overlap " << g.k.overlap << " is " << g.k.overlap / g.k.r_eff
         << " of R = " << g.k.r_eff
         << ", beyond max_overlap_fraction = " << laws_.max_overlap_ratio;
      fail_contact(p, at, std::int64_t(k), tag, os.str());
    }
    const auto r = WallModel::evaluate(coeff, h, g.k, laws_.dt);
    next = r.next;
    if constexpr (WallModel::books_losses) dissipated = r.dissipated;
    load = {r.load.force.x(), r.load.force.y(), cross(g.k.r_i, r.load.force) + r.load.couple};
  }

  // Energy a contact held when it opens is lost with its history: count it as dissipated.
  static void release(const Coefficients& c, const History& h, double r_eff,
                      Dissipation& d) noexcept {
    if constexpr (WallModel::has_tangential)
      d.sliding += WallModel::TangentialLaw::stored_energy(c.tangential, h.tangential);
    if constexpr (WallModel::has_rolling)
      d.rolling += WallModel::RollingLaw::stored_energy(c.rolling, h.rolling, r_eff);
  }

  // The side's law set per type: one for every type, or the table's.
  [[nodiscard]] static std::vector<Coefficients> per_type(
      const typename WallModel::Params& all, const std::vector<typename WallModel::Params>& types) {
    std::vector<Coefficients> c;
    if (types.empty()) c.push_back(WallModel::prepare(all));
    for (const auto& t : types) c.push_back(WallModel::prepare(t));
    return c;
  }
  // The law set of particle k's contacts with a side.
  [[nodiscard]] static const Coefficients& law_of(const std::vector<Coefficients>& side,
                                                  const Particles& p, std::size_t k) noexcept {
    return side.size() == 1 || p.type.empty() ? side.front() : side[p.type[k]];
  }

  History find_wall_history(std::uint32_t k, std::uint32_t w) const {
    // Old candidates are sorted by particle: binary search, then a short scan.
    auto it =
        std::lower_bound(wall_cand_.begin(), wall_cand_.end(), k,
                         [](const WallCandidate& a, std::uint32_t b) { return a.particle < b; });
    for (; it != wall_cand_.end() && it->particle == k; ++it)
      if (it->wall == w) return wall_history_[std::size_t(it - wall_cand_.begin())];
    return {};
  }
  History find_punch_history(std::uint32_t k) const {
    auto it = std::lower_bound(punch_cand_.begin(), punch_cand_.end(), k);
    if (it != punch_cand_.end() && *it == k)
      return punch_history_[std::size_t(it - punch_cand_.begin())];
    return {};
  }

  std::vector<HalfPlane> walls_;
  std::optional<PunchBody> punch_;
  Laws laws_;
  std::vector<Coefficients> wall_coeff_, punch_coeff_;  // per type, or one for every type
  std::vector<WallCandidate> wall_cand_;
  std::vector<History> wall_history_, wall_next_;
  std::vector<Load> wall_load_;
  std::vector<Dissipation> wall_dissipated_;  // this evaluation's, per candidate
  std::vector<std::uint32_t> punch_cand_;
  std::vector<History> punch_history_, punch_next_;
  std::vector<Load> punch_load_;
  std::vector<Dissipation> punch_dissipated_;
  struct {  // the previous lists, reused as the next build's buffers
    std::vector<WallCandidate> wall_cand;
    std::vector<std::uint32_t> punch_cand;
    std::vector<History> history;
  } scratch_;
  Head head_;  // sum_head's
  // This evaluation's failure, written under a critical section by the thread that had it.
  std::exception_ptr failure_;
  std::size_t failure_key_ = std::numeric_limits<std::size_t>::max();  // its serial place
};

}  // namespace vdem
