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

// Issue 17, fault 2: a point-cloud scene gets explicit bounds (a floor and a ceiling).
TEST(Scene, AFileSceneTakesExplicitBounds) {
  auto registry = test::testRegistry();
  const std::string cloud = std::string(POIPLAN_TEST_DATA_DIR) + "/enclosed_goal.pcd";
  const std::string yaml = "scene: {file: " + cloud + "}\n"
                           "map: {plugin: test_map}\nsearcher: {plugin: test_line}\n"
                           "optimizer: {plugin: test_pass}\n";
  const auto automatic = poiplan::experiments::parseConfiguration(yaml, "inline.yaml", {}, *registry);
  const Scene a = makeScene(automatic.section("scene"), automatic.section("query"));
  const auto config = poiplan::experiments::parseConfiguration(
      yaml, "inline.yaml", {"scene.bounds_min=[-3, -4, 0.2]", "scene.bounds_max=[9, 4, 2.5]"},
      *registry);
  const Scene s = makeScene(config.section("scene"), config.section("query"));
  EXPECT_TRUE(s.bounds.isApprox(Box3(Vec3(-3, -4, 0.2), Vec3(9, 4, 2.5)))) << s.bounds.min().transpose();
  EXPECT_FALSE(a.bounds.isApprox(s.bounds));
  EXPECT_EQ(s.points.size(), a.points.size());
  // Written again, the file scene keeps its bounds; a generated one has no such keys.
  EXPECT_NE(config.toYaml().find("bounds_max"), std::string::npos);
  const auto generated = poiplan::experiments::parseConfiguration(
      "map: {plugin: test_map}\nsearcher: {plugin: test_line}\noptimizer: {plugin: test_pass}\n",
      "inline.yaml", {}, *registry);
  EXPECT_EQ(generated.toYaml().find("bounds_max"), std::string::npos);
  try {
    poiplan::experiments::parseConfiguration(
        yaml, "inline.yaml", {"scene.bounds_min=[0, 0, 3]", "scene.bounds_max=[9, 4, 2.5]"},
        *registry);
    FAIL() << "an empty box must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.bounds_max: = [9, 4, 2.5] is not above"),
              std::string::npos)
        << e.what();
  }
}
