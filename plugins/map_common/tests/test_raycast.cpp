// The traversal against a dense sampling of the segment, on random segments.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

#include "raycast.hpp"

namespace poiplan::map_common {
namespace {

/// Distance from the segment a-b to the box of voxel c (voxel units).
double segmentToVoxel(const Vec3& a, const Vec3& b, const Vec3i& c) {
  // Ternary search on the convex function t -> distance(point(t), box).
  const Vec3 lo = c.cast<double>(), hi = lo + Vec3::Ones();
  const auto f = [&](double t) {
    const Vec3 p = a + t * (b - a);
    return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
  };
  double l = 0, r = 1;
  for (int i = 0; i < 200; ++i) {
    const double m1 = l + (r - l) / 3, m2 = r - (r - l) / 3;
    if (f(m1) < f(m2)) {
      r = m2;
    } else {
      l = m1;
    }
  }
  return f(0.5 * (l + r));
}

TEST(Raycast, VisitsExactlyTheVoxelsTheSegmentCrosses) {
  const VoxelGrid g(Box3(Vec3(-1, -1, 0), Vec3(1.2, 0.9, 0.8)), 0.1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-1.5, 1.7), uy(-1.5, 1.4), uz(-0.5, 1.3);
  int inside = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 a(ux(rng), uy(rng), uz(rng)), b(ux(rng), uy(rng), uz(rng));
    std::vector<std::uint32_t> visited;
    traverseSegment(g, a, b, true, [&](std::uint32_t i) { visited.push_back(i); });
    const Vec3 ua = g.toVoxelUnits(a), ub = g.toVoxelUnits(b);
    // Every visited voxel touches the segment, none twice, consecutive ones share a face.
    std::set<std::uint32_t> unique(visited.begin(), visited.end());
    EXPECT_EQ(unique.size(), visited.size());
    for (std::size_t k = 0; k < visited.size(); ++k) {
      EXPECT_LT(segmentToVoxel(ua, ub, g.coord(visited[k])), 1e-6);
      if (k > 0) {
        EXPECT_EQ((g.coord(visited[k]) - g.coord(visited[k - 1])).cwiseAbs().sum(), 1);
      }
    }
    // Every voxel a dense sampling of the segment falls in is visited.
    const int samples = 20000;
    for (int s = 0; s <= samples; ++s) {
      const std::uint32_t i = g.indexOf(a + (b - a) * (double(s) / samples));
      if (i != kNoVoxel) {
        EXPECT_TRUE(unique.count(i)) << "trial " << trial << " sample " << s;
      }
    }
    if (!visited.empty()) ++inside;
    if (g.indexOf(b) != kNoVoxel) {
      ASSERT_FALSE(visited.empty());
      EXPECT_EQ(visited.back(), g.indexOf(b));
    }
    if (g.indexOf(a) != kNoVoxel) {
      EXPECT_EQ(visited.front(), g.indexOf(a));
    }
  }
  EXPECT_GT(inside, 100);  // the trials did exercise the grid
}

TEST(Raycast, LastVoxelOnlyWhenAsked) {
  const VoxelGrid g(Box3(Vec3(0, 0, 0), Vec3(1, 1, 1)), 0.1);
  std::vector<std::uint32_t> v;
  traverseSegment(g, Vec3(0.05, 0.05, 0.05), Vec3(0.55, 0.05, 0.05), false,
                  [&](std::uint32_t i) { v.push_back(i); });
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v.back(), g.indexOf(Vec3(0.45, 0.05, 0.05)));
  v.clear();
  // Leaving the grid: the border voxel is free space, so it is visited even without include_last.
  traverseSegment(g, Vec3(0.55, 0.05, 0.05), Vec3(3.0, 0.05, 0.05), false,
                  [&](std::uint32_t i) { v.push_back(i); });
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v.back(), g.indexOf(Vec3(0.95, 0.05, 0.05)));
  v.clear();
  traverseSegment(g, Vec3(2, 2, 2), Vec3(3, 3, 3), true, [&](std::uint32_t i) { v.push_back(i); });
  EXPECT_TRUE(v.empty());
}

}  // namespace
}  // namespace poiplan::map_common
