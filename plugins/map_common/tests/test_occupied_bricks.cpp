// OccupiedBricks: "closest occupied voxel within r" against brute force over the set voxels.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "occupied_bricks.hpp"

namespace poiplan::map_common {
namespace {

/// Brute force: the closest set voxel centre within r (ties: any of the tied).
std::optional<double> bruteForce(const VoxelGrid& grid, const std::set<std::uint32_t>& set,
                                 const Vec3& p, double r) {
  std::optional<double> best;
  for (std::uint32_t v : set) {
    const double d = (grid.centre(v) - p).norm();
    if (d <= r && (!best || d < *best)) best = d;
  }
  return best;
}

TEST(OccupiedBricks, ClosestWithinMatchesBruteForceOnRandomGrids) {
  std::mt19937 rng(5);
  // Odd extents: bricks at the far edges are partial.
  const VoxelGrid grid(Box3(Vec3(-1.0, 2.0, 0.0), Vec3(2.3, 4.7, 1.9)), 0.1);
  OccupiedBricks bricks;
  bricks.reset(grid);
  std::set<std::uint32_t> truth;
  std::uniform_int_distribution<std::uint32_t> voxel(0, std::uint32_t(grid.size() - 1));
  std::uniform_real_distribution<double> ux(-1.5, 2.8), uy(1.5, 5.2), uz(-0.5, 2.4), ur(0.0, 2.0);
  int found = 0, none = 0;
  for (int round = 0; round < 6; ++round) {
    // Sparse to dense, then thinned again: set and clear both exercised.
    for (int i = 0; i < 150; ++i) {
      const std::uint32_t v = voxel(rng);
      if (round < 3) {
        bricks.set(v);
        truth.insert(v);
      } else {
        bricks.clear(v);
        truth.erase(v);
        if (i % 3 == 0 && !truth.empty()) {  // also clear voxels that are set
          const std::uint32_t w = *truth.begin();
          bricks.clear(w);
          truth.erase(w);
        }
      }
    }
    ASSERT_EQ(bricks.occupiedCount(), truth.size());
    for (int q = 0; q < 300; ++q) {
      const Vec3 p(ux(rng), uy(rng), uz(rng));
      const double r = ur(rng);
      const auto expected = bruteForce(grid, truth, p, r);
      const auto got = bricks.closestWithin(p, r);
      ASSERT_EQ(expected.has_value(), got.has_value()) << p.transpose() << " r " << r;
      if (!got) {
        ++none;
        continue;
      }
      ++found;
      EXPECT_NEAR(got->distance, *expected, 1e-9);
      EXPECT_NEAR((grid.centre(got->voxel) - p).norm(), *expected, 1e-9);
      EXPECT_TRUE(truth.count(got->voxel));
    }
  }
  // Both outcomes occur, so the comparison can fail either way.
  EXPECT_GT(found, 200);
  EXPECT_GT(none, 200);
}

TEST(OccupiedBricks, ClosestWithinMatchesBruteForceOnTheLatticeWhereRowsTie) {
  // Queries on voxel centres, faces and edges (x exactly at a centre, or halfway between two
  // of a row, where the row search's split and its two candidates decide), in a dense grid
  // whose origin is not a multiple of the resolution; also x beyond both ends of a brick.
  std::mt19937 rng(8);
  const VoxelGrid grid(Box3(Vec3(-0.73, 0.31, 0.0), Vec3(1.67, 2.71, 1.6)), 0.1);
  OccupiedBricks bricks;
  bricks.reset(grid);
  std::set<std::uint32_t> truth;
  std::uniform_int_distribution<std::uint32_t> voxel(0, std::uint32_t(grid.size() - 1));
  for (int i = 0; i < 900; ++i) {
    const std::uint32_t v = voxel(rng);
    bricks.set(v);
    truth.insert(v);
  }
  const Vec3 lo = grid.bounds().min();
  std::uniform_int_distribution<int> half(-4, 2 * 24 + 4), halfz(0, 2 * 16);
  std::uniform_real_distribution<double> ur(0.0, 0.6);
  int found = 0;
  for (int q = 0; q < 3000; ++q) {
    const Vec3 p = lo + 0.05 * Vec3(half(rng), half(rng), halfz(rng));
    // (Radii off the lattice distances: at exactly r the map keeps a rounding tolerance.)
    const double r = q % 3 == 0 ? 0.1 * (1 + q % 5) + 0.013 : ur(rng);
    const auto expected = bruteForce(grid, truth, p, r);
    const auto got = bricks.closestWithin(p, r);
    ASSERT_EQ(expected.has_value(), got.has_value()) << p.transpose() << " r " << r;
    if (!got) continue;
    ++found;
    EXPECT_NEAR(got->distance, *expected, 1e-9) << p.transpose() << " r " << r;
    EXPECT_NEAR((grid.centre(got->voxel) - p).norm(), *expected, 1e-9);
    EXPECT_TRUE(truth.count(got->voxel));
  }
  EXPECT_GT(found, 1000);
}

TEST(OccupiedBricks, ClosestWithinMatchesBruteForceWhileClearsShrinkABricksBox) {
  // A query reads a brick only if the box of its set voxels is in reach: clear a brick's
  // voxels one by one, its extreme ones first (corners, edges), and query all around it and
  // inside it after each clear, so that a box left too small (or too large: no harm, but the
  // count would tell) by a clear shows as a voxel missed.
  const VoxelGrid grid(Box3(Vec3(0, 0, 0), Vec3(2.4, 2.4, 2.4)), 0.1);  // 3 x 3 x 3 bricks
  OccupiedBricks bricks;
  bricks.reset(grid);
  std::set<std::uint32_t> truth;
  std::vector<std::uint32_t> order;
  for (int x : {8, 15})
    for (int y : {8, 15})
      for (int z : {8, 15}) order.push_back(grid.index(x, y, z));  // the middle brick's corners
  for (int k = 8; k < 16; ++k) order.push_back(grid.index(k, 8 + (k * 3) % 8, 8 + (k * 5) % 8));
  order.push_back(grid.index(11, 12, 13));
  for (std::uint32_t v : order) {
    bricks.set(v);
    truth.insert(v);
  }
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.3, 2.1), ur(0.05, 0.9);
  int found = 0, none = 0;
  for (std::uint32_t v : order) {
    for (int q = 0; q < 200; ++q) {
      const Vec3 p(u(rng), u(rng), u(rng));
      const double r = ur(rng);
      const auto expected = bruteForce(grid, truth, p, r);
      const auto got = bricks.closestWithin(p, r);
      ASSERT_EQ(expected.has_value(), got.has_value()) << p.transpose() << " r " << r;
      if (!got) {
        ++none;
        continue;
      }
      ++found;
      EXPECT_NEAR(got->distance, *expected, 1e-9) << p.transpose() << " r " << r;
    }
    bricks.clear(v);
    truth.erase(v);
    EXPECT_EQ(bricks.occupiedCount(), truth.size());
  }
  EXPECT_GT(found, 500);
  EXPECT_GT(none, 500);
}

TEST(OccupiedBricks, SettingTwiceCountsOnceAndBadQueriesFindNothing) {
  const VoxelGrid grid(Box3(Vec3(0, 0, 0), Vec3(1, 1, 1)), 0.1);
  OccupiedBricks bricks;
  bricks.reset(grid);
  EXPECT_FALSE(bricks.closestWithin(Vec3(0.5, 0.5, 0.5), 10.0));  // empty
  const std::uint32_t v = grid.indexOf(Vec3(0.55, 0.55, 0.55));
  bricks.set(v);
  bricks.set(v);
  EXPECT_EQ(bricks.occupiedCount(), 1u);
  // Exactly at the radius counts; just beyond it does not.
  const auto at = bricks.closestWithin(Vec3(0.55, 0.55, 1.55), 1.0);
  ASSERT_TRUE(at);
  EXPECT_EQ(at->voxel, v);
  EXPECT_FALSE(bricks.closestWithin(Vec3(0.55, 0.55, 1.56), 1.0));
  EXPECT_FALSE(bricks.closestWithin(Vec3(NAN, 0.5, 0.5), 1.0));
  EXPECT_FALSE(bricks.closestWithin(Vec3(0.5, 0.5, 0.5), -1.0));
  bricks.clear(v);
  bricks.clear(v);
  EXPECT_EQ(bricks.occupiedCount(), 0u);
  EXPECT_FALSE(bricks.closestWithin(Vec3(0.55, 0.55, 0.55), 1.0));
}

}  // namespace
}  // namespace poiplan::map_common
