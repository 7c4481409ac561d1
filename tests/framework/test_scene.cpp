#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "poiplan/config.hpp"
#include "poiplan/error.hpp"
#include "poiplan/ground_truth.hpp"
#include "poiplan/scene.hpp"
#include "test_support.hpp"

using namespace poiplan;

namespace {

SceneOptions smallForest(std::uint64_t seed, Density density = Density::kHigh) {
  SceneOptions o;
  o.generator = "forest";
  o.density = density;
  o.size = Vec3(12, 10, 4);
  o.seed = seed;
  return o;
}

/// Index of the lattice cell holding p, relative to the scene's lower corner.
std::tuple<long, long, long> cellOf(const Scene& s, const Vec3& p) {
  const Vec3 q = (p - s.bounds.min()) / s.resolution;
  return {std::lround(std::floor(q.x())), std::lround(std::floor(q.y())), std::lround(std::floor(q.z()))};
}

}  // namespace

TEST(Scene, SameSeedSameCloudOtherSeedOtherCloud) {
  const Scene a = generateScene(smallForest(3));
  const Scene b = generateScene(smallForest(3));
  const Scene c = generateScene(smallForest(4));
  ASSERT_FALSE(a.points.empty());
  EXPECT_TRUE(a.points == b.points);
  EXPECT_FALSE(a.points == c.points);
  EXPECT_EQ(a.description, b.description);
  SceneOptions walls = smallForest(3);
  walls.generator = "buildings";
  EXPECT_TRUE(generateScene(walls).points == generateScene(walls).points);
  walls.seed = 9;
  EXPECT_FALSE(generateScene(walls).points == generateScene(smallForest(3)).points);
}

TEST(Scene, ObstacleCountsPerDensityAsSpecified) {
  const Vec3 paper(40, 40, 5);
  const auto low = obstacleCounts("forest", Density::kLow, paper);
  const auto medium = obstacleCounts("forest", Density::kMedium, paper);
  const auto high = obstacleCounts("forest", Density::kHigh, paper);
  EXPECT_EQ(std::make_pair(low.cylinders, low.rings), std::make_pair(std::size_t(40), std::size_t(30)));
  EXPECT_EQ(std::make_pair(medium.cylinders, medium.rings), std::make_pair(std::size_t(80), std::size_t(60)));
  EXPECT_EQ(std::make_pair(high.cylinders, high.rings), std::make_pair(std::size_t(120), std::size_t(90)));
  // Scaled with the area: 80 x 80 m (§4.1.3) has four times as many.
  const auto big = obstacleCounts("forest", Density::kMedium, Vec3(80, 80, 5));
  EXPECT_EQ(big.cylinders, 320u);
  EXPECT_EQ(big.rings, 240u);
  EXPECT_EQ(obstacleCounts("buildings", Density::kMedium, paper).walls, 40u);
  EXPECT_EQ(obstacleCounts("empty", Density::kHigh, paper).cylinders, 0u);
  EXPECT_THROW(obstacleCounts("jungle", Density::kLow, paper), ConfigError);

  // The generator places exactly that many (coarse lattice: counts do not depend on it).
  for (Density d : {Density::kLow, Density::kMedium, Density::kHigh}) {
    SceneOptions o;
    o.density = d;
    o.resolution = 0.5;
    const Scene s = generateScene(o);
    const auto want = obstacleCounts("forest", d, o.size);
    EXPECT_EQ(s.cylinders.size(), want.cylinders) << toString(d);
    EXPECT_EQ(s.rings.size(), want.rings) << toString(d);
    EXPECT_EQ(s.unplaced, 0u);
  }
}

TEST(Scene, ShapesStayInTheirRangesAndInsideTheScene) {
  const Scene s = generateScene(smallForest(11));
  for (const auto& c : s.cylinders) {
    EXPECT_GE(c.radius, 0.1);
    EXPECT_LE(c.radius, 0.5);
    EXPECT_LE(std::fabs(c.axis.x()) + c.radius, 6.0 + 1e-9);
    EXPECT_LE(std::fabs(c.axis.y()) + c.radius, 5.0 + 1e-9);
    EXPECT_EQ(c.z_min, 0.0);
    EXPECT_EQ(c.z_max, 4.0);
  }
  for (const auto& r : s.rings) {
    EXPECT_GE(r.radius, 0.5);
    EXPECT_LE(r.radius, 1.2);
    EXPECT_GE(r.centre.z() - r.radius - r.tube, -1e-9);  // above the ground
    EXPECT_LE(r.centre.z() + r.radius + r.tube, 4.0 + 1e-9);
    EXPECT_GE(r.centre.z(), 1.0);
    EXPECT_LE(r.centre.z(), 3.0);
  }
  SceneOptions o = smallForest(11);
  o.generator = "buildings";
  o.size = Vec3(30, 30, 6);
  const Scene b = generateScene(o);
  ASSERT_EQ(b.walls.size(), obstacleCounts("buildings", Density::kHigh, o.size).walls);
  for (const auto& w : b.walls) {
    EXPECT_GE(w.length, 2.0);
    EXPECT_LE(w.length, 10.0);
    EXPECT_GE(w.thickness, 0.1);
    EXPECT_LE(w.thickness, 0.6);
    EXPECT_GE(w.height, 3.0);
    EXPECT_LE(w.height, 5.0);
  }
  for (const auto& p : b.points) EXPECT_TRUE(b.bounds.contains(p));
}

TEST(Scene, PointsAreExactlyTheLatticeCellsInsideObstacles) {
  SceneOptions o = smallForest(5);
  o.size = Vec3(6, 6, 3);
  o.resolution = 0.1;
  const Scene s = generateScene(o);
  ASSERT_TRUE(s.hasPrimitives());
  std::set<std::tuple<long, long, long>> cells;
  for (const auto& p : s.points) {
    // On the lattice: centre of its cell, and inside an obstacle.
    const auto cell = cellOf(s, p);
    const Vec3 centre = s.bounds.min() + (Vec3(double(std::get<0>(cell)), double(std::get<1>(cell)),
                                                double(std::get<2>(cell))) +
                                          Vec3::Constant(0.5)) * s.resolution;
    ASSERT_LT((centre - p).norm(), 1e-9);
    EXPECT_EQ(s.primitiveDistance(p), 0.0);
    EXPECT_TRUE(cells.insert(cell).second) << "duplicate point";
  }
  // Conversely every cell centre inside an obstacle is a point (all of the lattice).
  std::size_t inside = 0;
  for (long i = 0; i < 60; ++i)
    for (long j = 0; j < 60; ++j)
      for (long k = 0; k < 30; ++k) {
        const Vec3 c = s.bounds.min() + (Vec3(double(i), double(j), double(k)) + Vec3::Constant(0.5)) * 0.1;
        if (s.primitiveDistance(c) > 0.0) continue;
        ++inside;
        EXPECT_TRUE(cells.count({i, j, k})) << c.transpose();
      }
  EXPECT_EQ(inside, s.points.size());
}

TEST(Scene, PrimitiveDistancesAreAnalytic) {
  const Cylinder c{Vec3(1, 2, 0), 0.5, 0.0, 5.0};
  EXPECT_DOUBLE_EQ(c.distance(Vec3(3, 2, 1)), 1.5);
  EXPECT_DOUBLE_EQ(c.distance(Vec3(1, 2, 7)), 2.0);        // above the top
  EXPECT_DOUBLE_EQ(c.distance(Vec3(1, 2.2, 3)), 0.0);      // inside
  EXPECT_NEAR(c.distance(Vec3(1 + 3.5, 2, 9)), 5.0, 1e-12);  // 3 out, 4 up
  const Ring r{Vec3(0, 0, 2), 0.0, 1.0, 0.1};  // in the x-z plane
  EXPECT_NEAR(r.distance(Vec3(0, 0, 2)), 0.9, 1e-12);       // the hole's centre
  EXPECT_NEAR(r.distance(Vec3(1, 0.5, 2)), 0.4, 1e-12);     // beside the tube
  EXPECT_NEAR(r.distance(Vec3(0, 0, 3.05)), 0.0, 1e-12);    // in the tube at the top
  const Ring turned{Vec3(0, 0, 2), M_PI / 2, 1.0, 0.1};     // in the y-z plane
  EXPECT_NEAR(turned.distance(Vec3(0, 1, 2)), 0.0, 1e-12);
  EXPECT_NEAR(turned.distance(Vec3(0.5, 1, 2)), 0.4, 1e-12);
  const Wall w{Vec3(0, 0, 0), 0.0, 4.0, 0.2, 3.0};
  EXPECT_NEAR(w.distance(Vec3(0, 1.1, 1)), 1.0, 1e-12);
  EXPECT_NEAR(w.distance(Vec3(5, 0, 1)), 3.0, 1e-12);
  EXPECT_NEAR(w.distance(Vec3(2, 0.1, 4)), 1.0, 1e-12);
  EXPECT_EQ(w.distance(Vec3(1.9, 0.05, 2.9)), 0.0);
}

TEST(Scene, KeepOutPointsStayClear) {
  SceneOptions o;
  o.density = Density::kHigh;
  o.resolution = 0.2;
  o.keep_out = {Vec3(-18, 0, 1.5), Vec3(18, 0, 1.5), Vec3(0, 0, 1.5)};
  o.keep_out_radius = 1.0;
  const Scene s = generateScene(o);
  EXPECT_EQ(s.cylinders.size(), 120u);
  EXPECT_EQ(s.rings.size(), 90u);
  const GroundTruth truth(s.points);
  for (const auto& k : o.keep_out) {
    EXPECT_GE(s.primitiveDistance(k), 1.0);
    EXPECT_GE(truth.distance(k), 1.0);
  }
  // A keep-out point that covers the whole scene leaves obstacles unplaced, counted.
  SceneOptions blocked = smallForest(1);
  blocked.keep_out = {Vec3(0, 0, 2)};
  blocked.keep_out_radius = 50.0;
  const Scene none = generateScene(blocked);
  EXPECT_TRUE(none.points.empty());
  EXPECT_EQ(none.unplaced, obstacleCounts("forest", Density::kHigh, blocked.size).cylinders +
                               obstacleCounts("forest", Density::kHigh, blocked.size).rings);
}

TEST(Scene, BadOptionsAreConfigErrors) {
  SceneOptions o = smallForest(1);
  o.size = Vec3(10, 0, 3);
  EXPECT_THROW(generateScene(o), ConfigError);
  o = smallForest(1);
  o.resolution = 0.0;
  EXPECT_THROW(generateScene(o), ConfigError);
  o = smallForest(1);
  o.size = Vec3(1000, 1000, 1000);
  o.resolution = 0.01;
  EXPECT_THROW(generateScene(o), ConfigError);  // far too many lattice cells
  EXPECT_THROW(parseDensity("dense"), ConfigError);
}

TEST(Scene, MadeFromTheConfigurationKeepsTheQueryFree) {
  auto registry = test::testRegistry();
  const std::string yaml =
      "scene: {generator: forest, density: high, size: [20, 10, 4], seed: 3}\n"
      "map: {plugin: test_map}\nsearcher: {plugin: test_line}\noptimizer: {plugin: test_pass}\n"
      "query: {start: [-8, 0, 1.5], goal: [8, 0, 1.5]}\n";
  const auto config = Configuration::parse(yaml, "inline.yaml", {}, *registry);
  const Scene s = makeScene(config.scene(), config.query());
  EXPECT_EQ(s.cylinders.size(), obstacleCounts("forest", Density::kHigh, Vec3(20, 10, 4)).cylinders);
  EXPECT_GE(s.primitiveDistance(Vec3(-8, 0, 1.5)), 1.0);
  EXPECT_GE(s.primitiveDistance(Vec3(8, 0, 1.5)), 1.0);
  EXPECT_TRUE(s.bounds.isApprox(Box3(Vec3(-10, -5, 0), Vec3(10, 5, 4))));
}

TEST(QueryPairs, DeterministicSeparatedAndClear) {
  SceneOptions o = smallForest(2, Density::kMedium);
  o.size = Vec3(30, 30, 5);
  o.resolution = 0.2;
  const Scene s = generateScene(o);
  const GroundTruth truth(s.points);
  QueryOptions q;
  q.count = 25;
  q.distance = 10.0;
  q.min_clearance = 0.5;
  q.seed = 8;
  const auto pairs = sampleQueryPairs(s, truth, q);
  ASSERT_EQ(pairs.size(), 25u);
  for (const auto& pair : pairs) {
    EXPECT_NEAR((pair.goal - pair.start).norm(), 10.0, 1e-9);
    for (const Vec3& p : {pair.start, pair.goal}) {
      EXPECT_GE(truth.distance(p), 0.5);
      EXPECT_GE(s.primitiveDistance(p), 0.5);
      EXPECT_GE(p.z(), 1.0);
      EXPECT_LE(p.z(), 2.0);
      EXPECT_LE(std::fabs(p.x()), 15.0 - 0.5);
      EXPECT_LE(std::fabs(p.y()), 15.0 - 0.5);
    }
  }
  const auto again = sampleQueryPairs(s, truth, q);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i].start, again[i].start);
    EXPECT_EQ(pairs[i].goal, again[i].goal);
  }
  q.seed = 9;
  EXPECT_NE(sampleQueryPairs(s, truth, q)[0].start, pairs[0].start);

  q.min_clearance = 8.0;  // nowhere in a forest this dense
  q.max_attempts = 2000;
  EXPECT_THROW(sampleQueryPairs(s, truth, q), InputError);
  q.min_clearance = 0.5;
  q.distance = 100.0;  // longer than the scene's diagonal
  EXPECT_THROW(sampleQueryPairs(s, truth, q), InputError);
}

TEST(QueryPairs, OptionsFromTheQuerySection) {
  auto registry = test::testRegistry();
  const auto config = Configuration::parse(
      "map: {plugin: test_map}\nsearcher: {plugin: test_line}\noptimizer: {plugin: test_pass}\n"
      "query: {random_pairs: 30, distance: 10, min_clearance: 0.4, seed: 5}\n",
      "inline.yaml", {}, *registry);
  const QueryOptions q = queryOptions(config.query());
  EXPECT_EQ(q.count, 30u);
  EXPECT_EQ(q.distance, 10.0);
  EXPECT_EQ(q.min_clearance, 0.4);
  EXPECT_EQ(q.seed, 5u);
  EXPECT_TRUE(sceneOptions(config.scene(), config.query()).keep_out.empty());
}
