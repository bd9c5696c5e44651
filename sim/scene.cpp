#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "error.hpp"
#include "scene_parts.hpp"
#include "toml_table.hpp"

namespace vdem {
namespace {

namespace fs = std::filesystem;
using scene_toml::read_particles;
using scene_toml::Table;

// One normal law for every contact of a scene (one compiled model per normal law).
void same_normal_law(const Table& contact, const ContactLaw& pp, const ContactLaw& other,
                     const std::string& key) {
  if (pp.normal_law == other.normal_law) return;
  throw Error(
      contact.where_table() + ": " + contact.key_name(key) +
      ".normal_law differs from contact.particle_particle.normal_law: expected one normal law "
      "for every contact of a scene");
}

ContactLaw read_law(Table t, const ContactLaw* defaults) {
  ContactLaw c;
  auto num_or = [&](const std::string& k, double ContactLaw::*field, bool positive) {
    std::optional<double> fb;
    if (defaults) fb = defaults->*field;
    c.*field = positive ? t.positive(k, fb) : t.non_negative(k, fb);
  };
  const std::string normal_law =
      t.string("normal_law",
               defaults && defaults->normal_law == NormalLawKind::linear_dashpot ? "linear_dashpot"
                                                                                 : "walton_braun",
               {"walton_braun", "linear_dashpot"});
  c.normal_law =
      normal_law == "linear_dashpot" ? NormalLawKind::linear_dashpot : NormalLawKind::walton_braun;
  num_or("k_normal", &ContactLaw::k_normal, true);
  // Each normal law's own parameter; the other law's is refused, not silently ignored.
  const bool dashpot = c.normal_law == NormalLawKind::linear_dashpot;
  if (const char* other = dashpot ? "unload_ratio" : "restitution"; t.has(other))
    t.fail(other, t.node(other),
           std::string("no ") + other + " with normal_law = \"" + normal_law + "\" (" +
               (dashpot ? "use restitution" : "it belongs to normal_law = \"linear_dashpot\"") +
               ")");
  if (dashpot)
    c.restitution = t.number("restitution",
                             defaults ? std::optional(defaults->restitution) : std::optional(1.0),
                             "a number in (0, 1] (e)", [](double x) { return x > 0 && x <= 1; });
  else
    c.unload_ratio = t.number("unload_ratio",
                              defaults ? std::optional(defaults->unload_ratio) : std::optional(1.0),
                              "a finite number >= 1 (E_r)", [](double x) { return x >= 1; });
  num_or("friction", &ContactLaw::friction, false);
  // K^s only matters with friction: a frictionless law may leave it out (or inherit any value).
  if (c.friction > 0 || t.has("k_tangential")) {
    std::optional<double> fb;
    if (defaults && defaults->k_tangential > 0) fb = defaults->k_tangential;
    if (c.friction > 0) {
      c.k_tangential = t.number("k_tangential", fb, "a finite number > 0 (friction > 0 needs it)",
                                [](double x) { return x > 0; });
    } else {
      c.k_tangential = t.non_negative("k_tangential");
    }
  } else if (defaults) {
    c.k_tangential = defaults->k_tangential;
  }
  c.k_rolling = t.non_negative("k_rolling", defaults ? defaults->k_rolling : 0.0);
  c.rolling_friction =
      t.non_negative("rolling_friction", defaults ? defaults->rolling_friction : 0.0);
  // rolling_lever = "effective_radius" (L = R*, default) or a length (L fixed, e.g. 1 in).
  if (const toml::node* n = t.node("rolling_lever")) {
    if (auto s = n->value_exact<std::string>(); s && *s == "effective_radius") {
      c.rolling_lever_scale = 1;
      c.rolling_lever_fixed = 0;
    } else if (auto d = n->value<double>(); d && *d > 0 && std::isfinite(*d)) {
      c.rolling_lever_scale = 0;
      c.rolling_lever_fixed = *d;
    } else {
      t.fail("rolling_lever", n, "\"effective_radius\" or a length > 0");
    }
  } else if (defaults) {
    c.rolling_lever_scale = defaults->rolling_lever_scale;
    c.rolling_lever_fixed = defaults->rolling_lever_fixed;
  }
  t.finish();
  return c;
}

// The entries of one [[contact.type_*]] array: `pair` (types = [a, b]) or one type (type = a),
// each read over the side's run law and its deposition law. Every type must be a scene type, and
// no pair or type may come twice ([a, b] and [b, a] are one pair).
std::vector<TypeLaw> read_type_laws(const toml::array* list, const std::string& key, bool pair,
                                    const Scene& s, const ContactLaw& run_base,
                                    const ContactLaw& deposition_base) {
  std::vector<TypeLaw> out;
  if (!list) return out;
  std::vector<std::string> names;
  for (const ParticleType& t : particle_types(s)) names.push_back(t.name);
  std::string one_of = "(one of";
  for (const auto& n : names) one_of += " \"" + n + "\"";
  one_of += ")";
  auto index = [&](const std::string& n) {
    return std::uint32_t(std::find(names.begin(), names.end(), n) - names.begin());
  };
  std::size_t k = 0;
  for (const auto& e : *list) {
    const std::string prefix = "contact." + key + "[" + std::to_string(k++) + "]";
    Table t(*e.as_table(), prefix, s.file);
    TypeLaw tl;
    const char* tkey = pair ? "types" : "type";
    const toml::node* n = t.node(tkey);
    const std::string expected =
        pair ? "an array of two type names " + one_of : "a type name " + one_of;
    if (!n) t.fail(tkey, nullptr, expected);
    if (pair) {
      const toml::array* a = n->as_array();
      if (!a || a->size() != 2) t.fail(tkey, n, expected);
      for (std::size_t i = 0; i < 2; ++i) {
        const auto name = a->get(i)->value_exact<std::string>();
        if (!name || index(*name) == names.size()) t.fail(tkey, n, expected);
        tl.types[i] = index(*name);
      }
      if (tl.types[0] > tl.types[1]) std::swap(tl.types[0], tl.types[1]);
    } else {
      const auto name = n->value_exact<std::string>();
      if (!name || index(*name) == names.size()) t.fail(tkey, n, expected);
      tl.types = {index(*name), index(*name)};
    }
    for (std::size_t before = 0; before < out.size(); ++before)
      if (out[before].types == tl.types)
        t.fail(tkey, n,
               std::string(pair ? "a type pair" : "a type") + " no other [[contact." + key +
                   "]] entry gives (contact." + key + "[" + std::to_string(before) + "] gives it" +
                   (pair ? "; [a, b] and [b, a] are one pair)" : ")"));
    // One normal law per scene: an entry may not change it.
    if (const toml::node* nl = t.has("normal_law") ? t.table().get("normal_law") : nullptr)
      if (auto v = nl->value_exact<std::string>();
          v && *v != (run_base.normal_law == NormalLawKind::linear_dashpot ? "linear_dashpot"
                                                                           : "walton_braun"))
        t.fail("normal_law", nl,
               std::string("the normal law of contact.particle_particle (\"") +
                   (run_base.normal_law == NormalLawKind::linear_dashpot ? "linear_dashpot"
                                                                         : "walton_braun") +
                   "\"): one normal law for every contact of a scene");
    tl.law = read_law(t, &run_base);
    tl.deposition = read_law(t, &deposition_base);
    out.push_back(tl);
  }
  return out;
}

}  // namespace

const char* to_string(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::symplectic_euler: return "symplectic_euler";
    case IntegratorKind::velocity_verlet: return "velocity_verlet";
    case IntegratorKind::gear: return "gear";
  }
  return "unknown";
}

double region_capacity(const GeneratedParticles& g) {
  // As generate_particles lays them: rows `pitch` apart, each disk taking 2 r + gap of its row
  // (the first disk of a row always placed).
  const double gap = 0.02 * g.radius_max;
  const double pitch = 2 * g.radius_max + gap;
  const double rows = std::floor((g.region[3] - g.region[1]) / pitch + 1e-9);
  const double per_row =
      std::max(1.0, std::floor((g.region[2] - g.region[0]) / (2 * g.radius_min + gap) + 1e-9));
  return rows * per_row;
}

std::vector<ParticleType> particle_types(const Scene& s) {
  if (!s.types.empty()) return s.types;
  return {ParticleType{"default", s.mass_model, s.density, s.thickness}};
}

namespace {
Scene scene_from_table(const toml::table& root, const std::string& file_label) {
  Scene s;
  s.file = file_label;
  {
    std::ostringstream os;
    os << root;
    s.text = os.str();
  }
  Table top(root, "", file_label);
  s.name = top.string("name", fs::path(file_label).stem().string());
  // The name is the results file's name inside the output folder: nothing that leaves the
  // folder, hides the file or cannot be a file name.
  {
    const bool plain =
        !s.name.empty() && s.name.size() <= 200 && s.name[0] != '.' &&
        std::none_of(s.name.begin(), s.name.end(), [](char c) {
          return c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
        });
    if (!plain)
      top.fail("name", top.node("name") ? top.node("name") : nullptr,
               "a plain file name of 1 to 200 characters, without '/', '\\' or control "
               "characters, not starting with '.'");
  }
  top.node("base");  // already resolved by load_scene

  {
    auto p = top.sub("particles");
    if (!p) top.fail("particles", nullptr, "a [particles] table");
    read_particles(*p, s);
  }

  // [domain], [[walls]], [punch]
  {
    auto d = top.sub("domain");
    if (!d) top.fail("domain", nullptr, "a [domain] table with box = [xmin, ymin, xmax, ymax]");
    s.domain = d->vec<4>("box", std::nullopt);
    if (!(s.domain[2] > s.domain[0] && s.domain[3] > s.domain[1]))
      d->fail("box", d->node("box"), "[xmin, ymin, xmax, ymax] with xmax > xmin and ymax > ymin");
    d->finish();
  }
  if (const toml::array* walls = top.array_of_tables("walls")) {
    std::size_t k = 0;
    for (const auto& e : *walls) {
      Table t(*e.as_table(), "walls[" + std::to_string(k++) + "]", file_label);
      Wall w;
      w.point = t.vec<2>("point", std::nullopt);
      w.normal = t.vec<2>("normal", std::nullopt);
      const double len = std::hypot(w.normal[0], w.normal[1]);
      if (!(len > 0)) t.fail("normal", t.node("normal"), "a non-zero vector");
      w.normal = {w.normal[0] / len, w.normal[1] / len};
      t.finish();
      s.walls.push_back(w);
    }
  }
  if (auto p = top.sub("punch")) {
    Punch pu;
    pu.width = p->positive("width");
    pu.height = p->positive("height", 1.0);
    pu.centre_x = p->number("centre_x", 0.5 * (s.domain[0] + s.domain[2]), "a finite number");
    if (p->has("bottom")) pu.bottom = p->number("bottom", std::nullopt, "a finite number");
    pu.velocity = p->vec<2>("velocity", std::nullopt);
    const double box_w = s.domain[2] - s.domain[0];
    if (pu.width >= box_w)
      p->fail("width", p->node("width"),
              "a punch narrower than the box (width " + std::to_string(box_w) + ")");
    if (pu.centre_x - pu.width / 2 < s.domain[0] || pu.centre_x + pu.width / 2 > s.domain[2])
      p->fail("centre_x", p->node("centre_x"), "a punch that lies inside the box horizontally");
    p->finish();
    s.punch = pu;
  }

  // [contact.*]; the type entries are read once the deposition's laws (their other base) are.
  const toml::array *type_pair_list = nullptr, *type_wall_list = nullptr,
                    *type_punch_list = nullptr;
  {
    auto c = top.sub("contact");
    if (!c) top.fail("contact", nullptr, "a [contact.particle_particle] table");
    auto pp = c->sub("particle_particle");
    if (!pp) c->fail("particle_particle", nullptr, "a [contact.particle_particle] table");
    s.particle_particle = read_law(*pp, nullptr);
    ContactLaw wall_default = s.particle_particle;
    s.rolling_at_walls = c->boolean("rolling_at_walls", false);
    s.particle_wall =
        c->has("particle_wall") ? read_law(*c->sub("particle_wall"), &wall_default) : wall_default;
    s.particle_punch = c->has("particle_punch")
                           ? read_law(*c->sub("particle_punch"), &s.particle_wall)
                           : s.particle_wall;
    same_normal_law(*c, s.particle_particle, s.particle_wall, "particle_wall");
    same_normal_law(*c, s.particle_particle, s.particle_punch, "particle_punch");
    type_pair_list = c->array_of_tables("type_pair");
    type_wall_list = c->array_of_tables("type_wall");
    type_punch_list = c->array_of_tables("type_punch");
    if (type_punch_list && !type_punch_list->empty() && !s.punch)
      c->fail("type_punch", c->node("type_punch"),
              "a [punch] for [[contact.type_punch]] to act on");
    c->finish();
  }

  // [run]
  {
    auto r = top.sub("run");
    if (!r) top.fail("run", nullptr, "a [run] table with dt and duration");
    const std::string integ =
        r->string("integrator", "velocity_verlet", {"symplectic_euler", "velocity_verlet", "gear"});
    s.integrator = integ == "symplectic_euler" ? IntegratorKind::symplectic_euler
                   : integ == "gear"           ? IntegratorKind::gear
                                               : IntegratorKind::velocity_verlet;
    s.dt = r->positive("dt");
    s.duration = r->non_negative("duration");
    if (!(s.duration / s.dt <= max_steps)) {
      std::ostringstream os;
      os << "a duration of at most " << max_steps << " steps of run.dt = " << s.dt << " s (it is "
         << s.duration / s.dt << " steps): a larger dt or a shorter duration";
      r->fail("duration", r->node("duration"), os.str());
    }
    s.gravity = r->vec<2>("gravity", std::array<double, 2>{0, 0});
    s.dt_safety =
        r->number("dt_safety", 0.3, "a number in (0, 1]", [](double x) { return x > 0 && x <= 1; });
    s.allow_unstable_dt = r->boolean("allow_unstable_dt", false);
    s.skin = r->non_negative("skin", 0.0);
    s.max_overlap_fraction = r->number("max_overlap_fraction", 0.5, "a number in (0, 1]",
                                       [](double x) { return x > 0 && x <= 1; });
    s.max_initial_overlap = r->number("max_initial_overlap", 0.01, "a number in [0, 1)",
                                      [](double x) { return x >= 0 && x < 1; });
    {
      const std::int64_t threads = r->integer("threads", 0, 0);
      if (threads > 4096) r->fail("threads", r->node("threads"), "an integer between 0 and 4096");
      s.threads = int(threads);
    }
    s.checkpoint_every = r->non_negative("checkpoint_every", 0.0);
    r->finish();
  }
  if (s.density_meaning == DensityMeaning::weight && !(std::hypot(s.gravity[0], s.gravity[1]) > 0))
    throw Error(file_label +
                ": particles.density_meaning = \"weight\" needs a non-zero run.gravity");

  if (auto d = top.sub("deposition")) {
    Deposition& dep = s.deposition;
    dep.local_damping = d->number("local_damping", dep.local_damping, "a number in [0, 1)",
                                  [](double x) { return x >= 0 && x < 1; });
    dep.dt = d->non_negative("dt", dep.dt);
    dep.max_time = d->positive("max_time", dep.max_time);
    dep.speed_tolerance = d->positive("speed_tolerance", dep.speed_tolerance);
    dep.check_every = d->positive("check_every", dep.check_every);
    if (auto law = d->sub("particle_particle"))
      dep.particle_particle = read_law(*law, &s.particle_particle);
    if (auto law = d->sub("particle_wall")) dep.particle_wall = read_law(*law, &s.particle_wall);
    const double dep_dt = dep.dt > 0 ? dep.dt : s.dt;
    if (!(dep.max_time / dep_dt <= max_steps)) {
      std::ostringstream os;
      os << d->where_table() << ": deposition.max_time = " << dep.max_time << " s is "
         << dep.max_time / dep_dt << " steps of the deposition's dt = " << dep_dt
         << " s: expected at most " << max_steps << " steps (a larger dt or a shorter max_time)";
      throw Error(os.str());
    }
    if (dep.particle_particle)
      same_normal_law(*d, s.particle_particle, *dep.particle_particle, "particle_particle");
    if (dep.particle_wall)
      same_normal_law(*d, s.particle_particle, *dep.particle_wall, "particle_wall");
    d->finish();
  }
  {
    const ContactLaw& dep_walls = s.deposition.particle_wall.value_or(s.particle_wall);
    s.type_pairs = read_type_laws(type_pair_list, "type_pair", true, s, s.particle_particle,
                                  s.deposition.particle_particle.value_or(s.particle_particle));
    s.type_walls =
        read_type_laws(type_wall_list, "type_wall", false, s, s.particle_wall, dep_walls);
    s.type_punch =
        read_type_laws(type_punch_list, "type_punch", false, s, s.particle_punch, dep_walls);
  }
  if (auto o = top.sub("output")) {
    Output& out = s.output;
    out.folder = o->string("folder", out.folder);
    out.observe_every = o->positive("observe_every", out.observe_every);
    out.snapshot_indentations = o->list("snapshot_indentations");
    out.snapshot_every = o->non_negative("snapshot_every", 0.0);
    out.contacts = o->boolean("contacts", true);
    out.energy_ledger = o->boolean("energy_ledger", true);
    if (!out.energy_ledger && s.integrator != IntegratorKind::velocity_verlet)
      o->fail("energy_ledger", o->node("energy_ledger"),
              std::string("true with run.integrator = \"") + to_string(s.integrator) +
                  "\" (a run without the ledger steps with \"velocity_verlet\" only)");
    out.overwrite = o->boolean("overwrite", false);
    o->finish();
  }
  top.finish();
  return s;
}
}  // namespace

Scene parse_scene(const std::string& text, const std::string& file_label) {
  return scene_from_table(scene_toml::parse_text(text, file_label), file_label);
}

Scene load_scene(const std::string& path) {
  if (!fs::exists(path)) throw Error(path + ": the scene file does not exist");
  // Values keep the source file and line they came from, so errors in a base file name it.
  return scene_from_table(scene_toml::resolve(path), path);
}

}  // namespace vdem
