// vdem — the deposition: [particles.generate] disks placed in rows and settled under gravity
// with local damping, written as a packing file keyed by everything that shapes the bed.
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>

#include "error.hpp"
#include "h5io.hpp"
#include "kernels/version.hpp"
#include "run_parts.hpp"

namespace vdem {

using namespace run_detail;

namespace {

namespace fs = std::filesystem;

// Uniform double in [0, 1) from 53 random bits: the same on every platform, unlike
// std::uniform_real_distribution.
double unit(std::mt19937_64& g) {
  return double(g() >> 11) * 0x1.0p-53;
}

// Rows filled left to right with each disk's own diameter plus a small gap, rows one largest
// diameter apart: a dense start, so the drop is short and impacts stay gentle (a loose lattice
// would drop the top of a 7503-disk column from 8 in, at up to 80 in/s).
Particles generate_particles(const GeneratedParticles& gp, const std::string& file) {
  const double gap = 0.02 * gp.radius_max;
  const double pitch = 2 * gp.radius_max + gap;
  std::mt19937_64 rng(gp.seed);
  const std::vector<std::uint32_t> types = generated_types(gp);
  Particles p;
  p.resize(gp.count);
  double x = gp.region[0], y = gp.region[1] + 0.5 * pitch;
  for (std::size_t k = 0; k < gp.count; ++k) {
    const double r = gp.radius_min + (gp.radius_max - gp.radius_min) * unit(rng);
    if (x + 2 * r + gap > gp.region[2]) {
      x = gp.region[0];
      y += pitch;
    }
    if (y + 0.5 * pitch > gp.region[3]) {
      std::ostringstream os;
      os << file << ": particles.generate.region [" << gp.region[0] << ", " << gp.region[1] << ", "
         << gp.region[2] << ", " << gp.region[3] << "] holds only " << k
         << " of count = " << gp.count << " disks in rows: expected a taller region";
      throw Error(os.str());
    }
    p.radius[k] = r;
    p.x[k] = x + gap + r;
    p.y[k] = y + 0.25 * gap * (2 * unit(rng) - 1);
    p.id[k] = std::uint32_t(k);
    p.type[k] = types[k];
    x += 2 * r + gap;
  }
  return p;
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Kinematic state of the settled bed: largest speed of any point of any disk.
double max_point_speed(const Particles& p) {
  double m = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    m = std::max(m, std::hypot(p.vx[k], p.vy[k]) + std::abs(p.omega[k]) * p.radius[k]);
  return m;
}

template <class PM, class WM, class Stepper>
std::string deposit_with(const Scene& s, const SceneModel& m, const RunOptions& o, Particles p,
                         const std::string& path) {
  const double dt = m.deposition.dt;
  auto cfg = make_config<PM, WM>(s, m.deposition, mean_radius(p));
  cfg.local_damping = s.deposition.local_damping;
  Simulation<PM, WM> sim(std::move(p), make_walls(s), std::nullopt, cfg);
  Stepper stepper;
  stepper.initialize(sim, 0.0);
  const auto check =
      std::max<std::size_t>(1, std::size_t(std::llround(s.deposition.check_every / dt)));
  const auto max_steps = std::size_t(std::ceil(s.deposition.max_time / dt));
  const auto start = Clock::now();
  auto last = start;
  std::size_t step = 0;
  bool settled = false;
  double speed = 0;
  while (step < max_steps) {
    const std::size_t until = std::min(max_steps, (step / check + 1) * check);
    advance_steps(stepper, sim, step, dt, until - step, [](std::size_t) noexcept {});
    step = until;
    if (stop_signal.load())
      throw Error("deposition interrupted by signal " + std::to_string(stop_signal.load()) +
                  ": no packing written");
    if (step % check == 0) {
      speed = max_point_speed(sim.particles());
      if (speed < s.deposition.speed_tolerance) {
        settled = true;
        break;
      }
      const auto now = Clock::now();
      if (o.progress && now - last > std::chrono::seconds(1)) {
        last = now;
        const double el = std::chrono::duration<double>(now - start).count();
        o.progress("deposition", double(step) * dt, speed, step, max_steps, double(step) / el);
      }
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const Particles& q = sim.particles();
  const EnergyLedger e = sim.ledger();
  h5::Packing pk;
  pk.x = q.x;
  pk.y = q.y;
  pk.radius = q.radius;
  pk.id.assign(q.id.begin(), q.id.end());
  pk.vx = q.vx;
  pk.vy = q.vy;
  pk.omega = q.omega;
  pk.contacts = sim.export_history();
  pk.attributes["deposition_key"] = deposition_key(s, m);
  pk.attributes["seed"] = std::int64_t(s.generate ? s.generate->seed : 0);
  pk.attributes["settled"] = std::int64_t(settled);
  pk.attributes["settle_criterion"] =
      std::string("max over disks of |v| + |omega| R < speed_tolerance");
  pk.attributes["speed_tolerance"] = s.deposition.speed_tolerance;
  pk.attributes["final_max_speed"] = speed;
  pk.attributes["final_kinetic_energy"] = e.kinetic;
  pk.attributes["simulated_time"] = double(step) * dt;
  pk.attributes["steps"] = std::int64_t(step);
  pk.attributes["wall_time_s"] = wall;
  pk.attributes["local_damping"] = s.deposition.local_damping;
  pk.attributes["vdem_version"] = std::string(version());
  h5::write_packing(path, pk, true);
  if (o.verbosity > 0)
    std::fprintf(
        stderr,
        "deposition: %s after %.3f s simulated (%zu steps, %.1f s wall): max speed %.3g in/s "
        "(tolerance %.3g), kinetic energy %.3g; packing %s\n",
        settled ? "settled" : "NOT settled (max_time reached)", double(step) * dt, step, wall,
        speed, s.deposition.speed_tolerance, e.kinetic, path.c_str());
  return path;
}

}  // namespace

std::string deposition_key(const Scene& s, const SceneModel& m) {
  std::ostringstream os;
  os.precision(17);
  // Only what the deposition's models read: a law without rolling resistance (K^m = 0, or a wall
  // law when rolling at walls is off) ignores its rolling parameters.
  const auto law = [&](const ContactLaw& l, bool rolling) {
    const double k_rolling = rolling ? l.k_rolling : 0.0;
    if (l.normal_law == NormalLawKind::linear_dashpot)  // absent for Walton–Braun: keys unchanged
      os << "linear_dashpot " << l.restitution << ';';
    os << l.k_normal << ' ' << l.unload_ratio << ' ' << l.k_tangential << ' ' << l.friction << ' '
       << k_rolling << ';';
    if (k_rolling > 0)
      os << l.rolling_friction << ' ' << l.rolling_lever_scale << ' ' << l.rolling_lever_fixed
         << ';';
  };
  os << "packing-v2;";  // v2: packings carry their contact history
  if (s.generate) {
    const auto& g = *s.generate;
    os << g.count << ' ' << g.radius_min << ' ' << g.radius_max << ' ' << g.seed << ' '
       << g.region[0] << ' ' << g.region[1] << ' ' << g.region[2] << ' ' << g.region[3] << ';';
  }
  // The first material as the key always had it; more types (or a type assignment) follow.
  const auto material = [&](const Material& mat) {
    os << int(mat.mass_model) << ' ' << mat.density << ' ' << mat.thickness << ';';
  };
  material(m.materials.front());
  if (s.generate && (m.materials.size() > 1 || !s.generate->type_pattern.empty() ||
                     !s.generate->type_mix.empty())) {
    os << "types;";
    for (std::size_t k = 1; k < m.materials.size(); ++k) material(m.materials[k]);
    for (const std::uint32_t t : s.generate->type_pattern) os << t << ' ';
    os << ';';
    for (const double w : s.generate->type_mix) os << w << ' ';
    os << ';';
  }
  for (double d : s.domain) os << d << ' ';
  for (const Wall& w : s.walls)
    os << w.point[0] << ' ' << w.point[1] << ' ' << w.normal[0] << ' ' << w.normal[1] << ';';
  os << s.gravity[0] << ' ' << s.gravity[1] << ';' << int(s.integrator) << ' ' << s.skin << ';';
  const auto& d = s.deposition;
  os << d.local_damping << ' ' << d.dt << ' ' << (d.dt > 0 ? d.dt : s.dt) << ' ' << d.max_time
     << ' ' << d.speed_tolerance << ' ' << d.check_every << ';';
  law(m.deposition.pairs, true);
  law(m.deposition.walls, s.rolling_at_walls);
  // Law sets by type, when the scene has them (a scene without keeps its key).
  const auto table = [&](const char* name, const TypeTable& t, bool rolling) {
    if (t.empty()) return;
    os << name << ';';
    for (const ContactLaw& l : t.law) law(l, rolling);
  };
  table("type_pairs", m.deposition.pair_types, true);
  table("type_walls", m.deposition.wall_types, s.rolling_at_walls);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a(os.str())));
  return buf;
}

std::string deposit(const Scene& s, const SceneModel& m, const RunOptions& o,
                    const std::string& path) {
  if (!s.generate) throw Error(s.file + ": deposition needs [particles.generate]");
  const std::string key = deposition_key(s, m);
  if (fs::exists(path)) {
    try {
      const h5::Reader r = h5::Reader::open(path);
      if (r.has_attribute("/parameters", "deposition_key") &&
          r.attribute_string("/parameters", "deposition_key") == key) {
        if (o.verbosity > 0)
          std::fprintf(stderr, "deposition: reusing %s (same deposition key %s)\n", path.c_str(),
                       key.c_str());
        return path;
      }
    } catch (const Error& e) {
      std::fprintf(stderr, "deposition: %s is unusable (%s); depositing again\n", path.c_str(),
                   e.what());
    }
  }
  Particles p = generate_particles(*s.generate, s.file);
  set_masses(p, m.materials);
  check_initial(p, s, s.file + " (generated particles)", true);
  // The deposition's own laws and dt get the run's dt check.
  if (o.verbosity > 0) std::fputs("deposition: ", stderr);
  check_dt(s, p, m.deposition, o,
           s.deposition.dt > 0 ? "deposition.dt" : "run.dt (the deposition's dt)");
  set_threads(s, o);
  if (o.verbosity > 0)
    std::fprintf(stderr, "deposition %s\n", describe(m.deposition.sides).c_str());
  try {
    return dispatch(s.integrator, m.deposition.sides, [&](auto pm, auto wm, auto st) {
      return deposit_with<decltype(pm), decltype(wm), decltype(st)>(s, m, o, std::move(p), path);
    });
  } catch (const Error& e) {
    if (std::string_view(e.what()).starts_with("deposition")) throw;
    throw Error(std::string("deposition (") + s.file + "): " + e.what());
  }
}

std::string deposit(const Scene& s, const RunOptions& o, const std::string& path) {
  return deposit(s, resolve_model(s), o, path);
}

std::string deposition_key(const Scene& s) {
  return deposition_key(s, resolve_model(s));
}

}  // namespace vdem
