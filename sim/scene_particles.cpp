// vdem — reading [particles]: materials ([particles] keys and [[particles.types]]) and the one
// particle source ([particles.generate], [[particles.list]] or a packing file).
#include <algorithm>
#include <filesystem>
#include <sstream>

#include "scene_parts.hpp"

namespace vdem::scene_toml {
namespace {

namespace fs = std::filesystem;

MassModel read_mass_model(Table& t, MassModel fallback) {
  return t.string("mass_model", fallback == MassModel::disk ? "disk" : "sphere",
                  {"disk", "sphere"}) == "disk"
             ? MassModel::disk
             : MassModel::sphere;
}

// [[particles.types]]: each a name and what it changes of the [particles] keys.
void read_types(Table& p, Scene& s, bool density_given) {
  const toml::array* list = p.array_of_tables("types");
  if (!list) return;
  if (list->empty() || list->size() > max_particle_types)
    p.fail("types", p.node("types"),
           "1 to " + std::to_string(max_particle_types) + " [[particles.types]] entries");
  std::size_t k = 0;
  for (const auto& e : *list) {
    Table t(*e.as_table(), "particles.types[" + std::to_string(k++) + "]", p.file());
    ParticleType ty;
    ty.name = t.string("name", std::nullopt);
    const bool plain = !ty.name.empty() && ty.name.size() <= 64 &&
                       std::all_of(ty.name.begin(), ty.name.end(), [](char c) {
                         return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
                       });
    if (!plain) t.fail("name", t.node("name"), "1 to 64 letters, digits, '_' or '-'");
    for (const ParticleType& before : s.types)
      if (before.name == ty.name)
        t.fail("name", t.node("name"), "a name no other [[particles.types]] entry has");
    ty.mass_model = read_mass_model(t, s.mass_model);
    if (density_given || t.has("density"))
      ty.density = t.positive("density", density_given ? std::optional(s.density) : std::nullopt);
    else
      t.fail("density", nullptr,
             "a finite number > 0 (or particles.density, which every type "
             "inherits)");
    ty.thickness = t.positive("thickness", s.thickness);
    t.finish();
    s.types.push_back(ty);
  }
}

std::vector<std::string> type_names(const Scene& s) {
  std::vector<std::string> names;
  for (const ParticleType& t : particle_types(s)) names.push_back(t.name);
  return names;
}

std::uint32_t type_index(const std::vector<std::string>& names, const std::string& name) {
  return std::uint32_t(std::find(names.begin(), names.end(), name) - names.begin());
}

// [particles.generate] types = [...] (a pattern) or mix = {name = weight, ...}.
void read_generated_types(Table& g, GeneratedParticles& gp, const std::vector<std::string>& names) {
  if (g.has("types") && g.has("mix"))
    g.fail("mix", g.node("mix"), "either types = [...] (a pattern) or mix = {...}, not both");
  if (const toml::node* n = g.node("types")) {
    const toml::array* a = n->as_array();
    std::string expected = "a non-empty array of type names (of";
    for (const auto& name : names) expected += " \"" + name + "\"";
    expected += ")";
    if (!a || a->empty()) g.fail("types", n, expected);
    for (const auto& e : *a) {
      const auto name = e.value_exact<std::string>();
      if (!name || type_index(names, *name) == names.size()) g.fail("types", n, expected);
      gp.type_pattern.push_back(type_index(names, *name));
    }
  }
  if (auto m = g.sub("mix")) {
    gp.type_mix.assign(names.size(), 0.0);
    for (const auto& [key, v] : m->table()) {
      const std::string name(key.str());
      if (type_index(names, name) == names.size()) {
        std::string expected = "a type name (one of";
        for (const auto& t : names) expected += " \"" + t + "\"";
        m->fail(name, &v, expected + ")");
      }
      gp.type_mix[type_index(names, name)] = m->positive(name);
    }
    if (m->table().empty()) g.fail("mix", g.node("mix"), "at least one name = weight (> 0)");
    m->finish();
  }
}

GeneratedParticles read_generate(Table& g, const std::vector<std::string>& names) {
  GeneratedParticles gp;
  {
    // 1e8 is far beyond any 2D run here; it also keeps ids in uint32. One message for every
    // wrong value: a missing count, a float (1e8 is one in TOML), 0 or a negative count.
    const char* expected = "an integer between 1 and 100000000 (no decimal point or exponent)";
    const toml::node* n = g.node("count");
    const std::optional<std::int64_t> count = n ? n->value_exact<std::int64_t>() : std::nullopt;
    if (!count || *count < 1 || *count > 100'000'000) g.fail("count", n, expected);
    gp.count = std::uint32_t(*count);
  }
  gp.radius_min = g.positive("radius_min");
  gp.radius_max = g.positive("radius_max");
  if (gp.radius_max < gp.radius_min)
    g.fail("radius_max", g.node("radius_max"),
           "radius_max >= radius_min = " + std::to_string(gp.radius_min));
  gp.seed = std::uint64_t(g.integer("seed", 1, 0));
  gp.region = g.vec<4>("region", std::nullopt);
  if (!(gp.region[2] > gp.region[0] && gp.region[3] > gp.region[1]))
    g.fail("region", g.node("region"), "[xmin, ymin, xmax, ymax] with xmax > xmin and ymax > ymin");
  // Before anything is allocated for them: the disks must fit the region's rows even at
  // radius_min (generate_particles fills the rows and checks the exact number).
  if (const double most = region_capacity(gp); double(gp.count) > most) {
    std::ostringstream os;
    os << "at most " << most
       << " disks: the region holds no more rows of disks of radius >= " << gp.radius_min
       << " (expected a smaller count or a larger region)";
    g.fail("count", g.node("count"), os.str());
  }
  read_generated_types(g, gp, names);
  g.finish();
  return gp;
}

}  // namespace

void read_particles(Table& p, Scene& s) {
  s.mass_model = read_mass_model(p, MassModel::disk);
  s.density_meaning = p.string("density_meaning", "mass", {"mass", "weight"}) == "mass"
                          ? DensityMeaning::mass
                          : DensityMeaning::weight;
  // With [[particles.types]], particles.density is only what the types inherit.
  const bool density_given = !p.has("types") || p.has("density");
  if (density_given) s.density = p.positive("density");
  s.thickness = p.positive("thickness", 1.0);
  read_types(p, s, density_given);
  const std::vector<std::string> names = type_names(s);
  int sources = 0;
  if (auto g = p.sub("generate")) {
    ++sources;
    s.generate = read_generate(*g, names);
  }
  if (const toml::array* list = p.array_of_tables("list")) {
    ++sources;
    if (list->empty()) p.fail("list", p.node("list"), "at least one [[particles.list]] entry");
    std::size_t k = 0;
    for (const auto& e : *list) {
      Table t(*e.as_table(), "particles.list[" + std::to_string(k++) + "]", p.file());
      ExplicitParticle ep;
      ep.position = t.vec<2>("position", std::nullopt);
      ep.radius = t.positive("radius");
      ep.velocity = t.vec<2>("velocity", std::array<double, 2>{0, 0});
      ep.omega = t.number("omega", 0.0, "a finite number");
      ep.type = type_index(names, t.string("type", names.front(), names));
      t.finish();
      s.particles.push_back(ep);
    }
  }
  if (p.has("packing")) {
    ++sources;
    s.packing = p.string("packing", std::nullopt);
    if (!fs::path(s.packing).is_absolute())
      s.packing = (fs::path(p.file()).parent_path() / s.packing).string();
  }
  if (sources != 1)
    throw Error(p.where_table() +
                ": [particles] needs exactly one of [particles.generate], "
                "[[particles.list]] or packing = \"file.h5\" (found " +
                std::to_string(sources) + ")");
  // A packing file stores no types: its disks are all of the one type.
  if (!s.packing.empty() && names.size() > 1)
    p.fail("types", p.node("types"),
           "one type with particles.packing (a packing file carries no types; its disks are all "
           "of one type)");
  p.finish();
}

}  // namespace vdem::scene_toml
