// vdem — the moment update: the one place where a contact's load is applied to both bodies.
// Newton's third law lives here and nowhere else: j receives exactly the opposite force, and the
// torques come from the levers to the common contact point, so the pair conserves linear and
// angular momentum about any point whenever r_i - r_j = x_j - x_i (see geometry.hpp).
#pragma once

#include "vec2.hpp"

namespace vdem {

struct PairLoad {
  Vec2 force = Vec2::Zero();  // [F] force on i at the contact point (j receives -force)
  double couple = 0;  // [F L] pure couple on i, e.g. rolling resistance (j receives -couple)
};

struct BodyLoad {
  Vec2 force = Vec2::Zero();  // [F]
  double torque = 0;          // [F L] about the body's centre, ccw positive
};

struct PairBodyLoads {
  BodyLoad i;
  BodyLoad j;
};

[[nodiscard]] inline PairBodyLoads moment_update(const PairLoad& load, const Vec2& r_i,
                                                 const Vec2& r_j) noexcept {
  return {{load.force, cross(r_i, load.force) + load.couple},
          {-load.force, -cross(r_j, load.force) - load.couple}};
}

}  // namespace vdem
