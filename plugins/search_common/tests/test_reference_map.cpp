// The test map itself against brute force: the searchers' tests trust it.
#include <gtest/gtest.h>

#include <random>

#include "reference_map.hpp"

namespace poiplan::test {
namespace {

TEST(ReferenceMap, DistancesAndClosestVoxelsMatchBruteForceInsideTheBand) {
  ReferenceMap map({0.1, 0.5, 0.2});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(3, 3, 2)));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointList pts;
  for (int i = 0; i < 60; ++i) pts.emplace_back(3 * u(rng), 3 * u(rng), 2 * u(rng));
  map.insertObstacles(pts);
  map.insertBox(Box3(Vec3(1.0, 1.0, 0.5), Vec3(1.6, 1.4, 1.2)));
  const PointList occ = map.occupiedCentres();
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p(3 * u(rng), 3 * u(rng), 2 * u(rng));
    const Vec3 c = map.voxelCentre(p);
    double best = 1e9;
    for (const auto& o : occ) best = std::min(best, (c - o).norm());
    const auto d = map.distance(p);
    const auto coc = map.closestObstacle(p);
    if (best <= 0.5 - 1e-6) {
      ASSERT_TRUE(d.valid);
      EXPECT_NEAR(d.distance, best, 1e-6);
      ASSERT_TRUE(coc);
      EXPECT_NEAR((c - *coc).norm(), best, 1e-6);
      EXPECT_EQ(map.occupancy(*coc), Occupancy::kOccupied);
      EXPECT_EQ(map.isInflatedOccupied(p), best <= 0.2 + 1e-9);
    } else if (best > 0.5 + 1e-6) {
      EXPECT_FALSE(d.valid);
      EXPECT_FALSE(coc);
      EXPECT_FALSE(map.isInflatedOccupied(p));
    }
  }
  EXPECT_EQ(map.occupancy(Vec3(-1, 0, 0)), Occupancy::kOutOfBounds);
}

}  // namespace
}  // namespace poiplan::test
