// vdem tests — the smallest valid scene that runs: two disks of the paper's material resting on a
// floor, at the paper's dt. Shared by the tests that drive the real `vdem` command.
#pragma once

#include <string>
#include <string_view>

namespace vdem::test {

// `duration` is the run.duration value as written; `output` the body of the [output] table.
inline std::string two_disk_scene(std::string_view duration, std::string_view output) {
  std::string s = R"(name = "tiny"
[particles]
density = 0.2476
[[particles.list]]
position = [0.5, 0.05]
radius = 0.05
[[particles.list]]
position = [0.7, 0.05]
radius = 0.05
[domain]
box = [0.0, 0.0, 2.0, 2.0]
[[walls]]
point = [0.0, 0.0]
normal = [0.0, 1.0]
[contact.particle_particle]
k_normal = 3000.0
unload_ratio = 10.0
k_tangential = 3000.0
friction = 0.1
[run]
dt = 1.843e-5
duration = )";
  s += duration;
  s += "\ngravity = [0.0, -386.4]\n[output]\n";
  s += output;
  return s;
}

}  // namespace vdem::test
