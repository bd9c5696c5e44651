// vdem — the composed system: disks, half-plane walls and a rigid punch, interacting through one
// contact model for particle pairs and one for walls/punch. It is a MechanicalSystem
// (integrators/system.hpp): a stepper moves positions and velocities, compute_forces evaluates
// every contact without committing history, and commit() accepts the step.
//
// It is a composition of
//   ParticleState (particle_state.hpp)   the particles, their weights and packed kinematics;
//   PairContacts (pair_contacts.hpp)     the Verlet list, its history carry and per-pair slots;
//   RigidSides (rigid_sides.hpp)         the walls and the punch, their candidates and history;
//   LedgerBook (energy_ledger.hpp)       the energy ledger's cumulative and pending terms;
//   history_io.hpp                       contact history by particle identity, out and in;
//   engine::SharedEvaluation             the thread protocol of one evaluation
//                                        (engine/shared_evaluation.hpp), whose stages are here;
//   engine::FusedVerlet                  velocity Verlet steps fused into the evaluation.
//
// The hot loop (docs/architecture.md): candidate pairs come from a Verlet list; each pair's load
// is computed once into a per-pair slot (in parallel), then every particle gathers its pairs'
// loads in pair order (in parallel). No atomics, no thread-private buffers: the sums are bitwise
// the same for any thread count. Ledger sums use fixed-size chunks for the same reason.
//
// The energy ledger by mechanism (dissipation and stored energy of each law) is kept when the
// models book losses (ContactModel's Ledger, the scene's output.energy_ledger). Without it the
// kernels sum no loss and the ledger holds the kinetic and potential energies and the work of the
// punch and walls only; forces, torques and histories are the same bits either way.
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "contact/model.hpp"
#include "contact_history.hpp"
#include "energy_ledger.hpp"
#include "engine/fused_verlet.hpp"
#include "engine/shared_evaluation.hpp"
#include "engine/shared_system.hpp"
#include "error.hpp"
#include "history_io.hpp"
#include "kernels/geometry.hpp"
#include "pair_contacts.hpp"
#include "particle_state.hpp"
#include "punch.hpp"
#include "rigid_sides.hpp"

namespace vdem {

struct StepStats {
  std::size_t rebuilds = 0;
  std::size_t pairs = 0;         // candidate pairs in the list
  std::size_t contacts = 0;      // touching pairs at the last evaluation
  double max_overlap_ratio = 0;  // max overlap / smaller radius at the last evaluation
};

template <class PairModel, class WallModel>
class Simulation {
  static_assert(PairModel::books_losses == WallModel::books_losses,
                "the pair and side models keep the energy ledger, or neither does");

 public:
  // Whether ledger() holds dissipation and stored energy by mechanism (and so a balance).
  static constexpr bool books_losses = PairModel::books_losses;
  struct Config {
    typename PairModel::Params pair;
    typename WallModel::Params wall;
    typename WallModel::Params punch;
    Vec2 gravity = Vec2::Zero();  // [L/T^2]
    double dt = 0;                // [T]
    double skin = 0;              // [L]
    Box domain{};
    double local_damping = 0;        // Cundall local damping [-], 0 = off (deposition only)
    double max_overlap_ratio = 0.5;  // runaway guard: overlap / smaller radius
    // Law sets per particle type (empty: pair, wall and punch for every type): pair_types has
    // types x types entries (row-major, symmetric), wall_types and punch_types one per type.
    std::size_t types = 1;
    std::vector<typename PairModel::Params> pair_types;
    std::vector<typename WallModel::Params> wall_types, punch_types;
  };
  static constexpr std::int64_t punch_record = vdem::punch_record;  // ContactHistory::b

  Simulation(Particles p, std::vector<HalfPlane> walls, std::optional<PunchBody> punch, Config c)
      : state_(std::move(p), c.gravity),
        c_(c),
        pairs_(c.skin, c.pair, c.pair_types, c.types),
        sides_(std::move(walls), punch,
               {c.wall, c.punch, c.dt, c.max_overlap_ratio, c.wall_types, c.punch_types}) {}

  // --- MechanicalSystem ---------------------------------------------------------------------
  [[nodiscard]] std::array<DofBlock, 3> dof_blocks() noexcept { return state_.dof_blocks(); }

  void compute_forces(double t) {
    engine::run_region(engine::use_threads(dof_blocks()),
                       [this, t] { (void)shared_.evaluate(*this, t, nullptr); });
    rethrow_shared_failure();
  }

  // --- engine::SharedForceSystem (engine/shared_system.hpp) ---------------------------------
  // compute_forces for a stepper that runs whole steps in one parallel region: every thread of
  // the region calls it. The step's last half-kick (and, when kick.drifts, the next step's
  // kick-drift, packing and list check) is done on each gather block as soon as its forces are
  // final: after the pairs, one pass over the particles where there were four.
  [[nodiscard]] bool compute_forces_shared(double t, const engine::RangeKick& kick) {
    return shared_.evaluate(*this, t, &kick);
  }
  void rethrow_shared_failure() { shared_.rethrow(); }

  // Velocity Verlet steps (integrators/velocity_verlet.hpp), fused into the force evaluation by the
  // engine (engine/fused_verlet.hpp): bitwise the plain steps, on any number of threads.
  template <class Starts, class AfterStep>
  void velocity_verlet_steps(const Starts& starts, double dt, std::size_t n,
                             AfterStep&& after_step) {
    fused_.steps(*this, starts, dt, n, std::forward<AfterStep>(after_step));
  }
  // Whether those steps choose their team size from their pace (engine::AdaptiveTeam) or always
  // run on all threads. The same bits either way.
  void set_adaptive_team(bool adaptive) noexcept { fused_.adaptive_team = adaptive; }

  void commit() {
    pairs_.commit();
    sides_.commit();
    book_.commit();
    ++steps_;
  }

  // --- state and observation ----------------------------------------------------------------
  [[nodiscard]] const Particles& particles() const noexcept { return state_.p; }
  [[nodiscard]] Particles& particles() noexcept { return state_.p; }
  [[nodiscard]] const std::optional<PunchBody>& punch() const noexcept { return sides_.punch(); }
  [[nodiscard]] const std::vector<HalfPlane>& walls() const noexcept { return sides_.walls(); }
  [[nodiscard]] std::size_t steps() const noexcept { return steps_; }
  [[nodiscard]] const StepStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const Config& config() const noexcept { return c_; }

  // Vertical force of the particles on the punch at the last evaluation (upward positive) [F].
  [[nodiscard]] double punch_load() const noexcept { return punch_force_.y(); }
  [[nodiscard]] Vec2 punch_force() const noexcept { return punch_force_; }
  // Sum of the wall reaction forces on the particles at the last evaluation [F].
  [[nodiscard]] Vec2 wall_force_on_particles() const noexcept { return wall_force_; }

  // Kinetic, potential, stored energies now; cumulative terms from the commits so far. Without
  // the ledger (books_losses false) the stored and dissipated terms are zero.
  [[nodiscard]] EnergyLedger ledger() const {
    StoredEnergy e;
    if constexpr (!books_losses) return book_.now(state_.p, state_.weight_x, state_.weight_y, e);
    auto add = [&e](const StoredEnergy& s) {
      e.normal += s.normal;
      e.tangential += s.tangential;
      e.rolling += s.rolling;
    };
    pairs_.add_stored_energy(state_.p, add);
    sides_.add_stored_energy(state_.p, eval_time_, add);
    return book_.now(state_.p, state_.weight_x, state_.weight_y, e);
  }
  // Rebuild the contact lists at the next evaluation (a restart point of the run: a replay from
  // it builds them there too).
  void request_rebuild() noexcept { rebuild_next_ = true; }
  // Where the contact lists were last built: the positions and the time (the punch's place). A
  // build from them gives the same lists, so a run restarted with it continues as if never
  // stopped (no rebuild the uninterrupted run would not have done).
  struct ListState {
    std::vector<double> x, y;  // [L] empty: build from the current positions
    double time = 0;           // [T]
  };
  [[nodiscard]] ListState list_state() const {
    ListState s;
    s.x.assign(pairs_.neighbors().built_x().begin(), pairs_.neighbors().built_x().end());
    s.y.assign(pairs_.neighbors().built_y().begin(), pairs_.neighbors().built_y().end());
    s.time = build_time_;
    return s;
  }
  // Resume: the history to place on the lists the next evaluation builds (from `list` when it
  // holds positions, then checked against the current ones as every evaluation is), and the
  // cumulative ledger terms and step count of the checkpoint.
  void restore(ContactHistory history, const EnergyLedger& cumulative, std::size_t steps,
               ListState list = {}) {
    pending_import_ = std::move(history);
    if (list.x.size() == state_.p.size() && list.y.size() == state_.p.size())
      pending_list_ = std::move(list);
    rebuild_next_ = true;
    book_.restore(cumulative);
    steps_ = steps;
  }

  // Contact history by particle identity (history_io.hpp).
  [[nodiscard]] ContactHistory export_history() const {
    return vdem::export_history(state_.p, pairs_, sides_);
  }
  // Restore saved history onto the current candidate lists (call after the first compute_forces,
  // which builds them, then evaluate forces again). Returns the number of records placed.
  std::size_t import_history(const ContactHistory& records) {
    return vdem::import_history(state_.p, pairs_, sides_, records);
  }
  // Start the energy balance from the current state (e.g. when the punch starts), after an
  // evaluation has built the contact lists. A contact touching now that has no history (placed
  // overlapping: an explicit list, a packing without history) is taken as loaded to its present
  // overlap D = delta: its force is the same (K1 delta, on the loading line), its stored energy
  // is counted in the reference, and no hysteresis is booked for a loading before the start.
  void reset_ledger() {
    seed_untracked_contacts();
    book_.restart();
    const EnergyLedger now = ledger();
    book_.set_reference(now.kinetic + now.potential + now.stored.total());
  }

  // Touching contacts without history get D = their overlap now (see reset_ledger); a normal law
  // without a largest-overlap history (the linear spring-dashpot) has nothing to seed.
  void seed_untracked_contacts() {
    auto seed = [](auto& h, double overlap) {
      if constexpr (requires { h.normal.max_overlap; }) {
        if (h.normal.max_overlap != 0) return false;
        h.normal.max_overlap = overlap;
        return true;
      } else {
        return false;
      }
    };
    pairs_.visit_touching(state_.p, [&](std::size_t k, const ContactKinematics& g) {
      auto h = pairs_.history().get(k);
      if (seed(h, g.overlap)) pairs_.history().set(k, h);
    });
    sides_.visit_touching(
        state_.p, eval_time_,
        [&](std::size_t c, const ContactKinematics& g) {
          seed(sides_.wall_history()[c], g.overlap);
        },
        [&](std::size_t c, const ContactKinematics& g) {
          seed(sides_.punch_history()[c], g.overlap);
        });
  }

  // Contacts touching at the last evaluation: particle indices (j = -1 - wall for walls, -1000 for
  // the punch) and the normal and tangential force magnitudes on i.
  struct ContactRecord {
    std::int64_t i, j;  // j: a particle, the wall -1 - j, or the punch (punch_tag)
    double normal_force, tangential_force;
    Vec2 point, normal;  // [L] the contact point; [-] the unit normal, from j towards i
  };
  [[nodiscard]] std::vector<ContactRecord> contact_records() const;

 private:
  friend class engine::SharedEvaluation;
  static constexpr std::size_t chunk = 1024;  // damping blocks: thread-count independent

  // --- the stages of engine::SharedEvaluation ------------------------------------------------
  [[nodiscard]] std::size_t particle_count() const noexcept { return state_.p.size(); }
  [[nodiscard]] std::size_t pair_chunks() const noexcept { return pairs_.chunks(); }
  [[nodiscard]] std::size_t damp_blocks() const noexcept {
    return (state_.p.size() + chunk - 1) / chunk;
  }
  [[nodiscard]] bool rebuild_requested() const noexcept { return rebuild_next_; }
  [[nodiscard]] bool damps() const noexcept { return c_.local_damping > 0; }
  [[nodiscard]] double travel_since_build(double t) const noexcept {
    return sides_.punch_travel(build_time_, t);
  }
  [[nodiscard]] EvaluationPlace place() const noexcept { return {steps_ + 1, eval_time_}; }

  // The packed kinematics and the list check of particles `range` for an evaluation whose punch
  // has travelled `travel` since the build; `moved` set if the list no longer holds. The check is
  // skipped when `check` is false (a rebuild is due anyway).
  void prepare_range(std::pair<std::size_t, std::size_t> range, double travel, bool check,
                     bool& moved) {
    const auto [begin, end] = range;
    state_.pack(begin, end);
    if (check && pairs_.neighbors().needs_rebuild(state_.p.x, state_.p.y, travel, begin, end)) {
#pragma omp atomic write
      moved = true;
    }
  }
  void begin_evaluation(double t) noexcept {
    eval_time_ = t;
    sides_.clear_failure();
  }
  // The rebuild when the list check failed or one was requested, with the resume's saved build
  // and history when one is pending.
  void prepare_lists(double t, bool rebuild_lists) {
    if (rebuild_lists) {
      if (pending_list_) {
        // The lists of the saved build, from its positions, then the check this evaluation would
        // have made against them.
        Particles& p = state_.p;
        std::swap(p.x, pending_list_->x);
        std::swap(p.y, pending_list_->y);
        try {
          rebuild(pending_list_->time);
        } catch (...) {
          std::swap(p.x, pending_list_->x);
          std::swap(p.y, pending_list_->y);
          throw;
        }
        std::swap(p.x, pending_list_->x);
        std::swap(p.y, pending_list_->y);
        pending_list_.reset();
        (void)import_history(pending_import_);
        pending_import_.clear();
        if (pairs_.neighbors().needs_rebuild(p.x, p.y, travel_since_build(t))) rebuild(t);
      } else {
        rebuild(t);
        if (!pending_import_.empty()) {
          (void)import_history(pending_import_);
          pending_import_.clear();
        }
      }
    }
    pairs_.size_chunks();
  }
  void evaluate_sides(std::size_t first, std::size_t last, bool head) noexcept {
    const auto r = sides_.ranges(first, last);
    sides_.evaluate(state_.p, place(), r);
    if (head) sides_.sum_head(r);
  }
  void evaluate_pair_chunk(std::size_t ch) noexcept {
    pairs_.evaluate_chunk(ch, state_, c_.dt);
  }
  // One thread, while the others gather (it reads only what the pair barrier completed): the
  // side sums and chunk summaries taken in fixed order, the pair and side checks made.
  void finish_contacts() {
    rebuild_next_ = false;
    auto& pending = book_.pending();
    pending = {};
    const auto sums = sides_.sum();
    pending.dissipated = sums.dissipated;
    pending.work_punch = sums.work_punch;
    wall_force_ = sums.wall_force;
    punch_force_ = sums.punch_force;
    std::size_t contacts = 0, coincident = 0;
    double worst = 0;
    for (const PairBatchSummary& c : pairs_.summaries()) {  // fixed order: thread-count independent
      if constexpr (books_losses) pending.dissipated += c.dissipated;
      contacts += c.contacts;
      coincident += c.coincident;
      worst = std::max(worst, c.worst_overlap_ratio);
    }
    stats_.contacts = contacts;
    stats_.max_overlap_ratio = worst;
    if (pairs_.ran_away(coincident, worst, c_.max_overlap_ratio))
      pairs_.report_failure(state_.p, place(), c_.max_overlap_ratio);
    sides_.rethrow_failure();
  }
  // Whether the evaluation has failed by the pair barrier (a side contact, or a pair the chunk
  // summaries flag): every thread reads the same, and then no thread moves a particle.
  [[nodiscard]] bool failed_before_gather() const noexcept {
    return sides_.failed() || pairs_.any_ran_away(c_.max_overlap_ratio);
  }
  void gather_block(std::size_t first, std::size_t last, bool& finite,
                    bool& sides_finite) noexcept {
    finite &= pairs_.gather(state_, first, last);
    sides_finite &= sides_.add_loads(state_.p, sides_.ranges(first, last));
  }
  // After the gather (one thread), when a gathered total is not finite.
  void report_non_finite(bool pairs, bool sides) const {
    if (pairs)
      state_.find_non_finite(place());  // the flag may be an overflow of fx + fy + tq alone
    if (sides) sides_.for_each_particle([&](std::size_t k) { state_.check_finite(k, place()); });
  }
  // Cundall's local non-viscous damping (deposition only): each DOF's force is reduced by
  // alpha |F| in the direction opposing its velocity. The removed power is booked as `damping`.
  [[nodiscard]] double damp_block(std::size_t b) noexcept {
    const double a = c_.local_damping;
    Particles& p = state_.p;
    double* __restrict fx = p.fx.data();
    double* __restrict fy = p.fy.data();
    double* __restrict tq = p.torque.data();
    const double* vx = p.vx.data();
    const double* vy = p.vy.data();
    const double* w = p.omega.data();
    auto one = [a](double& f, double v) {
      const double d = a * std::abs(f) * double((v > 0) - (v < 0));
      f -= d;
      return d * v;
    };
    double sum = 0;
    for (std::size_t k = b * chunk; k < std::min(p.size(), (b + 1) * chunk); ++k)
      sum += one(fx[k], vx[k]) + one(fy[k], vy[k]) + one(tq[k], w[k]);
    return sum;
  }
  void finish_damping(double removed_power) noexcept {
    book_.pending().damping = removed_power * c_.dt;
  }

  void rebuild(double t) {
    const Particles& p = state_.p;
    check_tunnelling(p, c_.dt, c_.max_overlap_ratio, steps_ + 1, t);
    const Box dom = c_.domain;
    if (const auto res = pairs_.rebuild(p, dom); !res.ok) {
      const std::size_t k = res.particle;
      std::ostringstream os;
      os << "particle id " << p.id[k] << " left the domain [" << dom.xmin << ", " << dom.ymin
         << ", " << dom.xmax << ", " << dom.ymax << "] at step " << steps_ + 1 << " (t = " << t
         << "): position (" << p.x[k] << ", " << p.y[k] << "), velocity (" << p.vx[k] << ", "
         << p.vy[k] << ")";
      throw Error(os.str());
    }
    sides_.rebuild(p, t, c_.skin);
    build_time_ = t;
    ++stats_.rebuilds;
    stats_.pairs = pairs_.pairs().size();
  }

  ParticleState state_;
  Config c_;
  PairContacts<PairModel> pairs_;
  RigidSides<WallModel> sides_;
  LedgerBook book_;
  engine::SharedEvaluation shared_;  // the evaluation's thread protocol
  engine::FusedVerlet fused_;        // the velocity Verlet steps
  StepStats stats_;
  Vec2 punch_force_ = Vec2::Zero();
  Vec2 wall_force_ = Vec2::Zero();
  bool rebuild_next_ = false;
  ContactHistory pending_import_;
  std::optional<ListState> pending_list_;
  double build_time_ = 0;
  double eval_time_ = 0;
  std::size_t steps_ = 0;
};

template <class PairModel, class WallModel>
auto Simulation<PairModel, WallModel>::contact_records() const -> std::vector<ContactRecord> {
  std::vector<ContactRecord> out;
  const auto pairs = pairs_.pairs();
  auto record = [&](std::int64_t i, std::int64_t j, const Vec2& f, const ContactKinematics& g) {
    const Vec2 centre(state_.p.x[std::size_t(i)], state_.p.y[std::size_t(i)]);
    out.push_back({i, j, f.dot(g.n), f.dot(g.t), centre + g.r_i, g.n});
  };
  const auto& loads = pairs_.loads();
  pairs_.visit_touching(state_.p, [&](std::size_t k, const ContactKinematics& g) {
    record(pairs[k].i, pairs[k].j, {loads[k].fx, loads[k].fy}, g);
  });
  const auto& wc = sides_.wall_candidates();
  const auto& wl = sides_.wall_loads();
  const auto& pc = sides_.punch_candidates();
  const auto& pl = sides_.punch_loads();
  sides_.visit_touching(
      state_.p, eval_time_,
      [&](std::size_t c, const ContactKinematics& g) {
        record(wc[c].particle, -1 - std::int64_t(wc[c].wall), {wl[c].fx, wl[c].fy}, g);
      },
      [&](std::size_t c, const ContactKinematics& g) {
        record(pc[c], punch_tag, {pl[c].fx, pl[c].fy}, g);
      });
  return out;
}

}  // namespace vdem
