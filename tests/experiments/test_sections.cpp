// The sections the experiments register (scene, query, fly) as a configuration reads them.
#include <gtest/gtest.h>

#include "poiplan/error.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/sim/scene.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::sim;

TEST(FlightOptions, ConfigurationHasAFlySection) {
  auto registry = test::bundledRegistry();
  const std::string yaml = R"(
map: {plugin: heuristic_map}
searcher: {plugin: hybrid_astar}
optimizer: {plugin: nlopt_lbfgs}
fly: {sensor: lidar, horizon: 4}
)";
  const auto c = poiplan::experiments::parseConfiguration(yaml, "inline.yaml", {"fly.rate=20"}, *registry);
  EXPECT_EQ(c.section("fly").getString("sensor"), "lidar");
  EXPECT_DOUBLE_EQ(c.section("fly").getDouble("horizon"), 4.0);
  EXPECT_DOUBLE_EQ(c.section("fly").getDouble("rate"), 20.0);
  EXPECT_NE(c.toYaml().find("fly:"), std::string::npos);
  try {
    poiplan::experiments::parseConfiguration(yaml, "inline.yaml", {"fly.horizn=3"}, *registry);
    FAIL() << "an unknown key must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'horizon'"), std::string::npos) << e.what();
  }
}

TEST(Scene, MadeFromTheConfigurationKeepsTheQueryFree) {
  auto registry = test::testRegistry();
  const std::string yaml =
      "scene: {generator: forest, density: high, size: [20, 10, 4], seed: 3}\n"
      "map: {plugin: test_map}\nsearcher: {plugin: test_line}\noptimizer: {plugin: test_pass}\n"
      "query: {start: [-8, 0, 1.5], goal: [8, 0, 1.5]}\n";
  const auto config = poiplan::experiments::parseConfiguration(yaml, "inline.yaml", {}, *registry);
  const Scene s = makeScene(config.section("scene"), config.section("query"));
  EXPECT_EQ(s.cylinders.size(), obstacleCounts("forest", Density::kHigh, Vec3(20, 10, 4)).cylinders);
  EXPECT_GE(s.primitiveDistance(Vec3(-8, 0, 1.5)), 1.0);
  EXPECT_GE(s.primitiveDistance(Vec3(8, 0, 1.5)), 1.0);
  EXPECT_TRUE(s.bounds.isApprox(Box3(Vec3(-10, -5, 0), Vec3(10, 5, 4))));
}

TEST(QueryPairs, OptionsFromTheQuerySection) {
  auto registry = test::testRegistry();
  const auto config = poiplan::experiments::parseConfiguration(
      "map: {plugin: test_map}\nsearcher: {plugin: test_line}\noptimizer: {plugin: test_pass}\n"
      "query: {random_pairs: 30, distance: 10, min_clearance: 0.4, seed: 5}\n",
      "inline.yaml", {}, *registry);
  const QueryOptions q = queryOptions(config.section("query"));
  EXPECT_EQ(q.count, 30u);
  EXPECT_EQ(q.distance, 10.0);
  EXPECT_EQ(q.min_clearance, 0.4);
  EXPECT_EQ(q.seed, 5u);
  EXPECT_TRUE(sceneOptions(config.section("scene"), config.section("query")).keep_out.empty());
}
