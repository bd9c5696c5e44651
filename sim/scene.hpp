// vdem — a scene: everything a run needs, read from a TOML file (docs/scene_format.md) and
// validated once. Kernels never see this type; the runner maps it to kernel Params.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vdem {

enum class MassModel { disk, sphere };       // docs/physics.md; the paper scenes use sphere
enum class DensityMeaning { mass, weight };  // docs/physics.md; default mass density
enum class IntegratorKind { symplectic_euler, velocity_verlet, gear };

// A particle type (a material): its density and mass model. A scene without [[particles.types]]
// has one type, "default", made of the [particles] keys; every type inherits what it leaves out
// from them.
struct ParticleType {
  std::string name;
  MassModel mass_model = MassModel::disk;
  double density = 0;    // [M/L^3] (or [F/L^3] when the scene's density_meaning = weight)
  double thickness = 1;  // [L] disk thickness for the disk mass model
};
inline constexpr std::size_t max_particle_types = 64;

struct ExplicitParticle {
  std::array<double, 2> position{};  // [L]
  double radius = 0;                 // [L]
  std::array<double, 2> velocity{};  // [L/T]
  double omega = 0;                  // [1/T]
  std::uint32_t type = 0;            // index into the scene's types
};

// Particles generated into a region: radii uniform in [radius_min, radius_max], placed on a
// jittered loose lattice filling `region` from the bottom, reproducible from `seed`.
struct GeneratedParticles {
  std::uint32_t count = 0;
  double radius_min = 0, radius_max = 0;  // [L]
  std::uint64_t seed = 1;
  std::array<double, 4> region{};  // [L] xmin, ymin, xmax, ymax
  // Types, by generation order (= id): a pattern repeated over the disks, or a mix (a weight per
  // type: exact counts by largest remainder, shuffled from `seed`). Both empty: all type 0.
  std::vector<std::uint32_t> type_pattern;
  std::vector<double> type_mix;
};

// An upper bound on the disks the deposition's generator can place in the region's rows (every
// disk at radius_min), known before anything is allocated for them.
[[nodiscard]] double region_capacity(const GeneratedParticles& g);

// The most steps a run or a deposition may take (duration / dt): far beyond any run of this
// project (the paper's cases take about 1e5), and well inside the range of a step counter.
inline constexpr double max_steps = 1e10;

// One contact law set (docs/physics.md). k_rolling = 0 means no rolling law.
// The normal law: Walton–Braun hysteresis (the paper's) or the linear spring–dashpot.
enum class NormalLawKind { walton_braun, linear_dashpot };
struct ContactLaw {
  NormalLawKind normal_law = NormalLawKind::walton_braun;
  double k_normal = 0;             // K^n [F/L]
  double unload_ratio = 1;         // E_r [-] (walton_braun)
  double restitution = 1;          // e [-] in (0, 1] (linear_dashpot)
  double k_tangential = 0;         // K^s [F/L]
  double friction = 0;             // tan(phi) [-]
  double k_rolling = 0;            // K^m [F/rad]
  double rolling_friction = 0;     // tan(phi_m) [-]
  double rolling_lever_scale = 1;  // L = scale R* + fixed
  double rolling_lever_fixed = 0;  // [L]
};

// A law set for particles of given types ([[contact.type_pair]], [[contact.type_wall]],
// [[contact.type_punch]]): the keys it gives override the side's law set, the rest inherited.
struct TypeLaw {
  std::array<std::uint32_t, 2> types{};  // a <= b of a type pair; at a wall or the punch: types[0]
  ContactLaw law;                        // over the run's law set of the side
  ContactLaw deposition;                 // the same keys over the deposition's
};

struct Wall {  // a half-plane: material beyond the line, `normal` points into the domain
  std::array<double, 2> point{};   // [L]
  std::array<double, 2> normal{};  // [-] unit
};

struct Punch {          // a rigid rectangle with prescribed velocity
  double width = 0;     // [L]
  double height = 0;    // [L]
  double centre_x = 0;  // [L]
  std::optional<double>
      bottom;  // [L] initial bottom face; unset = touching the highest particle under it
  std::array<double, 2> velocity{};  // [L/T]
};

struct Deposition {
  double local_damping = 0.7;     // Cundall local damping coefficient during deposition [-]
  double dt = 0;                  // [T] 0 = the run's dt
  double max_time = 2.0;          // [T] give up (and say so) after this much simulated time
  double speed_tolerance = 1e-3;  // [L/T] settled when every |v| and |omega| R is below this
  double check_every = 0.005;     // [T]
  // Contact laws of the deposition; unset = the scene's. The paper's cases share one packing, so
  // scenes/base.toml fixes these rather than inheriting each case's K^m.
  std::optional<ContactLaw> particle_particle, particle_wall;
};

struct Output {
  std::string folder = "results";
  double observe_every = 1e-3;                // [T] load, indentation, energy ledger
  std::vector<double> snapshot_indentations;  // [L] snapshots at these punch travels
  double snapshot_every = 0;                  // [T] and/or periodically (0 = off)
  bool contacts = true;                       // contact forces in snapshots
  bool energy_ledger = true;  // dissipation and stored energy by mechanism, and the balance
  bool overwrite = false;
};

struct Scene {
  std::string name;
  std::string file;  // where it was read from
  std::string text;  // the resolved TOML (base merged), stored with the results
  // particles: exactly one source
  std::vector<ExplicitParticle> particles;
  std::optional<GeneratedParticles> generate;
  std::string packing;  // HDF5 packing file (a settled bed), relative to the scene file
  // The [particles] material keys: the one type of a scene without [[particles.types]], and what
  // every listed type inherits.
  MassModel mass_model = MassModel::disk;
  DensityMeaning density_meaning = DensityMeaning::mass;
  double density = 0;    // [M/L^3] (or weight density [F/L^3] when density_meaning = weight)
  double thickness = 1;  // [L] disk thickness for the disk mass model
  std::vector<ParticleType> types;  // [[particles.types]]; empty: one type from the keys above
  // geometry
  std::array<double, 4> domain{};  // [L] xmin, ymin, xmax, ymax: a particle leaving it is an error
  std::vector<Wall> walls;
  std::optional<Punch> punch;
  // physics
  std::array<double, 2> gravity{0, 0};  // [L/T^2]
  ContactLaw particle_particle;
  ContactLaw particle_wall;
  ContactLaw particle_punch;
  bool rolling_at_walls = false;  // docs/physics.md; default off
  // Law sets per pair of types and per type at the walls and the punch; unset: the side's.
  std::vector<TypeLaw> type_pairs, type_walls, type_punch;
  // time
  IntegratorKind integrator = IntegratorKind::velocity_verlet;
  double dt = 0;                   // [T]
  double duration = 0;             // [T]
  double dt_safety = 0.3;          // refuse dt > dt_safety * dt_crit(dense packing) ...
  bool allow_unstable_dt = false;  // ... unless told
  double skin = 0;                 // [L] Verlet skin; 0 = 0.4 * mean radius
  double max_overlap_fraction =
      0.5;  // runaway: an overlap beyond this fraction of R* stops the run
  double max_initial_overlap = 0.01;  // explicit particles: overlap / smaller radius allowed
  int threads = 0;                    // 0 = all cores
  Deposition deposition;
  Output output;
  double checkpoint_every = 0;  // [T] 0 = off
};

// Read, merge with its `base` (if any), and validate. Throws vdem::Error naming the file, the key,
// the value and what was expected.
[[nodiscard]] Scene load_scene(const std::string& path);
[[nodiscard]] Scene parse_scene(const std::string& toml_text, const std::string& file_label);

// The scene's types: [[particles.types]], or the one type "default" of the [particles] keys.
[[nodiscard]] std::vector<ParticleType> particle_types(const Scene& s);
[[nodiscard]] const char* to_string(IntegratorKind k);

}  // namespace vdem
