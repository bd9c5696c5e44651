// vdem — running a scene: particles from a list, a packing or a deposition; the punch run with
// its observations, snapshots and energy ledger; the HDF5 results.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "build.hpp"
#include "contact/critical_dt.hpp"
#include "model.hpp"
#include "particles.hpp"
#include "scene.hpp"
#include "simulation.hpp"

namespace vdem {

struct RunOptions {
  std::string output_folder;  // overrides scene.output.folder when not empty
  int threads = -1;           // -1: the scene's setting
  bool overwrite = false;     // replace finished results
  bool allow_unstable_dt = false;
  std::string packing;  // use this packing file instead of the scene's particle source
  long frame = -1;      // >= 0: `packing` is a results file, start from its snapshot `frame`
  bool resume = false;  // continue from <folder>/<name>.checkpoint.h5 and <name>.h5.part
  // Extend the finished <folder>/<name>.h5 from its final state (its /restart group) to the
  // duration (bitwise equal to one run of that duration); the scene must be the same.
  bool extend = false;
  double duration = 0;              // > 0: run.duration for this run instead of the scene's [T]
  std::string author;               // /h5md/author of the results (empty: h5::default_author())
  std::size_t stop_after_step = 0;  // stop as if interrupted after this step (0 = never; tests)
  int verbosity = 1;  // 0: errors only (no reports, no progress); 1: reports; 2: also the plan
  // Called about once a second: label, simulated time, indentation, steps done, steps total,
  // steps per second.
  std::function<void(const std::string&, double, double, std::size_t, std::size_t, double)>
      progress;
};

struct RunSummary {
  std::string results;         // the HDF5 file written
  std::size_t steps = 0;       // steps of the run, from t = 0
  std::size_t first_step = 0;  // where this process started (a resumed run: its checkpoint)
  double wall_time_s = 0;
  double steps_per_s = 0;
  bool energy_ledger = true;   // the ledger by mechanism was kept (output.energy_ledger)
  double energy_residual = 0;  // final balance residual [F L] (0 without the ledger)
  double energy_scale = 0;     // |work of the punch| + |dissipated|, to judge the residual
  double max_load = 0;         // [F]
  std::size_t particles = 0;
};

struct StabilityReport {
  CriticalDt pair, pair_dense, wall;  // smallest pair, dense packing (6 contacts), disk-wall
  CriticalDt punch;                   // disk-punch (when the scene has a punch)
  SceneLaws laws;                     // which laws run on which side: the modes the table lists
  double contacts_per_particle = 6;
  // The types each row was taken from: the pair of types (a <= b) with the smallest dense limit,
  // and the type with the smallest limit at the walls and at the punch.
  std::array<std::uint32_t, 2> pair_types{};
  std::uint32_t wall_type = 0, punch_type = 0;
  [[nodiscard]] double limit() const noexcept { return pair_dense.min(); }
};

// Each function taking a Scene and its SceneModel (resolve_model) reads the materials and laws
// from the model; the Scene-only forms resolve it themselves.

// Particles of a scene (list, packing file, or generated and deposited), with their types and
// masses from their materials. `packing_used` reports the packing file used or written, if any.
[[nodiscard]] Particles scene_particles(const Scene& s, const SceneModel& m, const RunOptions& o,
                                        std::string* packing_used = nullptr);
[[nodiscard]] Particles scene_particles(const Scene& s, const RunOptions& o,
                                        std::string* packing_used = nullptr);
// Mass and inertia of every particle from its radius and its type's material.
void set_masses(Particles& p, const Scene& s);
// The critical time steps of particles p under one phase's laws: the smallest disk of each type,
// each pair of types with its own law set (the pair with the smallest dense limit is reported)
// and each type at the walls and the punch with its own (the smallest reported); the Scene form:
// the run's laws.
[[nodiscard]] StabilityReport stability_report(const Particles& p, const PhaseLaws& laws);
[[nodiscard]] StabilityReport stability_report(const Scene& s, const Particles& p);
[[nodiscard]] std::string format_stability(const StabilityReport& r, double dt, double safety);

// Deposit the scene's generated particles under gravity until settled; write the packing to
// `packing_path` (reused when it exists with the same deposition key). Returns the path.
std::string deposit(const Scene& s, const SceneModel& m, const RunOptions& o,
                    const std::string& packing_path);
std::string deposit(const Scene& s, const RunOptions& o, const std::string& packing_path);
[[nodiscard]] std::string deposition_key(const Scene& s, const SceneModel& m);
[[nodiscard]] std::string deposition_key(const Scene& s);

RunSummary run_scene(const Scene& s, const RunOptions& o);

// A RunOptions::progress that prints one line to stderr: label, time, indentation (or, for the
// deposition, the largest disk speed), steps, steps per second and time left.
void print_progress(const std::string& label, double t, double indentation, std::size_t step,
                    std::size_t total, double sps);

// The contact history saved with a packing (empty for a packing without one or an empty path).
// With frame >= 0, the path is a results file and the history that of its final state when
// the frame is that state (else none).
[[nodiscard]] ContactHistory packing_history(const std::string& path, long frame = -1);

// Set by SIGINT/SIGTERM: the time loop stops at the next step, keeps what it recorded and says so.
extern std::atomic<int> stop_signal;
void install_stop_handlers();

}  // namespace vdem
