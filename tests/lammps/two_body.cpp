// vdem's own run of a small disk system for the LAMMPS plugin comparison (tests/lammps): disks,
// half-plane walls and gravity, with vdem's contact laws (contact/model.hpp, read from the
// plugin's keywords by lammps/contact_law.hpp), geometry
// (kernels/geometry.hpp), moment update and velocity Verlet integrator
// (integrators/velocity_verlet.hpp): the same scheme as LAMMPS's fix nve/sphere.
//
// Reads a case file (one item per line, `#` comments):
//   law <law keywords as for pair_coeff vdem>     disk-disk law
//   wall_law <law keywords>                       disk-wall law
//   plane px py nx ny                             a half-plane wall (normal into the domain)
//   disk x y vx vy omega radius mass              one disk (I = m R^2 / 2)
//   gravity gx gy
//   dt h
//   steps n
// Writes, after the start and after every step, one line per disk:
//   step id x y vx vy omega fx fy torque       (%.17g)
// which is what the LAMMPS deck of the same case dumps.
#include <array>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "integrators/velocity_verlet.hpp"
#include "kernels/geometry.hpp"
#include "kernels/moment_update.hpp"
#include "lammps/contact_law.hpp"

namespace {

using namespace vdem;

using lammps::Law;

// A `law` or `wall_law` line's keywords, read as pair_coeff vdem reads them
// (lammps/contact_law.hpp).
Law parse_law(std::istringstream& in, const std::string& where) {
  std::map<std::string, double> numbers;
  std::string normal_law, key, value;
  while (in >> key) {
    if (!(in >> value)) throw std::runtime_error(where + ": keyword " + key + " has no value");
    if (key == "normal_law") {
      normal_law = value;
      continue;
    }
    std::size_t used = 0;
    numbers[key] = std::stod(value, &used);
    if (used != value.size()) throw std::runtime_error(where + ": " + key + " " + value);
  }
  Law law;
  if (const std::string m = lammps::assemble_law(normal_law, numbers, law); !m.empty())
    throw std::runtime_error(where + ": " + m);
  return law;
}

// The disks as a MechanicalSystem: blocks x, y, theta.
class System {
 public:
  std::vector<double> x, y, th, vx, vy, w, r, m, inv_m, inv_i, fx, fy, tq;
  std::vector<HalfPlane> planes;
  Law pair_law, wall_law;
  Vec2 gravity = Vec2::Zero();
  double dt = 0;

  void finish() {
    const std::size_t n = x.size();
    th.assign(n, 0.0);
    fx.assign(n, 0.0);
    fy.assign(n, 0.0);
    tq.assign(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      inv_m.push_back(1 / m[k]);
      inv_i.push_back(1 / (0.5 * m[k] * r[k] * r[k]));
    }
    pair_hist_.assign(n * n, {});
    pair_next_ = pair_hist_;
    wall_hist_.assign(n * planes.size(), {});
    wall_next_ = wall_hist_;
    blocks_ = {DofBlock{x.data(), vx.data(), inv_m.data(), fx.data(), n},
               DofBlock{y.data(), vy.data(), inv_m.data(), fy.data(), n},
               DofBlock{th.data(), w.data(), inv_i.data(), tq.data(), n}};
  }
  [[nodiscard]] std::span<const DofBlock> dof_blocks() const { return blocks_; }

  void compute_forces(double /*t*/) {
    const std::size_t n = x.size();
    for (std::size_t k = 0; k < n; ++k) {
      fx[k] = m[k] * gravity.x();
      fy[k] = m[k] * gravity.y();
      tq[k] = 0;
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        auto& next = pair_next_[i * n + j];
        const GeometryResult g = disk_disk(disk(i), disk(j));
        if (!g.in_contact()) {
          next = {};
          continue;
        }
        const PairLoad load = evaluate(pair_law, pair_hist_[i * n + j], next, g.k);
        const PairBodyLoads b = moment_update(load, g.k.r_i, g.k.r_j);
        add(i, b.i);
        add(j, b.j);
      }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t p = 0; p < planes.size(); ++p) {
        auto& next = wall_next_[i * planes.size() + p];
        const GeometryResult g = disk_half_plane(disk(i), planes[p]);
        if (!g.in_contact()) {
          next = {};
          continue;
        }
        const PairLoad load = evaluate(wall_law, wall_hist_[i * planes.size() + p], next, g.k);
        add(i, moment_update(load, g.k.r_i, g.k.r_j).i);
      }
  }
  void commit() {
    pair_hist_ = pair_next_;
    wall_hist_ = wall_next_;
  }

 private:
  using History = std::array<double, lammps::history_size>;  // D, f_s, m_c as LAMMPS keeps them
  std::vector<History> pair_hist_, pair_next_, wall_hist_, wall_next_;
  std::array<DofBlock, 3> blocks_{};
  [[nodiscard]] Disk disk(std::size_t k) const {
    return {{x[k], y[k]}, {vx[k], vy[k]}, w[k], r[k], m[k]};
  }
  void add(std::size_t k, const BodyLoad& l) {
    fx[k] += l.force.x();
    fy[k] += l.force.y();
    tq[k] += l.torque;
  }
  PairLoad evaluate(const Law& law, const History& h, History& next,
                    const ContactKinematics& k) const {
    next = h;
    return lammps::evaluate(law, next.data(), k, dt, true);
  }
};

void print(const System& s, long step) {
  for (std::size_t k = 0; k < s.x.size(); ++k)
    std::printf("%ld %zu %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", step, k + 1, s.x[k],
                s.y[k], s.vx[k], s.vy[k], s.w[k], s.fx[k], s.fy[k], s.tq[k]);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: lammps_two_body CASE_FILE\n";
    return 2;
  }
  try {
    std::ifstream in(argv[1]);
    if (!in) throw std::runtime_error(std::string(argv[1]) + ": cannot open");
    System s;
    long steps = 0;
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      if (auto c = line.find('#'); c != std::string::npos) line.resize(c);
      std::istringstream ls(line);
      std::string what;
      if (!(ls >> what)) continue;
      const std::string where = std::string(argv[1]) + ":" + std::to_string(lineno);
      if (what == "law") {
        s.pair_law = parse_law(ls, where);
      } else if (what == "wall_law") {
        s.wall_law = parse_law(ls, where);
      } else if (what == "plane") {
        HalfPlane p;
        double px, py, nx, ny;
        if (!(ls >> px >> py >> nx >> ny)) throw std::runtime_error(where + ": plane px py nx ny");
        p.point = {px, py};
        p.normal = Vec2(nx, ny).normalized();
        s.planes.push_back(p);
      } else if (what == "disk") {
        double v[7];
        for (double& d : v)
          if (!(ls >> d)) throw std::runtime_error(where + ": disk x y vx vy omega radius mass");
        s.x.push_back(v[0]);
        s.y.push_back(v[1]);
        s.vx.push_back(v[2]);
        s.vy.push_back(v[3]);
        s.w.push_back(v[4]);
        s.r.push_back(v[5]);
        s.m.push_back(v[6]);
      } else if (what == "gravity") {
        double gx, gy;
        if (!(ls >> gx >> gy)) throw std::runtime_error(where + ": gravity gx gy");
        s.gravity = {gx, gy};
      } else if (what == "dt") {
        if (!(ls >> s.dt)) throw std::runtime_error(where + ": dt h");
      } else if (what == "steps") {
        if (!(ls >> steps)) throw std::runtime_error(where + ": steps n");
      } else {
        throw std::runtime_error(where + ": unknown item " + what);
      }
    }
    s.finish();
    VelocityVerlet vv;
    vv.initialize(s, 0.0);
    print(s, 0);
    for (long k = 0; k < steps; ++k) {
      vv.step(s, double(k) * s.dt, s.dt);
      print(s, k + 1);
    }
  } catch (const std::exception& e) {
    std::cerr << "lammps_two_body: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
