// vdem — the header of a run's results: its parameters (the resolved scene: materials and each
// side's laws), geometry and the time-independent particle data, written before the first step.
#include "kernels/version.hpp"
#include "run_parts.hpp"

namespace vdem {
namespace {

void write_law(h5::File& f, const std::string& obj, const std::string& pre, const ContactLaw& l) {
  f.attribute(obj, pre + "k_normal", l.k_normal);
  if (l.normal_law == NormalLawKind::linear_dashpot) {
    f.attribute(obj, pre + "normal_law", std::string("linear_dashpot"));
    f.attribute(obj, pre + "restitution", l.restitution);
  } else {
    f.attribute(obj, pre + "unload_ratio", l.unload_ratio);
  }
  f.attribute(obj, pre + "k_tangential", l.k_tangential);
  f.attribute(obj, pre + "friction", l.friction);
  f.attribute(obj, pre + "k_rolling", l.k_rolling);
  f.attribute(obj, pre + "rolling_friction", l.rolling_friction);
  f.attribute(obj, pre + "rolling_lever_scale", l.rolling_lever_scale);
  f.attribute(obj, pre + "rolling_lever_fixed", l.rolling_lever_fixed);
}

// A side's law sets by type, one array per key (pairs: types x types, row-major), beside the
// side's own law set; nothing for a side without [[contact.type_*]] entries.
void write_table(h5::File& f, const std::string& obj, const std::string& pre, const TypeTable& t) {
  if (t.empty()) return;
  auto column = [&](const std::string& key, double ContactLaw::*field) {
    std::vector<double> v;
    for (const ContactLaw& l : t.law) v.push_back(l.*field);
    f.attribute(obj, pre + key, v);
  };
  column("k_normal", &ContactLaw::k_normal);
  if (t.law.front().normal_law == NormalLawKind::linear_dashpot)
    column("restitution", &ContactLaw::restitution);
  else
    column("unload_ratio", &ContactLaw::unload_ratio);
  column("k_tangential", &ContactLaw::k_tangential);
  column("friction", &ContactLaw::friction);
  column("k_rolling", &ContactLaw::k_rolling);
  column("rolling_friction", &ContactLaw::rolling_friction);
  column("rolling_lever_scale", &ContactLaw::rolling_lever_scale);
  column("rolling_lever_fixed", &ContactLaw::rolling_lever_fixed);
}

}  // namespace

void run_detail::write_run_header(h5::File& file, const Scene& s, const SceneModel& m,
                                  const Particles& p, const std::optional<PunchBody>& punch,
                                  const std::string& packing, double skin) {
  const std::size_t n = p.size();
  file.attribute("/parameters", "scene_text", s.text);
  file.attribute("/parameters", "scene_file", s.file);
  file.attribute("/parameters", "name", s.name);
  file.attribute("/parameters", "packing", packing);
  file.attribute("/parameters", "dt", s.dt);
  file.attribute("/parameters", "duration", s.duration);
  file.attribute("/parameters", "integrator", std::string(to_string(s.integrator)));
  file.attribute("/parameters", "particles", std::int64_t(n));
  // The first type's material as the single-type results always had it; every type's below.
  const auto model_name = [](const Material& mat) {
    return std::string(mat.mass_model == MassModel::disk ? "disk" : "sphere");
  };
  file.attribute("/parameters", "density_mass", m.materials.front().density);
  file.attribute("/parameters", "mass_model", model_name(m.materials.front()));
  {
    std::vector<std::string> names, models;
    std::vector<double> density, thickness;
    for (const Material& mat : m.materials) {
      names.push_back(mat.name), models.push_back(model_name(mat));
      density.push_back(mat.density), thickness.push_back(mat.thickness);
    }
    file.attribute("/parameters", "species_names", names);
    file.attribute("/parameters", "species_mass_model", models);
    file.attribute("/parameters", "species_density_mass", density);
    file.attribute("/parameters", "species_thickness", thickness);
  }
  file.attribute("/parameters", "gravity_y", s.gravity[1]);
  file.attribute("/parameters", "skin", skin);
  write_law(file, "/parameters", "pp_", m.run.pairs);
  write_law(file, "/parameters", "pw_", m.run.walls);
  write_law(file, "/parameters", "punch_", m.run.punch);
  write_table(file, "/parameters", "pp_types_", m.run.pair_types);
  write_table(file, "/parameters", "pw_types_", m.run.wall_types);
  write_table(file, "/parameters", "punch_types_", m.run.punch_types);
  file.attribute("/parameters", "vdem_version", std::string(version()));
  h5::Geometry geo;
  geo.box_left = s.domain[0];
  geo.box_bottom = s.domain[1];
  geo.box_width = s.domain[2] - s.domain[0];
  if (punch) {
    geo.punch_width = punch->width;
    geo.punch_height = punch->height;
    geo.punch_center_x = punch->centre_x;
    geo.punch_bottom_y0 = punch->bottom0;
    file.attribute("/parameters", "punch_velocity_y", punch->velocity.y());
  }
  file.geometry(geo);
  file.attribute("/geometry", "box_height", s.domain[3] - s.domain[1]);
  {
    std::vector<double> point, normal;
    for (const Wall& w : s.walls) {
      point.insert(point.end(), {w.point[0], w.point[1]});
      normal.insert(normal.end(), {w.normal[0], w.normal[1]});
    }
    file.write("/geometry/wall_point", point, {s.walls.size(), 2}, "in");
    file.write("/geometry/wall_normal", normal, {s.walls.size(), 2}, "1");
  }
  file.write("/particles/disks/radius", p.radius, {n}, "in");
  file.write("/particles/disks/mass", p.mass, {n}, "lbf s+2 in-1");
  // H5MD's species: each disk's type, an index into /parameters/species_names.
  {
    std::vector<std::int64_t> species(n, 0);
    for (std::size_t k = 0; k < n && k < p.type.size(); ++k) species[k] = p.type[k];
    file.write("/particles/disks/species", species, {n}, "1");
  }
  // H5MD's box: the domain, two non-periodic directions.
  file.attribute("/particles/disks/box", "dimension", std::int64_t(2));
  file.attribute("/particles/disks/box", "boundary", std::vector<std::string>{"none", "none"});
  const std::vector<double> edges{s.domain[2] - s.domain[0], s.domain[3] - s.domain[1]},
      offset{s.domain[0], s.domain[1]};
  file.write("/particles/disks/box/edges", edges, {2}, "in");
  file.write("/particles/disks/box/offset", offset, {2}, "in");
}

}  // namespace vdem
