// An outside DEM code taking vdem's kernels: one head-on contact, checked against Hooke's law.
#include <cmath>
#include <cstdio>
#include <vdem/contact/model.hpp>
#include <vdem/kernels/version.hpp>

int main() {
  using Model = vdem::ContactModel<vdem::HystereticNormal, vdem::CoulombSpring>;
  Model::Params p{{1000.0, 1.0}, {1000.0, 0.5}, {}};
  if (!p.validate().empty()) return 3;
  const vdem::Disk a{{0.0, 0.0}, {0.0, 0.0}, 0.0, 1.0, 1.0};
  const vdem::Disk b{{1.9, 0.0}, {0.0, 0.0}, 0.0, 1.0, 1.0};
  const auto g = vdem::disk_disk(a, b);
  if (!g.in_contact()) return 4;
  const auto r = Model::evaluate(p, {}, g.k, 1e-3);
  const double expected = -1000.0 * 0.1;  // force on a points from b to a: -x
  std::printf("vdem %s consumer: force %.6f (expected %.6f)\n", vdem::version(), r.load.force.x(),
              expected);
  return std::abs(r.load.force.x() - expected) < 1e-9 ? 0 : 1;
}
