// The scan and the k-d tree against brute force, and deduplication.
#include <gtest/gtest.h>

#include <random>

#include "poi_set.hpp"

namespace poiplan::heuristic_map {
namespace {

TEST(NearestByScan, MatchesBruteForceAndPrefersTheLowestIndexOnTies) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-20.0f, 20.0f);
  for (const std::size_t n : {1u, 7u, 8u, 9u, 100u, 301u}) {
    const std::size_t padded = (n + 7) / 8 * 8;
    std::vector<float> x(padded, INFINITY), y(padded, INFINITY), z(padded, INFINITY);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = u(rng);
      y[i] = u(rng);
      z[i] = u(rng);
    }
    for (int q = 0; q < 50; ++q) {
      const float px = u(rng), py = u(rng), pz = u(rng);
      std::size_t best = 0;
      float best_d = INFINITY;
      for (std::size_t i = 0; i < n; ++i) {
        const float dx = x[i] - px, dy = y[i] - py, dz = z[i] - pz;
        const float d = dx * dx + dy * dy + dz * dz;
        if (d < best_d) {
          best_d = d;
          best = i;
        }
      }
      EXPECT_EQ(nearestByScan(x.data(), y.data(), z.data(), padded, px, py, pz), best) << n;
    }
  }
  // Two points at the same place: the first one is reported.
  std::vector<float> x{1, 5, 1, 9, 9, 9, 9, 9, 1}, y(9, 0.0f), z(9, 0.0f);
  x.resize(16, INFINITY);
  y.resize(16, INFINITY);
  z.resize(16, INFINITY);
  EXPECT_EQ(nearestByScan(x.data(), y.data(), z.data(), 16, 1.2f, 0.0f, 0.0f), 0u);
}

TEST(PoiSet, ScanAndTreeAgreeWithBruteForce) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  PointList pts;
  for (int i = 0; i < 500; ++i) pts.emplace_back(u(rng), u(rng), u(rng) * 0.2 + 2.0);
  PoiSet scan(100000, Vec3(-10, -10, 0)), tree(0, Vec3(-10, -10, 0));
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    EXPECT_TRUE(scan.insert(i, pts[i]));
    EXPECT_TRUE(tree.insert(i, pts[i]));
  }
  scan.commit();
  tree.commit();
  EXPECT_EQ(scan.method(), PoiSet::Method::kScan);
  EXPECT_EQ(tree.method(), PoiSet::Method::kKdTree);
  for (int q = 0; q < 200; ++q) {
    const Vec3 p(u(rng), u(rng), u(rng));
    double best = INFINITY;
    for (const Vec3& c : pts) best = std::min(best, (p - c).squaredNorm());
    PoiSet::Nearest a, b;
    ASSERT_TRUE(scan.nearest(p, &a));
    ASSERT_TRUE(tree.nearest(p, &b));
    // The scan picks in single precision: equal up to float rounding of near ties.
    EXPECT_NEAR(a.sq_distance, best, 1e-4 * (1.0 + best));
    EXPECT_DOUBLE_EQ(b.sq_distance, best);
    EXPECT_DOUBLE_EQ(a.sq_distance, (p - a.point).squaredNorm());
  }
}

TEST(PoiSet, DeduplicatesByVoxelAndClears) {
  PoiSet s(8);
  EXPECT_FALSE(s.nearest(Vec3::Zero(), nullptr));
  EXPECT_TRUE(s.insert(3, Vec3(1, 0, 0)));
  EXPECT_FALSE(s.insert(3, Vec3(1, 0, 0)));
  EXPECT_TRUE(s.insert(4, Vec3(2, 0, 0)));
  s.commit();
  EXPECT_EQ(s.size(), 2u);
  PoiSet::Nearest n;
  ASSERT_TRUE(s.nearest(Vec3(1.9, 0, 0), &n));
  EXPECT_EQ(n.point, Vec3(2, 0, 0));
  // Growing past scan_max switches to the tree without changing answers.
  for (std::uint32_t i = 10; i < 30; ++i) s.insert(i, Vec3(10.0 + i, 0, 0));
  s.commit();
  EXPECT_EQ(s.method(), PoiSet::Method::kKdTree);
  ASSERT_TRUE(s.nearest(Vec3(1.9, 0, 0), &n));
  EXPECT_EQ(n.point, Vec3(2, 0, 0));
  s.clear();
  EXPECT_TRUE(s.empty());
  EXPECT_FALSE(s.nearest(Vec3::Zero(), &n));
}

}  // namespace
}  // namespace poiplan::heuristic_map
