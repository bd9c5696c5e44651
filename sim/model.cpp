#include "model.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace vdem {

double Material::mass(double r) const noexcept {
  if (mass_model == MassModel::disk) return density * M_PI * r * r * thickness;
  return 4.0 / 3.0 * density * M_PI * r * r * r;
}

double Material::inertia(double r) const noexcept {
  return (mass_model == MassModel::disk ? 0.5 : 0.4) * mass(r) * r * r;
}

namespace {

// A side's table from its law set and the scene's entries for it (none: an empty table), and
// what the side then runs: every law an entry runs.
TypeTable type_table(const ContactLaw& side, const std::vector<TypeLaw>& entries, bool pair,
                     std::size_t types, bool rolling_allowed, TypeLawsOf of, SideLaws& runs) {
  TypeTable t;
  if (of == TypeLawsOf::none || entries.empty()) return t;
  t.law.assign(pair ? types * types : types, side);
  for (const TypeLaw& e : entries) {
    const ContactLaw& l = of == TypeLawsOf::run ? e.law : e.deposition;
    const auto [a, b] = e.types;
    if (pair)
      t.law[a * types + b] = t.law[b * types + a] = l;
    else
      t.law[a] = l;
  }
  for (const ContactLaw& l : t.law) {
    t.runs.push_back(side_laws(l, rolling_allowed));
    runs.sliding |= t.runs.back().sliding;
    runs.rolling |= t.runs.back().rolling;
  }
  return t;
}

}  // namespace

PhaseLaws phase_laws(const Scene& s, const ContactLaw& pairs, const ContactLaw& walls,
                     const ContactLaw& punch, bool has_punch, double dt, TypeLawsOf of) {
  PhaseLaws l;
  l.pairs = pairs, l.walls = walls, l.punch = punch, l.dt = dt;
  l.sides = {side_laws(pairs, true), side_laws(walls, s.rolling_at_walls),
             side_laws(punch, s.rolling_at_walls), has_punch};
  l.types = particle_types(s).size();
  l.pair_types = type_table(pairs, s.type_pairs, true, l.types, true, of, l.sides.pairs);
  l.wall_types =
      type_table(walls, s.type_walls, false, l.types, s.rolling_at_walls, of, l.sides.walls);
  // The deposition has no punch: its walls' law stands in for it, by type too.
  l.punch_types = type_table(punch, of == TypeLawsOf::deposition ? s.type_walls : s.type_punch,
                             false, l.types, s.rolling_at_walls, of, l.sides.punch);
  return l;
}

SceneModel resolve_model(const Scene& s) {
  SceneModel m;
  // A weight density [F/L^3] is a mass density times |g|.
  const double per =
      s.density_meaning == DensityMeaning::mass ? 1.0 : std::hypot(s.gravity[0], s.gravity[1]);
  for (const ParticleType& t : particle_types(s)) {
    const double rho = s.density_meaning == DensityMeaning::mass ? t.density : t.density / per;
    m.materials.push_back({t.name, t.mass_model, rho, t.thickness});
  }
  m.run = phase_laws(s, s.particle_particle, s.particle_wall, s.particle_punch, s.punch.has_value(),
                     s.dt, TypeLawsOf::run);
  const ContactLaw& dep_walls = s.deposition.particle_wall.value_or(s.particle_wall);
  m.deposition = phase_laws(s, s.deposition.particle_particle.value_or(s.particle_particle),
                            dep_walls, dep_walls, false,
                            s.deposition.dt > 0 ? s.deposition.dt : s.dt, TypeLawsOf::deposition);
  return m;
}

SceneLaws scene_laws(const Scene& s) {
  return resolve_model(s).run.sides;
}

void set_masses(Particles& p, const std::vector<Material>& materials) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Material& mat = materials[p.type.empty() ? 0 : p.type[k]];
    const double r = p.radius[k];
    const double m = mat.mass(r);
    p.mass[k] = m;
    p.inv_mass[k] = 1 / m;
    p.inv_inertia[k] = 1 / mat.inertia(r);
  }
}

std::vector<std::uint32_t> generated_types(const GeneratedParticles& g) {
  std::vector<std::uint32_t> t(g.count, 0);
  if (!g.type_pattern.empty()) {
    for (std::size_t k = 0; k < t.size(); ++k) t[k] = g.type_pattern[k % g.type_pattern.size()];
  } else if (!g.type_mix.empty()) {
    // Exact counts: floor of each share, the rest to the largest remainders (ties: lower type).
    const double total = std::accumulate(g.type_mix.begin(), g.type_mix.end(), 0.0);
    std::vector<std::size_t> count(g.type_mix.size());
    std::vector<std::pair<double, std::size_t>> rest;
    std::size_t placed = 0;
    for (std::size_t i = 0; i < count.size(); ++i) {
      const double share = double(g.count) * g.type_mix[i] / total;
      count[i] = std::size_t(std::floor(share));
      placed += count[i];
      rest.push_back({-(share - std::floor(share)), i});
    }
    std::sort(rest.begin(), rest.end());
    for (std::size_t i = 0; placed < g.count; ++i, ++placed) ++count[rest[i % rest.size()].second];
    std::size_t k = 0;
    for (std::size_t i = 0; i < count.size(); ++i)
      for (std::size_t c = 0; c < count[i]; ++c) t[k++] = std::uint32_t(i);
    // Fisher–Yates from its own stream of the seed (radii and jitter draw from the seed itself).
    std::mt19937_64 rng(g.seed ^ 0x9e3779b97f4a7c15ull);
    for (std::size_t i = t.size(); i > 1; --i) std::swap(t[i - 1], t[rng() % i]);
  }
  return t;
}

std::string describe(const SideLaws& l) {
  std::string out = l.normal == NormalLawKind::linear_dashpot ? "linear spring-dashpot normal"
                                                              : "hysteretic normal";
  if (l.sliding) out += " + Coulomb sliding";
  if (l.rolling) out += " + rolling resistance";
  return out;
}

std::string describe(const SceneLaws& l) {
  std::string out =
      "contact laws: particle pairs: " + describe(l.pairs) + "; walls: " + describe(l.walls);
  if (l.has_punch) out += "; punch: " + describe(l.punch);
  return out;
}

}  // namespace vdem
