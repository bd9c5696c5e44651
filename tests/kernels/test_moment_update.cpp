// The moment update: Newton's third law and the torques of a pair's load.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "../contact/random_contact.hpp"
#include "kernels/moment_update.hpp"

namespace vdem {
namespace {

TEST(MomentUpdate, HandValues) {
  // Force (1, 2) on i at lever (0, -1): torque 0*2 - (-1)*1 = 1; plus couple 0.5.
  const auto b = moment_update({{1.0, 2.0}, 0.5}, {0.0, -1.0}, {0.0, 2.0});
  EXPECT_EQ(b.i.force, Vec2(1.0, 2.0));
  EXPECT_EQ(b.j.force, Vec2(-1.0, -2.0));
  EXPECT_DOUBLE_EQ(b.i.torque, 1.5);
  // On j: -cross((0, 2), (1, 2)) - 0.5 = -(0 - 2) - 0.5 = 1.5.
  EXPECT_DOUBLE_EQ(b.j.torque, 1.5);
}

// Any levers that meet at one point (x_i + r_i = x_j + r_j): zero net force and zero net torque
// about any point o, up to rounding of the cross products (1e-13 of |F| times the distances).
RC_GTEST_PROP(MomentUpdateProperty, ConservesMomentumAboutAnyPoint, ()) {
  const Vec2 xi = testing::random_vec(5), xj = testing::random_vec(5), c = testing::random_vec(5);
  const Vec2 o = testing::random_vec(50);
  const PairLoad load{testing::random_vec(100), testing::uniform(-100, 100)};
  const auto b = moment_update(load, c - xi, c - xj);
  RC_ASSERT(b.i.force + b.j.force == Vec2::Zero());
  const double spin = cross(xi - o, b.i.force) + b.i.torque + cross(xj - o, b.j.force) + b.j.torque;
  RC_ASSERT(std::abs(spin) <=
            1e-13 * (load.force.norm() * ((xi - o).norm() + (xj - o).norm() + (c - o).norm()) +
                     std::abs(load.couple)));
}

}  // namespace
}  // namespace vdem
