// vdem — a scene resolved once into what the deposition, the run, the stability report and the
// outputs read: the materials (particle types) with their mass densities, and the law set of each
// side (particle pairs, the walls, the punch) for the deposition and for the run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "particles.hpp"
#include "scene.hpp"

namespace vdem {

// One particle type: its mass model and mass density [M/L^3] (a weight density already divided
// by |g|).
struct Material {
  std::string name;
  MassModel mass_model = MassModel::disk;
  double density = 0;    // [M/L^3]
  double thickness = 1;  // [L] (disk mass model)
  [[nodiscard]] double mass(double radius) const noexcept;
  [[nodiscard]] double inertia(double radius) const noexcept;  // about the centre [M L^2]
};

// The laws one side of the contacts runs (its normal law always runs; one normal law serves every
// side of a scene, scene.cpp checks it).
struct SideLaws {
  NormalLawKind normal = NormalLawKind::walton_braun;
  bool sliding = false;  // Coulomb-capped tangential spring: friction > 0
  bool rolling = false;  // rolling-resistance spring: K^m > 0 (and, at walls and punch,
                         // rolling_at_walls)
  bool operator==(const SideLaws&) const = default;
};
// Each side's laws from its own parameters: a side never loses a mechanism because another lacks
// it. Walls share one law set; the punch has its own.
struct SceneLaws {
  SideLaws pairs, walls, punch;
  bool has_punch = false;
};
[[nodiscard]] inline SideLaws side_laws(const ContactLaw& l, bool rolling_allowed) {
  return {l.normal_law, l.friction > 0, rolling_allowed && l.k_rolling > 0};
}

// One side's law sets by particle type, and the laws each runs: per pair of types (types x types,
// row-major, symmetric) for particle pairs, per type at the walls or the punch. Empty: the side's
// one law set for every type.
struct TypeTable {
  std::vector<ContactLaw> law;
  std::vector<SideLaws> runs;
  [[nodiscard]] bool empty() const noexcept { return law.empty(); }
};

// The contact laws of one phase (the deposition or the punch run): each side's law set, the laws
// each side runs (with type tables: every law some entry runs), and the phase's time step.
struct PhaseLaws {
  ContactLaw pairs, walls, punch;
  SceneLaws sides;
  double dt = 0;  // [T]
  std::size_t types = 1;
  TypeTable pair_types, wall_types, punch_types;  // [[contact.type_*]] over pairs, walls, punch
};
// Which of a TypeLaw's law sets a phase takes: none (the laws given, for every type), the run's or
// the deposition's.
enum class TypeLawsOf { none, run, deposition };
[[nodiscard]] PhaseLaws phase_laws(const Scene& s, const ContactLaw& pairs, const ContactLaw& walls,
                                   const ContactLaw& punch, bool has_punch, double dt,
                                   TypeLawsOf of = TypeLawsOf::none);

struct SceneModel {
  std::vector<Material> materials;  // index = particle type
  PhaseLaws run;                    // the punch run: [contact.*], run.dt
  PhaseLaws deposition;  // settling [particles.generate]: [deposition]'s laws where it sets them,
                         // no punch (its walls' law stands in for it), the deposition's dt
};
[[nodiscard]] SceneModel resolve_model(const Scene& s);

// The punch run's laws of a scene (its model's run.sides).
[[nodiscard]] SceneLaws scene_laws(const Scene& s);

// Mass and inertia of every particle from its radius and its type's material (an empty
// p.type: every particle is type 0).
void set_masses(Particles& p, const std::vector<Material>& materials);

// The types of generated particles in generation order (= their ids): type 0, the pattern
// repeated, or the mix's exact counts shuffled from the seed.
[[nodiscard]] std::vector<std::uint32_t> generated_types(const GeneratedParticles& g);

// "normal + sliding + rolling", per side: what the run prints.
[[nodiscard]] std::string describe(const SideLaws& l);
[[nodiscard]] std::string describe(const SceneLaws& l);

}  // namespace vdem
