#include <gtest/gtest.h>

#include <limits>

#include "poiplan/error.hpp"
#include "voxel_grid.hpp"

namespace poiplan::map_common {
namespace {

TEST(VoxelGrid, DimsRoundToWholeVoxels) {
  const VoxelGrid g(Box3(Vec3(-2, -2, 0), Vec3(2, 2, 1.95)), 0.1);
  EXPECT_EQ(g.dims(), Vec3i(40, 40, 20));
  EXPECT_EQ(g.size(), 40u * 40u * 20u);
  EXPECT_NEAR(g.bounds().max().z(), 2.0, 1e-12);
}

TEST(VoxelGrid, IndexCoordCentreRoundTrip) {
  const VoxelGrid g(Box3(Vec3(-1, 0, 2), Vec3(1.3, 0.7, 2.5)), 0.1);
  for (std::uint32_t i = 0; i < g.size(); i += 7) {
    const Vec3i c = g.coord(i);
    EXPECT_EQ(g.index(c), i);
    EXPECT_EQ(g.indexOf(g.centre(c)), i);
    EXPECT_EQ(g.coordOf(g.centre(i) + Vec3::Constant(0.049)), c);
  }
}

TEST(VoxelGrid, OutsideAndNonFiniteHaveNoVoxel) {
  const VoxelGrid g(Box3(Vec3(0, 0, 0), Vec3(1, 1, 1)), 0.1);
  EXPECT_EQ(g.indexOf(Vec3(-1e-9, 0.5, 0.5)), kNoVoxel);
  EXPECT_EQ(g.indexOf(Vec3(0.5, 1.0, 0.5)), kNoVoxel);
  EXPECT_EQ(g.indexOf(Vec3(0.5, 0.5, 1e30)), kNoVoxel);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(g.indexOf(Vec3(nan, 0.5, 0.5)), kNoVoxel);
  EXPECT_EQ(VoxelGrid().indexOf(Vec3::Zero()), kNoVoxel);
}

TEST(VoxelGrid, RefusesEmptyAndHugeBoxes) {
  EXPECT_THROW(VoxelGrid(Box3(Vec3(0, 0, 0), Vec3(1, 0, 1)), 0.1), ConfigError);
  EXPECT_THROW(VoxelGrid(Box3(), 0.1), ConfigError);  // an empty Eigen box has min > max
  try {
    VoxelGrid(Box3(Vec3(0, 0, 0), Vec3(1000, 1000, 100)), 0.1);
    FAIL() << "a 10^10-voxel grid was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("coarser resolution"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace poiplan::map_common
