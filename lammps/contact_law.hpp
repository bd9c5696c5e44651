// vdem plugin for LAMMPS — one contact's law set as the plugin's keywords give it, without LAMMPS:
// the normal law (the paper's Walton–Braun hysteresis or the linear spring–dashpot), the
// Coulomb-capped tangential spring and, with K^m > 0, the rolling spring; and its evaluation on a
// contact whose history is LAMMPS's three per-contact values. `pair_style vdem`, `fix vdem/wall`
// (vdem_law.h) and the two-body comparison program (tests/lammps/two_body.cpp) all build their
// law with assemble_law, so both sides of a comparison read the same keywords the same way.
//
//   normal_law walton_braun | linear_dashpot   the normal law (default walton_braun)
//   k_normal K       K^n [F/L], loading stiffness (the dashpot's spring k_n) (required)
//   unload_ratio E   E_r [-] >= 1, unloading stiffness K2 = E_r K^n (walton_braun: required)
//   restitution e    e in (0, 1], the dashpot's restitution (linear_dashpot: required)
//   k_tangential K   K^s [F/L], incremental tangential spring (required)
//   friction mu      tan(phi) [-], Coulomb cap of the tangential spring (required)
//   k_rolling K      K^m [F/rad], rolling spring; 0 or absent = no rolling resistance
//   rolling_friction mu_m   tan(phi_m), cap of the rolling spring (required with k_rolling > 0)
//   rolling_lever_scale s, rolling_lever_fixed l   lever L = s R* + l (default s = 1, l = 0)
#pragma once

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <string_view>

#include "contact/model.hpp"
#include "contact/validate.hpp"
#include "kernels/geometry.hpp"

namespace vdem::lammps {

// The numeric keywords, in the order the usage line names them.
inline constexpr std::array<std::string_view, 9> law_numbers = {
    "k_normal",  "unload_ratio",     "restitution",         "k_tangential",       "friction",
    "k_rolling", "rolling_friction", "rolling_lever_scale", "rolling_lever_fixed"};
inline constexpr std::string_view law_usage =
    "expected keywords [normal_law walton_braun|linear_dashpot] k_normal K "
    "unload_ratio E_r (walton_braun) | restitution e (linear_dashpot) k_tangential K_s friction mu "
    "[k_rolling K_m rolling_friction mu_m [rolling_lever_scale s] [rolling_lever_fixed l]]";

struct Law {
  bool dashpot = false;  // the normal law: the linear spring–dashpot, else Walton–Braun
  bool rolling = false;  // K^m > 0: the rolling spring runs
  HystereticNormal::Params walton_braun;
  LinearDashpotNormal::Params linear_dashpot;
  CoulombSpring::Params tangential;
  RollingSpring::Params rolling_spring;

  // f.template operator()<Model>(params) with the model these laws compose and its parameters.
  template <class F>
  decltype(auto) visit(F&& f) const {
    if (dashpot) {
      if (rolling)
        return f.template operator()<DashpotModel>(
            DashpotModel::Params{linear_dashpot, tangential, rolling_spring});
      return f.template operator()<DashpotNoRollingModel>(
          DashpotNoRollingModel::Params{linear_dashpot, tangential, {}});
    }
    if (rolling)
      return f.template operator()<PaperModel>(
          PaperModel::Params{walton_braun, tangential, rolling_spring});
    return f.template operator()<NoRollingModel>(
        NoRollingModel::Params{walton_braun, tangential, {}});
  }
};

// The law from the keywords a command gave: `normal_law` (empty = walton_braun) and the numeric
// keywords by name. Returns an error message naming the keyword, the value and what was expected
// (empty when the law is valid, with `out` set).
[[nodiscard]] inline std::string assemble_law(std::string_view normal_law,
                                              const std::map<std::string, double>& numbers,
                                              Law& out) {
  Law law;
  if (normal_law == "linear_dashpot")
    law.dashpot = true;
  else if (!normal_law.empty() && normal_law != "walton_braun")
    return "normal_law " + std::string(normal_law) +
           " is invalid: expected walton_braun or linear_dashpot";
  auto given = [&](std::string_view key) { return numbers.count(std::string(key)) > 0; };
  auto at = [&](std::string_view key) { return numbers.at(std::string(key)); };
  const std::string_view own = law.dashpot ? "restitution" : "unload_ratio";
  const std::string_view other = law.dashpot ? "unload_ratio" : "restitution";
  for (const std::string_view key :
       {std::string_view("k_normal"), own, std::string_view("k_tangential"),
        std::string_view("friction")})
    if (!given(key))
      return "missing coefficient " + std::string(key) + " (" + std::string(law_usage) + ")";
  if (given(other))
    return std::string(other) + " is a keyword of the other normal law (normal_law " +
           (law.dashpot ? "linear_dashpot" : "walton_braun") + " has " + std::string(own) + ")";
  if (law.dashpot)
    law.linear_dashpot = {at("k_normal"), at("restitution")};
  else
    law.walton_braun = {at("k_normal"), at("unload_ratio")};
  law.tangential = {at("k_tangential"), at("friction")};
  const double k_rolling = given("k_rolling") ? at("k_rolling") : 0.0;
  if (!(k_rolling >= 0) || !std::isfinite(k_rolling))
    return describe("k_rolling", k_rolling, "0 (no rolling resistance) or a finite number > 0");
  law.rolling = k_rolling > 0;
  if (law.rolling) {
    if (!given("rolling_friction"))
      return "missing coefficient rolling_friction (k_rolling > 0 needs it)";
    law.rolling_spring.k_rolling = k_rolling;
    law.rolling_spring.friction = at("rolling_friction");
    if (given("rolling_lever_scale")) law.rolling_spring.lever_scale = at("rolling_lever_scale");
    if (given("rolling_lever_fixed")) law.rolling_spring.lever_fixed = at("rolling_lever_fixed");
  } else {
    for (const auto key : {"rolling_friction", "rolling_lever_scale", "rolling_lever_fixed"})
      if (given(key)) return std::string(key) + " given without k_rolling > 0";
  }
  std::string m =
      law.visit([]<class Model>(const typename Model::Params& p) { return vdem::validate(p); });
  if (m.empty()) out = law;
  return m;
}

// The three history values LAMMPS stores per contact: D [L] (the largest overlap of the
// Walton–Braun law; 0 with the dashpot, which keeps none), f_s [F], m_c [F].
inline constexpr int history_size = 3;

// Evaluates a touching contact with the law, reading and (when `commit`) writing the history.
[[nodiscard]] inline PairLoad evaluate(const Law& law, double* history, const ContactKinematics& k,
                                       double dt, bool commit) {
  return law.visit([&]<class Model>(const typename Model::Params& p) {
    typename Model::History h{};
    constexpr bool keeps_overlap = Model::normal_fields == 1;
    if constexpr (keeps_overlap) h.normal.max_overlap = history[0];
    h.tangential.force = history[1];
    if constexpr (Model::has_rolling) h.rolling.moment = history[2];
    const auto r = Model::evaluate(p, h, k, dt);
    if (commit) {
      if constexpr (keeps_overlap) history[0] = r.next.normal.max_overlap;
      history[1] = r.next.tangential.force;
      if constexpr (Model::has_rolling) history[2] = r.next.rolling.moment;
    }
    return r.load;
  });
}

}  // namespace vdem::lammps
