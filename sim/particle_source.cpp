// vdem — the particles a scene starts from: its list, a packing file, a results frame, or its
// generated disks deposited; types, masses and the checks of the initial state.
#include <filesystem>
#include <sstream>

#include "checkpoint.hpp"
#include "error.hpp"
#include "h5io.hpp"
#include "run_parts.hpp"

namespace vdem {

using namespace run_detail;

namespace {

namespace fs = std::filesystem;

Particles from_packing(const std::string& path, long frame = -1) {
  // A file from outside: read through in a child first (h5::probe_read).
  const h5::Packing pk = h5::guarded_read(path, [&] {
    return frame >= 0 ? packing_from_results(path, frame) : h5::read_packing(path);
  });
  Particles p;
  p.resize(pk.x.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.x[k] = pk.x[k];
    p.y[k] = pk.y[k];
    p.radius[k] = pk.radius[k];
    p.id[k] = std::uint32_t(pk.id[k]);
    if (!pk.vx.empty()) p.vx[k] = pk.vx[k], p.vy[k] = pk.vy[k];
    if (!pk.omega.empty()) p.omega[k] = pk.omega[k];
  }
  return p;
}

}  // namespace

void run_detail::check_initial(const Particles& p, const Scene& s, const std::string& source,
                               bool check_overlaps) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!(p.radius[k] > 0)) {
      std::ostringstream os;
      os << source << ": particle " << k << " has radius " << p.radius[k] << ": expected > 0";
      throw Error(os.str());
    }
    if (!(p.x[k] >= s.domain[0] && p.x[k] <= s.domain[2] && p.y[k] >= s.domain[1] &&
          p.y[k] <= s.domain[3])) {
      std::ostringstream os;
      os << source << ": particle " << k << " at (" << p.x[k] << ", " << p.y[k]
         << ") is outside domain.box [" << s.domain[0] << ", " << s.domain[1] << ", " << s.domain[2]
         << ", " << s.domain[3] << "]";
      throw Error(os.str());
    }
  }
  // A wall overlap: for placed particles beyond run.max_initial_overlap (1 % of the radius by
  // default: an input mistake), for a packing beyond max_overlap_fraction (the runaway guard
  // would stop the first step).
  const double wall_limit = check_overlaps ? s.max_initial_overlap : s.max_overlap_fraction;
  for (std::size_t k = 0; k < p.size(); ++k)
    for (std::size_t w = 0; w < s.walls.size(); ++w) {
      const Wall& wall = s.walls[w];
      const double gap =
          (p.x[k] - wall.point[0]) * wall.normal[0] + (p.y[k] - wall.point[1]) * wall.normal[1];
      const double ov = p.radius[k] - gap;
      if (ov > wall_limit * p.radius[k]) {
        std::ostringstream os;
        os << source << ": particle " << k << " overlaps walls[" << w << "] by " << ov << " ("
           << ov / p.radius[k] << " of its radius " << p.radius[k]
           << ") initially: expected at most " << wall_limit
           << (check_overlaps ? " (run.max_initial_overlap)" : " (run.max_overlap_fraction)");
        throw Error(os.str());
      }
    }
  // Initial overlaps beyond run.max_initial_overlap (1 % of the smaller radius by default) are
  // almost always an input mistake.
  if (check_overlaps && p.size() > 1) {
    double rmax = 0;
    for (double r : p.radius) rmax = std::max(rmax, r);
    VerletNeighbors nb(1e-3 * rmax);
    (void)nb.build(p.x, p.y, p.radius, Box{s.domain[0], s.domain[1], s.domain[2], s.domain[3]});
    for (const PairIndex q : nb.pairs()) {
      const double d = std::hypot(p.x[q.i] - p.x[q.j], p.y[q.i] - p.y[q.j]);
      const double ov = p.radius[q.i] + p.radius[q.j] - d;
      const double rmin = std::min(p.radius[q.i], p.radius[q.j]);
      if (ov > s.max_initial_overlap * rmin) {
        std::ostringstream os;
        os << source << ": particles " << q.i << " and " << q.j << " overlap by " << ov << " ("
           << ov / rmin << " of the smaller radius) initially: expected at most "
           << "run.max_initial_overlap = " << s.max_initial_overlap
           << " of the smaller radius (raise it to start from a squeezed state, or give a settled "
              "bed as particles.packing = \"file.h5\" in place of the list)";
        throw Error(os.str());
      }
    }
  }
}

Particles scene_particles(const Scene& s, const SceneModel& m, const RunOptions& o,
                          std::string* packing_used) {
  Particles p;
  std::string source = s.file;
  if (!o.packing.empty() && !s.particles.empty())
    throw Error(s.file + ": --packing " + o.packing + " would replace the scene's " +
                std::to_string(s.particles.size()) +
                " particles of [[particles.list]]: expected a scene with [particles.generate] or "
                "particles.packing, or no --packing");
  if (!o.packing.empty() || !s.packing.empty()) {
    const std::string path = !o.packing.empty() ? o.packing : s.packing;
    if (o.frame >= 0 && o.packing.empty())
      throw Error("--frame " + std::to_string(o.frame) +
                  " needs --packing RESULTS.h5 (the results file whose snapshot to start from)");
    p = from_packing(path, o.packing.empty() ? -1 : o.frame);
    source = path;
    if (packing_used) *packing_used = path;
  } else if (o.frame >= 0) {
    throw Error("--frame " + std::to_string(o.frame) +
                " needs --packing RESULTS.h5 (the results file whose snapshot to start from)");
  } else if (s.generate) {
    const std::string folder = o.output_folder.empty() ? s.output.folder : o.output_folder;
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) throw Error("output folder '" + folder + "' cannot be created: " + ec.message());
    const std::string path =
        (fs::path(folder) / ("packing-" + deposition_key(s, m) + ".h5")).string();
    deposit(s, m, o, path);
    p = from_packing(path);
    source = path;
    if (packing_used) *packing_used = path;
  } else {
    p.resize(s.particles.size());
    for (std::size_t k = 0; k < s.particles.size(); ++k) {
      const ExplicitParticle& e = s.particles[k];
      p.x[k] = e.position[0], p.y[k] = e.position[1];
      p.vx[k] = e.velocity[0], p.vy[k] = e.velocity[1];
      p.omega[k] = e.omega;
      p.radius[k] = e.radius;
      p.id[k] = std::uint32_t(k);
      p.type[k] = e.type;
    }
  }
  if (s.generate && m.materials.size() > 1) {
    // A packing of generated disks: each disk's type from its id (the generation order).
    const std::vector<std::uint32_t> types = generated_types(*s.generate);
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (p.id[k] >= types.size())
        throw Error(source + ": particle id " + std::to_string(p.id[k]) +
                    " is not one of the scene's " + std::to_string(types.size()) +
                    " generated disks: expected the packing of this scene's "
                    "[particles.generate] (its types are assigned by id)");
      p.type[k] = types[p.id[k]];
    }
  }
  set_masses(p, m.materials);
  // A settled packing carries self-weight overlaps by design; only user-placed particles are
  // checked for overlaps.
  check_initial(p, s, source, source == s.file);
  return p;
}

Particles scene_particles(const Scene& s, const RunOptions& o, std::string* packing_used) {
  return scene_particles(s, resolve_model(s), o, packing_used);
}

void set_masses(Particles& p, const Scene& s) {
  set_masses(p, resolve_model(s).materials);
}

ContactHistory packing_history(const std::string& path, long frame) {
  if (path.empty()) return {};
  return (frame >= 0 ? packing_from_results(path, frame) : h5::read_packing(path)).contacts;
}

}  // namespace vdem
