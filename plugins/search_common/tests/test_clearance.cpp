// The clearance check's segment tests against brute force: every sample read in order.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "poiplan/search_common/clearance.hpp"
#include "poiplan/search_common/poi_recorder.hpp"
#include "reference_map.hpp"

namespace poiplan::search {
namespace {

using test::ReferenceMap;

TEST(ClearanceChecker, SegmentVerdictsEqualReadingEverySampleInOrder) {
  ReferenceMap map({0.1, 0.5, 0.2});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(4, 4, 2)));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointList obstacles;
  for (int i = 0; i < 40; ++i) obstacles.emplace_back(4 * u(rng), 4 * u(rng), 2 * u(rng));
  map.insertObstacles(obstacles);
  map.insertBox(Box3(Vec3(1.9, 0.5, 0.0), Vec3(2.1, 3.5, 2.0)));  // a wall most segments cross
  const ClearanceChecker checker(map, 0.2);
  const double h = checker.spacing();
  int blocked = 0, free = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec3 a(4 * u(rng), 4 * u(rng), 2 * u(rng));
    const Vec3 b = a + Vec3(u(rng) - 0.5, u(rng) - 0.5, 0.5 * (u(rng) - 0.5)) * 3.0;
    // Straight: the samples (b - a) i / n, i = 0..n, n = ceil(|b - a| / spacing).
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / h)));
    bool want = true;
    for (int i = 0; i <= n && want; ++i) want = checker.isFree(a + (static_cast<double>(i) / n) * (b - a));
    EXPECT_EQ(checker.isSegmentFree(a, b), want) << a.transpose() << " -> " << b.transpose();
    // Polynomial: a constant-jerk piece from a moving state, samples uniform in time.
    const State s{a, Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 3.0, Vec3::Zero()};
    const PolySegment seg =
        PolySegment::constantJerk(s, Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 4.0, 0.8);
    const double vmax = 4.0;  // above |v| on the piece (it only sets the number of samples)
    const int m = std::max(1, static_cast<int>(std::ceil(vmax * seg.duration / h)));
    bool want_seg = true;
    for (int i = 0; i <= m && want_seg; ++i)
      want_seg = checker.isFree(seg.sample(seg.duration * static_cast<double>(i) / m).p);
    EXPECT_EQ(checker.isSegmentFree(seg, vmax), want_seg);
    // With a recorder the order is start to end: the same verdict.
    PoiRecorder rec(map);
    EXPECT_EQ(checker.isSegmentFree(seg, vmax, &rec), want_seg);
    (want ? free : blocked) += 1;
  }
  EXPECT_GT(blocked, 300);  // both verdicts are exercised
  EXPECT_GT(free, 300);
}

}  // namespace
}  // namespace poiplan::search
