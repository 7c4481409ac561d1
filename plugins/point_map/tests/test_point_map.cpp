// The point map against brute force, through inserts that add and remove obstacles.
#include <gtest/gtest.h>

#include <random>

#include "point_map.hpp"

namespace poiplan::point_map {
namespace {

TEST(PointMap, DistanceIsExactToOccupiedCentresAfterAddsAndRemovals) {
  PointMap m{PointMapConfig{}};
  const Box3 bounds(Vec3(0, 0, 0), Vec3(3, 3, 1));
  m.reset(bounds);
  EXPECT_FALSE(m.distance(Vec3(1, 1, 0.5)).valid);
  m.insertObstacles({Vec3(1.05, 1.05, 0.55), Vec3(2.05, 1.05, 0.55), Vec3(2.55, 2.55, 0.15)});
  // Clear the middle obstacle by rays through it.
  SensorFrame f;
  f.T_W_S.translation() = Vec3(0.05, 1.05, 0.55);
  f.points_W = {Vec3(2.95, 1.05, 0.55)};
  for (int k = 0; k < 4; ++k) m.insertFrame(f);
  ASSERT_EQ(m.occupancy(Vec3(1.05, 1.05, 0.55)), Occupancy::kFree);
  ASSERT_EQ(m.occupancy(Vec3(2.05, 1.05, 0.55)), Occupancy::kFree);
  const PointList occupied = {Vec3(2.55, 2.55, 0.15), Vec3(2.95, 1.05, 0.55)};
  ASSERT_EQ(m.stats().occupied_voxels, occupied.size());
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int q = 0; q < 200; ++q) {
    const Vec3 p(3 * u(rng), 3 * u(rng), u(rng));
    double best = INFINITY;
    Vec3 c = Vec3::Zero();
    for (const Vec3& o : occupied)
      if ((p - o).norm() < best) {
        best = (p - o).norm();
        c = o;
      }
    const DistanceResult r = m.distance(p);
    ASSERT_TRUE(r.valid);
    EXPECT_NEAR(r.distance, best, 1e-9);
    EXPECT_NEAR((r.gradient - (p - c) / best).norm(), 0.0, 1e-9);
    EXPECT_NEAR((*m.closestObstacle(p) - c).norm(), 0.0, 1e-9);
  }
  EXPECT_TRUE(m.isInflatedOccupied(Vec3(2.55, 2.45, 0.15)));
  EXPECT_FALSE(m.isInflatedOccupied(Vec3(2.45, 2.45, 0.15)));  // sqrt(2) voxels away
  EXPECT_FALSE(m.distance(Vec3(-1, 0, 0)).valid);
}

}  // namespace
}  // namespace poiplan::point_map
