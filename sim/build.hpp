// vdem — building a Simulation from a scene: kernel Params from the scene's laws, walls, the
// punch placed touching the highest particle under it. Used by `vdem run`, tests and benchmarks.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "error.hpp"
#include "model.hpp"
#include "scene.hpp"
#include "simulation.hpp"

namespace vdem {

// The compiled models, for the scene's normal law. Pairs: the laws the pair side runs, no more.
// Walls and punch share one model (one history layout for the rigid sides): it compiles every law
// either side runs, and a side that does not run one gets it inert (K = 0: no force, no energy,
// exactly). So the model is the union, and each side's physics is its own.
template <class Normal>
using PairChoice = std::variant<ContactModel<Normal>, ContactModel<Normal, CoulombSpring>,
                                ContactModel<Normal, CoulombSpring, RollingSpring>>;
template <class Normal>
using SideChoice = std::variant<ContactModel<Normal, CoulombSpring>,
                                ContactModel<Normal, CoulombSpring, RollingSpring>>;
template <class Normal = HystereticNormal>
[[nodiscard]] PairChoice<Normal> pair_model(const SideLaws& l) {
  if (l.rolling) return ContactModel<Normal, CoulombSpring, RollingSpring>{};
  if (l.sliding) return ContactModel<Normal, CoulombSpring>{};
  return ContactModel<Normal>{};
}
template <class Normal = HystereticNormal>
[[nodiscard]] SideChoice<Normal> side_model(const SceneLaws& l) {
  if (l.walls.rolling || (l.has_punch && l.punch.rolling))
    return ContactModel<Normal, CoulombSpring, RollingSpring>{};
  return ContactModel<Normal, CoulombSpring>{};
}
// f(pair model, wall and punch model), default-constructed tags, for the scene's laws.
template <class F>
decltype(auto) with_models(const SceneLaws& l, F&& f) {
  const auto run = [&](auto normal) -> decltype(auto) {
    using Normal = decltype(normal);
    return std::visit(f, pair_model<Normal>(l.pairs), side_model<Normal>(l));
  };
  if (l.pairs.normal == NormalLawKind::linear_dashpot) return run(LinearDashpotNormal{});
  return run(HystereticNormal{});
}

// Kernel parameters of one side: the laws it does not run are inert.
template <class Model>
[[nodiscard]] typename Model::Params params_for(const ContactLaw& l, const SideLaws& side) {
  typename Model::Params p{};
  if constexpr (std::is_same_v<typename Model::NormalLaw, LinearDashpotNormal>)
    p.normal = {l.k_normal, l.restitution};
  else
    p.normal = {l.k_normal, l.unload_ratio};
  if constexpr (Model::has_tangential)
    p.tangential = {side.sliding ? l.k_tangential : 0.0, side.sliding ? l.friction : 0.0};
  if constexpr (Model::has_rolling)
    p.rolling = {side.rolling ? l.k_rolling : 0.0, l.rolling_friction, l.rolling_lever_scale,
                 l.rolling_lever_fixed};
  return p;
}

[[nodiscard]] inline std::vector<HalfPlane> make_walls(const Scene& s) {
  std::vector<HalfPlane> w;
  for (const Wall& x : s.walls)
    w.push_back({{x.point[0], x.point[1]}, {x.normal[0], x.normal[1]}, Vec2::Zero()});
  return w;
}

// The simulation's configuration for one phase's laws (pairs, walls, punch) and dt.
template <class PM, class WM>
[[nodiscard]] typename Simulation<PM, WM>::Config make_config(const Scene& s, const PhaseLaws& l,
                                                              double mean_radius) {
  typename Simulation<PM, WM>::Config c;
  c.pair = params_for<PM>(l.pairs, l.sides.pairs);
  c.wall = params_for<WM>(l.walls, l.sides.walls);
  c.punch = params_for<WM>(l.punch, l.sides.punch);
  c.gravity = {s.gravity[0], s.gravity[1]};
  c.dt = l.dt;
  c.skin = s.skin > 0 ? s.skin : 0.4 * mean_radius;
  c.domain = Box{s.domain[0], s.domain[1], s.domain[2], s.domain[3]};
  c.max_overlap_ratio = s.max_overlap_fraction;
  c.types = l.types;
  for (std::size_t e = 0; e < l.pair_types.law.size(); ++e)
    c.pair_types.push_back(params_for<PM>(l.pair_types.law[e], l.pair_types.runs[e]));
  for (std::size_t e = 0; e < l.wall_types.law.size(); ++e)
    c.wall_types.push_back(params_for<WM>(l.wall_types.law[e], l.wall_types.runs[e]));
  for (std::size_t e = 0; e < l.punch_types.law.size(); ++e)
    c.punch_types.push_back(params_for<WM>(l.punch_types.law[e], l.punch_types.runs[e]));
  return c;
}
template <class PM, class WM>
[[nodiscard]] typename Simulation<PM, WM>::Config make_config(const Scene& s, const ContactLaw& pp,
                                                              const ContactLaw& pw,
                                                              const ContactLaw& pu, double dt,
                                                              double mean_radius) {
  return make_config<PM, WM>(s, phase_laws(s, pp, pw, pu, true, dt), mean_radius);
}

[[nodiscard]] inline double mean_radius(const Particles& p) {
  double sum = 0;
  for (double r : p.radius) sum += r;
  return p.size() ? sum / double(p.size()) : 1;
}

// The scene's punch, its bottom face at the scene's `bottom` or touching the highest particle
// under it (face or corner).
[[nodiscard]] inline std::optional<PunchBody> place_punch(const Scene& s, const Particles& p) {
  if (!s.punch) return std::nullopt;
  PunchBody b;
  b.width = s.punch->width;
  b.height = s.punch->height;
  b.centre_x = s.punch->centre_x;
  b.velocity = {s.punch->velocity[0], s.punch->velocity[1]};
  b.bottom0 = s.punch->bottom ? *s.punch->bottom : touching_bottom(p, b.centre_x, b.width);
  if (!std::isfinite(b.bottom0))
    throw Error(s.file + ": punch.bottom is unset and no particle lies under the punch to touch");
  return b;
}

// The scene's punch-phase simulation of particles p (from scene_particles), ready for a stepper.
template <class PM, class WM>
[[nodiscard]] Simulation<PM, WM> build_simulation(const Scene& s, Particles p) {
  auto cfg = make_config<PM, WM>(s, resolve_model(s).run, mean_radius(p));
  auto punch = place_punch(s, p);
  return Simulation<PM, WM>(std::move(p), make_walls(s), punch, cfg);
}

// Start as `vdem run` does: the first evaluation builds the contact lists, the packing's history
// (by particle identity) is placed on them and the forces are evaluated again from it; the energy
// ledger starts here.
template <class Sim, class Stepper>
void start_from_history(Sim& sim, Stepper& stepper, const ContactHistory& history) {
  stepper.initialize(sim, 0.0);
  if (!history.empty()) {
    sim.import_history(history);
    stepper.initialize(sim, 0.0);
  }
  sim.reset_ledger();
}

}  // namespace vdem
