// vdem — the critical time step of a scene's laws on its particles (docs/stability.md): the
// report `vdem run` prints and the check that refuses a dt beyond the safety fraction.
#include <cstdio>
#include <limits>
#include <sstream>
#include <utility>

#include "error.hpp"
#include "run_parts.hpp"

namespace vdem {

StabilityReport stability_report(const Particles& p, const PhaseLaws& laws) {
  StabilityReport r;
  r.laws = laws.sides;
  if (p.size() == 0) return r;
  // The smallest disk of each type: the lightest of its material, the stiffest of its modes.
  std::vector<std::size_t> smallest;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::size_t t = p.type.empty() ? 0 : p.type[k];
    if (t >= smallest.size()) smallest.resize(t + 1, p.size());
    if (smallest[t] == p.size() || p.radius[k] < p.radius[smallest[t]]) smallest[t] = k;
  }
  // Only the laws a side runs contribute their modes.
  const auto stiff = [](const ContactLaw& l, double r_eff, const SideLaws& side) {
    PairStiffness k;
    k.k_normal = l.k_normal;
    k.unload_ratio = l.unload_ratio;
    if (l.normal_law == NormalLawKind::linear_dashpot)
      k.damping_ratio = LinearDashpotNormal::Params{l.k_normal, l.restitution}.damping_ratio();
    k.k_tangential = side.sliding ? l.k_tangential : 0;
    k.k_rolling = side.rolling ? l.k_rolling : 0;
    k.rolling_lever = l.rolling_lever_scale * r_eff + l.rolling_lever_fixed;
    return k;
  };
  // Every pair of types present, their smallest disks (the lightest pair of the two) with the
  // pair's own law set; every type at the walls and the punch with its own.
  const std::size_t n = laws.types;
  auto entry = [](const TypeTable& t, std::size_t e, const ContactLaw& side_law,
                  const SideLaws& side) {
    return t.empty() ? std::pair<const ContactLaw&, const SideLaws&>{side_law, side}
                     : std::pair<const ContactLaw&, const SideLaws&>{t.law[e], t.runs[e]};
  };
  bool first = true, first_type = true;
  for (std::size_t a = 0; a < smallest.size(); ++a) {
    if (smallest[a] == p.size()) continue;  // a type no particle has
    const std::size_t ka = smallest[a];
    const double ra = p.radius[ka], ima = p.inv_mass[ka], iia = p.inv_inertia[ka];
    for (std::size_t b = a; b < smallest.size(); ++b) {
      if (smallest[b] == p.size()) continue;
      const std::size_t kb = smallest[b];
      const double rb = p.radius[kb];
      const PairInertia pair{ima, p.inv_mass[kb], iia, p.inv_inertia[kb], ra, rb};
      const auto [law, side] = entry(laws.pair_types, a * n + b, laws.pairs, r.laws.pairs);
      const PairStiffness k = stiff(law, ra * rb / (ra + rb), side);
      const CriticalDt dense = critical_dt(k, pair, r.contacts_per_particle);
      if (first || dense.min() < r.pair_dense.min()) {
        r.pair = critical_dt(k, pair);
        r.pair_dense = dense;
        r.pair_types = {std::uint32_t(a), std::uint32_t(b)};
      }
      first = false;
    }
    const PairInertia wall{ima, 0, iia, 0, ra, 0};
    const auto [wlaw, wside] = entry(laws.wall_types, a, laws.walls, r.laws.walls);
    const CriticalDt w = critical_dt(stiff(wlaw, ra, wside), wall);
    if (first_type || w.min() < r.wall.min()) r.wall = w, r.wall_type = std::uint32_t(a);
    if (r.laws.has_punch) {
      const auto [plaw, pside] = entry(laws.punch_types, a, laws.punch, r.laws.punch);
      const CriticalDt u = critical_dt(stiff(plaw, ra, pside), wall);
      if (first_type || u.min() < r.punch.min()) r.punch = u, r.punch_type = std::uint32_t(a);
    }
    first_type = false;
  }
  return r;
}

StabilityReport stability_report(const Scene& s, const Particles& p) {
  return stability_report(p, resolve_model(s).run);
}

std::string format_stability(const StabilityReport& r, double dt, double safety) {
  std::ostringstream os;
  os.precision(4);
  const SceneLaws& l = r.laws;
  // One row per mode some side runs; "-" where a side does not run it.
  auto row = [&](const char* mode, double CriticalDt::*m, bool SideLaws::*runs) {
    auto on = [&](const SideLaws& side) { return !runs || side.*runs; };
    if (!on(l.pairs) && !on(l.walls) && !(l.has_punch && on(l.punch))) return;
    const char* sep = ": ";
    auto cell = [&](const char* name, const CriticalDt& c, const SideLaws& side) {
      os << sep << name << ' ';
      if (on(side))
        os << c.*m << " s";
      else
        os << '-';
      sep = ", ";
    };
    os << "  " << mode;
    cell("pair", r.pair, l.pairs);
    cell("dense", r.pair_dense, l.pairs);
    cell("wall", r.wall, l.walls);
    if (l.has_punch) cell("punch", r.punch, l.punch);
    os << "\n";
  };
  os << "critical time step (2/omega, smallest disk; dense = " << r.contacts_per_particle
     << " contacts per disk):\n";
  row("normal loading  ", &CriticalDt::normal_loading, nullptr);
  row("normal unloading", &CriticalDt::normal_unloading, nullptr);
  row("tangential      ", &CriticalDt::tangential, &SideLaws::sliding);
  row("rolling         ", &CriticalDt::rolling, &SideLaws::rolling);
  os << "  dt = " << dt << " s is " << dt / r.limit() << " of the dense limit " << r.limit()
     << " s (" << to_string(r.pair_dense.limiting_mode()) << "); safety fraction " << safety
     << "\n";
  return os.str();
}

void run_detail::check_dt(const Scene& s, const Particles& p, const PhaseLaws& laws,
                          const RunOptions& o, const std::string& key) {
  const StabilityReport st = stability_report(p, laws);
  if (o.verbosity > 0) std::fputs(format_stability(st, laws.dt, s.dt_safety).c_str(), stderr);
  if (laws.dt > s.dt_safety * st.limit() && !(s.allow_unstable_dt || o.allow_unstable_dt)) {
    std::ostringstream os;
    os.precision(4);
    os << s.file << ": " << key << " = " << laws.dt << " s exceeds dt_safety (" << s.dt_safety
       << ") x the critical time step " << st.limit() << " s, limited by "
       << to_string(st.pair_dense.limiting_mode())
       << ": expected dt <= " << s.dt_safety * st.limit()
       << " s (or run.allow_unstable_dt = true / --allow-unstable-dt to run anyway)";
    throw Error(os.str());
  }
}

}  // namespace vdem
