// vdem — composition of one normal, one tangential and one rolling law into a contact model.
// A disabled law (NoTangential, NoRolling) has empty Params and State and emits no code: each
// law runs under `if constexpr`, so a scene without rolling resistance never pays for it.
#pragma once

#include <string>
#include <type_traits>

#include "../kernels/geometry.hpp"
#include "../kernels/moment_update.hpp"
#include "normal_hysteretic.hpp"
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

template <class Normal, class Tangential = NoTangential, class Rolling = NoRolling>
struct ContactModel {
  using NormalLaw = Normal;
  using TangentialLaw = Tangential;
  using RollingLaw = Rolling;
  static constexpr bool has_tangential = Tangential::enabled;
  static constexpr bool has_rolling = Rolling::enabled;

  struct Params {
    typename Normal::Params normal;
    [[no_unique_address]] typename Tangential::Params tangential;
    [[no_unique_address]] typename Rolling::Params rolling;
    [[nodiscard]] std::string validate() const {
      if (auto m = normal.validate(); !m.empty()) return m;
      if (auto m = tangential.validate(); !m.empty()) return m;
      return rolling.validate();
    }
  };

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

  struct Result {
    PairLoad load;  // on i; the moment update applies the opposite to j
    History next;   // committed by the time loop once per accepted step
    Dissipation dissipated;
  };

  // Evaluate a touching contact (k.overlap > 0). Pure: the caller commits `next`.
  [[nodiscard]] static Result evaluate(const Coefficients& p, const History& h,
                                       const ContactKinematics& k, double dt) noexcept {
    Result r{};
    const auto nr = Normal::evaluate(p.normal, h.normal, k.overlap);
    r.next.normal = nr.next;
    r.dissipated.normal = nr.dissipated;
    r.load.force = nr.force * k.n;
    if constexpr (has_tangential) {
      const auto tr = Tangential::evaluate(p.tangential, h.tangential, k.v_t(), nr.force, dt);
      r.next.tangential = tr.next;
      r.dissipated.sliding = tr.dissipated;
      r.load.force += tr.force * k.t;
    }
    if constexpr (has_rolling) {
      const auto rr = Rolling::evaluate(p.rolling, h.rolling, k.omega_rel, nr.force, k.r_eff, dt);
      r.next.rolling = rr.next;
      r.dissipated.rolling = rr.dissipated;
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
    if (overlap > 0) {
      const double f = Normal::evaluate(c.normal, h.normal, overlap).force;
      e.normal = Normal::stored_energy(c.normal, f);
    }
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

}  // namespace vdem
