// vdem — 2D vector conventions shared by every kernel.
// Counter-clockwise positive; torques and angular velocities are scalar z-components.
#pragma once

#include <Eigen/Core>

namespace vdem {

using Vec2 = Eigen::Vector2d;

// z-component of a x b.
[[nodiscard]] inline double cross(const Vec2& a, const Vec2& b) noexcept {
  return a.x() * b.y() - a.y() * b.x();
}

// omega x r for a scalar (z) angular velocity: omega * (-r.y, r.x).
[[nodiscard]] inline Vec2 cross(double omega, const Vec2& r) noexcept {
  return {-omega * r.y(), omega * r.x()};
}

// Unit tangent of a unit normal: rotate by +90 degrees, t = (-n.y, n.x).
[[nodiscard]] inline Vec2 perp(const Vec2& n) noexcept {
  return {-n.y(), n.x()};
}

}  // namespace vdem
