#include <gtest/gtest.h>

#include "kernels/geometry.hpp"

namespace vdem {
namespace {

TEST(DiskDisk, HeadOnOverlapNormalAndLevers) {
  const Disk i{{1.5, 0.0}, {0, 0}, 0, 1.0, 2.0};
  const Disk j{{0.0, 0.0}, {0, 0}, 0, 1.0, 2.0};
  const auto g = disk_disk(i, j);
  ASSERT_TRUE(g.in_contact());
  EXPECT_DOUBLE_EQ(g.k.overlap, 0.5);
  EXPECT_DOUBLE_EQ(g.k.n.x(), 1.0);
  EXPECT_DOUBLE_EQ(g.k.t.y(), 1.0);
  EXPECT_DOUBLE_EQ(g.k.r_eff, 0.5);
  EXPECT_DOUBLE_EQ(g.k.m_eff, 1.0);
  // Levers meet at one point: r_i - r_j = x_j - x_i.
  EXPECT_DOUBLE_EQ((g.k.r_i - g.k.r_j - (j.x - i.x)).norm(), 0.0);
}

TEST(DiskDisk, CoincidentCentresAreAnErrorNotNaN) {
  const Disk i{{0.3, 0.3}, {0, 0}, 0, 1.0, 1.0};
  const auto g = disk_disk(i, i);
  EXPECT_EQ(g.status, GeometryStatus::coincident_centres);
  EXPECT_TRUE(g.is_error());
}

TEST(DiskDisk, ZeroRadiusIsAnError) {
  const Disk i{{0, 0}, {0, 0}, 0, 0.0, 1.0};
  const Disk j{{0.1, 0}, {0, 0}, 0, 1.0, 1.0};
  EXPECT_EQ(disk_disk(i, j).status, GeometryStatus::nonpositive_radius);
}

}  // namespace
}  // namespace vdem
