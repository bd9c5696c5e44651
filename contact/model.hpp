// vdem — composition of one normal, one tangential and one rolling law into a contact model.
// A disabled law (NoTangential, NoRolling) has empty Params and State and emits no code: each
// law runs under `if constexpr`, so a scene without rolling resistance never pays for it. The
// same holds for the energy each law dissipates: a model with Ledger::off books none of it
// (Result::dissipated stays zero), and a kernel that sums losses only under `if constexpr
// (Model::books_losses)` leaves the laws' loss arithmetic unused, so the compiler removes it.
#pragma once

#include <array>
#include <cstddef>
#include <type_traits>

#include "../kernels/geometry.hpp"
#include "../kernels/moment_update.hpp"
#include "context.hpp"
#include "normal_hysteretic.hpp"
#include "normal_linear_dashpot.hpp"
#include "rolling_spring.hpp"
#include "tangential_coulomb.hpp"

namespace vdem {

// Energy lost in one evaluation of a contact, by mechanism [F L], each >= 0.
struct Dissipation {
  double normal = 0;   // hysteresis of the normal law
  double sliding = 0;  // Coulomb slip
  double rolling = 0;  // rolling slip
  Dissipation& operator+=(const Dissipation& o) noexcept {
    normal += o.normal;
    sliding += o.sliding;
    rolling += o.rolling;
    return *this;
  }
  [[nodiscard]] double total() const noexcept { return normal + sliding + rolling; }
};

// Elastic energy held in a contact's springs [F L].
struct StoredEnergy {
  double normal = 0;
  double tangential = 0;
  double rolling = 0;
  [[nodiscard]] double total() const noexcept { return normal + tangential + rolling; }
};

// The parameters of a model: one Params per law (validated by validate.hpp, at the boundary).
template <class Normal, class Tangential, class Rolling>
struct ModelParams {
  typename Normal::Params normal;
  [[no_unique_address]] typename Tangential::Params tangential;
  [[no_unique_address]] typename Rolling::Params rolling;
};

// Whether a model books the energy its laws dissipate, per mechanism, for the energy ledger.
// Off changes no force, torque or history: only the losses are not summed.
enum class Ledger { on, off };

template <class Normal, class Tangential = NoTangential, class Rolling = NoRolling,
          Ledger L = Ledger::on>
struct ContactModel {
  using NormalLaw = Normal;
  using TangentialLaw = Tangential;
  using RollingLaw = Rolling;
  static constexpr bool has_tangential = Tangential::enabled;
  static constexpr bool has_rolling = Rolling::enabled;
  static constexpr bool books_losses = L == Ledger::on;
  // The same laws with the losses booked or not (the history layout is the same).
  using WithLedger = ContactModel<Normal, Tangential, Rolling, Ledger::on>;
  using WithoutLedger = ContactModel<Normal, Tangential, Rolling, Ledger::off>;

  using Params = ModelParams<Normal, Tangential, Rolling>;

  // Each law's constants, prepared once (no division left for the contact loop).
  struct Coefficients {
    typename Normal::Coefficients normal;
    [[no_unique_address]] typename Tangential::Coefficients tangential;
    [[no_unique_address]] typename Rolling::Coefficients rolling;
  };
  [[nodiscard]] static constexpr Coefficients prepare(const Params& p) noexcept {
    return {Normal::prepare(p.normal), Tangential::prepare(p.tangential),
            Rolling::prepare(p.rolling)};
  }

  // The per-contact history; default-constructed = a new contact.
  struct History {
    typename Normal::State normal;
    [[no_unique_address]] typename Tangential::State tangential;
    [[no_unique_address]] typename Rolling::State rolling;
  };
  // Its fields as one list: the normal law's, then the tangential law's, then the rolling law's.
  static constexpr std::size_t normal_fields = state_field_count<typename Normal::State>;
  static constexpr std::size_t tangential_fields = state_field_count<typename Tangential::State>;
  static constexpr std::size_t rolling_fields = state_field_count<typename Rolling::State>;
  static constexpr std::size_t history_fields = normal_fields + tangential_fields + rolling_fields;
  // f(index, FieldInfo, value) for every field of h (History, const or not), index in that list.
  template <class H, class F>
  static constexpr void for_each_history_field(H& h, F&& f) {
    for_each_state_field<typename Normal::State>(h.normal, 0, f);
    for_each_state_field<typename Tangential::State>(h.tangential, normal_fields, f);
    for_each_state_field<typename Rolling::State>(h.rolling, normal_fields + tangential_fields, f);
  }
  [[nodiscard]] static constexpr std::array<FieldInfo, history_fields> history_columns() noexcept {
    std::array<FieldInfo, history_fields> out{};
    const History h{};
    for_each_history_field(h, [&out](std::size_t k, FieldInfo i, const double&) { out[k] = i; });
    return out;
  }
  // True for a new contact's history (every field zero).
  [[nodiscard]] static constexpr bool is_fresh(const History& h) noexcept {
    bool fresh = true;
    for_each_history_field(h, [&fresh](std::size_t, FieldInfo, double v) { fresh &= v == 0; });
    return fresh;
  }

  struct Result {
    PairLoad load;           // on i; the moment update applies the opposite to j
    History next;            // committed by the time loop once per accepted step
    Dissipation dissipated;  // zero unless books_losses
  };

  // Evaluate a touching contact (k.overlap > 0). Pure: the caller commits `next`. Every law gets
  // the same context; the tangential and rolling laws see the normal law's force in it.
  [[nodiscard]] static Result evaluate(const Coefficients& p, const History& h,
                                       const ContactKinematics& k, double dt) noexcept {
    Result r{};
    ContactContext c;
    c.overlap = k.overlap, c.overlap_rate = -k.v_n(), c.r_eff = k.r_eff, c.m_eff = k.m_eff;
    c.omega_rel = k.omega_rel, c.dt = dt;
    if constexpr (has_tangential) c.v_t = k.v_t();
    const auto nr = Normal::evaluate(p.normal, h.normal, c);
    r.next.normal = nr.next;
    if constexpr (books_losses) r.dissipated.normal = nr.dissipated;
    r.load.force = nr.force * k.n;
    c.normal_force = nr.force;
    if constexpr (has_tangential) {
      const auto tr = Tangential::evaluate(p.tangential, h.tangential, c);
      r.next.tangential = tr.next;
      if constexpr (books_losses) r.dissipated.sliding = tr.dissipated;
      r.load.force += tr.force * k.t;
    }
    if constexpr (has_rolling) {
      const auto rr = Rolling::evaluate(p.rolling, h.rolling, c);
      r.next.rolling = rr.next;
      if constexpr (books_losses) r.dissipated.rolling = rr.dissipated;
      r.load.couple = rr.torque;
    }
    return r;
  }
  [[nodiscard]] static Result evaluate(const Params& p, const History& h,
                                       const ContactKinematics& k, double dt) noexcept {
    return evaluate(prepare(p), h, k, dt);
  }

  // Energy held by a contact in history h at overlap `overlap` with effective radius r_eff.
  [[nodiscard]] static StoredEnergy stored_energy(const Coefficients& c, const History& h,
                                                  double overlap, double r_eff) noexcept {
    StoredEnergy e;
    if (overlap > 0) e.normal = Normal::elastic_energy(c.normal, h.normal, overlap);
    if constexpr (has_tangential)
      e.tangential = Tangential::stored_energy(c.tangential, h.tangential);
    if constexpr (has_rolling) e.rolling = Rolling::stored_energy(c.rolling, h.rolling, r_eff);
    return e;
  }
  [[nodiscard]] static StoredEnergy stored_energy(const Params& p, const History& h, double overlap,
                                                  double r_eff) noexcept {
    return stored_energy(prepare(p), h, overlap, r_eff);
  }
};

using PaperModel = ContactModel<HystereticNormal, CoulombSpring, RollingSpring>;
using NoRollingModel = ContactModel<HystereticNormal, CoulombSpring>;
using FrictionlessModel = ContactModel<HystereticNormal>;
// The linear spring–dashpot with the paper's tangential and rolling laws (or fewer).
using DashpotModel = ContactModel<LinearDashpotNormal, CoulombSpring, RollingSpring>;
using DashpotNoRollingModel = ContactModel<LinearDashpotNormal, CoulombSpring>;
using DashpotFrictionlessModel = ContactModel<LinearDashpotNormal>;

}  // namespace vdem
