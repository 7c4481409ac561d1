// The planner's chain of closest-obstacle queries (framework/core/src/closest_chain.hpp)
// against the map's own answer at every point: random obstacles in the brute-force reference
// map, random walks of query points, several radii and margins.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "../../framework/core/src/closest_chain.hpp"
#include "reference_map.hpp"

using namespace poiplan;

namespace {
/// Scattered voxels and a few small boxes in a 6 x 6 x 3 m map at 0.1 m.
std::unique_ptr<test::ReferenceMap> randomScene(std::uint32_t seed) {
  auto scene = std::make_unique<test::ReferenceMap>(test::ReferenceMap::Config{0.1, 0.5, 0.0});
  test::ReferenceMap& map = *scene;
  map.reset(Box3(Vec3(0, 0, 0), Vec3(6, 6, 3)));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(0.0, 6.0), z(0.0, 3.0), size(0.1, 0.5);
  PointList points;
  for (int i = 0; i < 40; ++i) points.emplace_back(x(rng), x(rng), z(rng));
  for (int b = 0; b < 6; ++b) {
    const Vec3 lo(x(rng), x(rng), z(rng));
    const Vec3 hi = (lo + Vec3(size(rng), size(rng), size(rng))).cwiseMin(Vec3(6, 6, 3));
    const PointList box = map.boxPoints(Box3(lo, hi));
    points.insert(points.end(), box.begin(), box.end());
  }
  map.insertObstacles(points);
  return scene;
}
}  // namespace

TEST(ClosestChain, AnswersAsTheMapDoesAlongRandomWalks) {
  std::size_t points = 0, asked = 0, found = 0;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    const auto scene = randomScene(seed);
    const test::ReferenceMap& map = *scene;
    std::mt19937 rng(100 + seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0), start(0.5, 5.5), step_len(0.0, 0.7);
    for (double r : {0.3, 0.5, 1.0}) {
      for (double margin : {0.0, 0.2, 0.4, 0.8}) {
        detail::ClosestChain chain(margin);
        Vec3 p(start(rng), start(rng), 1.5);
        for (int k = 0; k < 150; ++k) {
          // A walk with steps up to 0.7 m, restarted now and then as after an occupied point.
          const Vec3 dir = Vec3(u(rng), u(rng), 0.3 * u(rng)).normalized();
          p = (p + step_len(rng) * dir).cwiseMax(Vec3::Constant(0.05)).cwiseMin(Vec3(5.95, 5.95, 2.95));
          if (k % 37 == 36) chain.forget();
          detail::ClosestChain::Asked a;
          const auto got = chain.within(map, p, r, &a);
          const auto want = map.closestObstacleWithin(p, r);
          ++points;
          asked += a.map ? 1 : 0;
          ASSERT_EQ(got.has_value(), want.has_value())
              << "seed " << seed << " r " << r << " margin " << margin << " point " << k;
          if (!want) continue;
          ++found;
          // The same distance (an equidistant voxel may stand in for the map's).
          EXPECT_NEAR((*got - p).norm(), (*want - p).norm(), 1e-12);
          EXPECT_LE((*got - p).norm(), r + 1e-12);
          // What the map was asked stays within the radius it answered for.
          if (a.map && a.answer) {
            EXPECT_LE((*a.answer - p).norm(), a.radius + 1e-12);
          }
        }
      }
    }
  }
  // The walks test both kinds of answer, and the bounds spare queries.
  EXPECT_GT(found, points / 10);
  EXPECT_LT(found, points * 9 / 10);
  EXPECT_LT(asked, points);
}

// A margin lets the points after one with nothing near go without a query; without a margin
// a "none" answer proves nothing for the next point.
TEST(ClosestChain, AMarginSparesTheQueriesOfTheNextPoints) {
  test::ReferenceMap map(test::ReferenceMap::Config{0.1, 0.5, 0.0});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(6, 6, 3)));
  map.insertObstacles({Vec3(5.55, 5.55, 2.55)});
  const auto queries = [&](double margin) {
    detail::ClosestChain chain(margin);
    int n = 0;
    for (int k = 0; k < 20; ++k) {
      detail::ClosestChain::Asked a;
      EXPECT_FALSE(chain.within(map, Vec3(0.5 + 0.1 * k, 1.0, 1.0), 1.0, &a));
      n += a.map ? 1 : 0;
    }
    return n;
  };
  EXPECT_EQ(queries(0.0), 20);
  // 0.4 m of margin covers three more steps of 0.1 m (and not quite the fourth).
  EXPECT_EQ(queries(0.4), 5);
}
