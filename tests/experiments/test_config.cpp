#include <gtest/gtest.h>

#include "poiplan/assembly.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/config.hpp"
#include "poiplan/error.hpp"
#include "test_support.hpp"

using namespace poiplan;

namespace {
const char* kGood = R"(
scene: {generator: forest, density: high, seed: 3}
vehicle: {max_vel: 2.5}
map: {plugin: test_map, params: {d_map: 0.4, offset: [1, 2, 3]}}
searcher: {plugin: test_line}
optimizer: {plugin: test_pass, params: {d_opt: 1.5}}
planner: {max_loops: 5}
)";

std::string errorOf(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  auto registry = test::testRegistry();
  try {
    poiplan::experiments::parseConfiguration(yaml, "cfg.yaml", sets, *registry);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Configuration, ResolvesValuesAndDefaults) {
  auto registry = test::testRegistry();
  const auto c = poiplan::experiments::parseConfiguration(kGood, "cfg.yaml", {}, *registry);
  EXPECT_EQ(c.section("scene").getString("density"), "high");
  EXPECT_EQ(c.section("scene").getInt("seed"), 3);
  EXPECT_DOUBLE_EQ(c.vehicle().max_vel, 2.5);
  EXPECT_DOUBLE_EQ(c.vehicle().max_acc, 2.0);  // default
  EXPECT_EQ(c.map().plugin, "test_map");
  EXPECT_DOUBLE_EQ(c.map().params.getDouble("d_map"), 0.4);
  EXPECT_DOUBLE_EQ(c.map().params.getDouble("resolution"), 0.1);  // plugin default
  EXPECT_TRUE(c.map().params.getVec3("offset").isApprox(Vec3(1, 2, 3)));
  EXPECT_EQ(c.planner().getInt("max_loops"), 5);
  EXPECT_EQ(c.context().seed, 3u);
}

TEST(Configuration, SetOverridesAnyKey) {
  auto registry = test::testRegistry();
  const auto c = poiplan::experiments::parseConfiguration(
      kGood, "cfg.yaml",
      {"map.params.d_map=0.25", "vehicle.radius=0.3", "query.start=[1, 2, 3]", "map.params.flag=true",
       "planner.max_loops=2"},
      *registry);
  EXPECT_DOUBLE_EQ(c.map().params.getDouble("d_map"), 0.25);
  EXPECT_DOUBLE_EQ(c.vehicle().radius, 0.3);
  EXPECT_TRUE(c.section("query").getVec3("start").isApprox(Vec3(1, 2, 3)));
  EXPECT_TRUE(c.map().params.getBool("flag"));
  EXPECT_EQ(c.planner().getInt("max_loops"), 2);
  // Later --set wins over earlier.
  const auto c2 = poiplan::experiments::parseConfiguration(kGood, "cfg.yaml",
                                       {"map.params.d_map=0.3", "map.params.d_map=0.35"}, *registry);
  EXPECT_DOUBLE_EQ(c2.map().params.getDouble("d_map"), 0.35);
}

TEST(Configuration, ResolvedYamlRoundTrips) {
  auto registry = test::testRegistry();
  const auto c = poiplan::experiments::parseConfiguration(kGood, "cfg.yaml", {"map.params.d_map=0.3"}, *registry);
  const std::string yaml = c.toYaml();
  const auto again = poiplan::experiments::parseConfiguration(yaml, "resolved.yaml", {}, *registry);
  EXPECT_EQ(again.toYaml().substr(again.toYaml().find('\n')), yaml.substr(yaml.find('\n')));
  EXPECT_DOUBLE_EQ(again.map().params.getDouble("d_map"), 0.3);
  EXPECT_NE(yaml.find("resolution: 0.1"), std::string::npos);  // defaults written out
}

TEST(Configuration, ResolvedYamlOfAFileSceneKeepsOnlyItsKeysAndLoadsAgain) {
  auto registry = test::testRegistry();
  // What `poiplan bench` does with every configuration: resolve, write, parse again.
  const auto c = poiplan::experiments::parseConfiguration(kGood, "cfg.yaml", {"scene.file=/data/x.pcd"}, *registry);
  const std::string yaml = c.toYaml();
  const std::string scene = yaml.substr(yaml.find("scene:"), yaml.find("vehicle:") - yaml.find("scene:"));
  EXPECT_NE(scene.find("file: /data/x.pcd"), std::string::npos) << scene;
  for (const char* gone : {"generator:", "density:", "size:", "seed:"})
    EXPECT_EQ(scene.find(gone), std::string::npos) << gone << " in\n" << scene;
  const auto again = poiplan::experiments::parseConfiguration(yaml, "resolved.yaml", {"scene.seed=3"}, *registry);
  EXPECT_EQ(again.section("scene").getString("file"), "/data/x.pcd");
  // And a generated scene has no file or margin.
  const std::string generated = poiplan::experiments::parseConfiguration(kGood, "cfg.yaml", {}, *registry).toYaml();
  EXPECT_EQ(generated.find("file:"), std::string::npos);
  EXPECT_EQ(generated.find("margin:"), std::string::npos);
}

TEST(Configuration, UnknownKeyHasLineAndSuggestion) {
  const std::string msg = errorOf("map:\n  plugin: test_map\n  params:\n    resolutoin: 0.2\n"
                                  "searcher: {plugin: test_line}\noptimizer: {plugin: test_pass}\n");
  EXPECT_NE(msg.find("cfg.yaml:4: map.params.resolutoin: unknown key for map plugin 'test_map'; "
                     "did you mean 'resolution'?"),
            std::string::npos)
      << msg;
}

TEST(Configuration, WrongTypeAndRangeNameKeyValueAndRange) {
  const std::string base = "searcher: {plugin: test_line}\noptimizer: {plugin: test_pass}\n";
  std::string msg = errorOf("map: {plugin: test_map, params: {count: 2.5}}\n" + base);
  EXPECT_NE(msg.find("cfg.yaml:1: map.params.count: = '2.5' is not an integer; expected int [0, 100]"),
            std::string::npos) << msg;
  msg = errorOf("map: {plugin: test_map, params: {count: 200}}\n" + base);
  EXPECT_NE(msg.find("map.params.count: = 200 is out of range: allowed [0, 100]"), std::string::npos) << msg;
  msg = errorOf("map: {plugin: test_map, params: {offset: [1, 2]}}\n" + base);
  EXPECT_NE(msg.find("expected a list of 3 numbers"), std::string::npos) << msg;
  msg = errorOf("map: {plugin: test_map, params: {flag: maybe}}\n" + base);
  EXPECT_NE(msg.find("map.params.flag: = 'maybe' is not a boolean"), std::string::npos) << msg;
  msg = errorOf("map: {plugin: test_map, params: {d_map: .nan}}\n" + base);
  EXPECT_NE(msg.find("must be a finite number"), std::string::npos) << msg;
  msg = errorOf("map: {plugin: test_map, params: {d_map: }}\n" + base);
  EXPECT_NE(msg.find("map.params.d_map: has no value"), std::string::npos) << msg;
}

TEST(Configuration, ErrorsFromSetNameTheSet) {
  const std::string msg = errorOf(kGood, {"vehicle.max_vel=-2"});
  EXPECT_NE(msg.find("--set vehicle.max_vel=-2: vehicle.max_vel: = -2 is out of range"),
            std::string::npos) << msg;
  EXPECT_NE(errorOf(kGood, {"planner.max_loops.x=2"}).find("is a value, not a section"),
            std::string::npos);
  EXPECT_NE(errorOf(kGood, {"=2"}).find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(errorOf(kGood, {"a..b=2"}).find("empty part"), std::string::npos);
}

TEST(Configuration, StructuralErrors) {
  EXPECT_NE(errorOf("").find("the configuration is empty"), std::string::npos);
  EXPECT_NE(errorOf("- a\n- b\n").find("must be a mapping of sections"), std::string::npos);
  EXPECT_NE(errorOf("map: {plugin: test_map}\nsearcher: {plugin: test_line}\n").find(
                "missing section 'optimizer'"),
            std::string::npos);
  EXPECT_NE(errorOf("map: {plugin: test_map, d_map: 1}\nsearcher: {plugin: test_line}\n"
                    "optimizer: {plugin: test_pass}\n")
                .find("map.d_map: unknown key; a component section has only 'plugin' and 'params'"),
            std::string::npos);
  EXPECT_NE(errorOf("map: {params: {}}\nsearcher: {plugin: test_line}\noptimizer: {plugin: test_pass}\n")
                .find("map.plugin: is missing"),
            std::string::npos);
  EXPECT_NE(errorOf("map: {plugin: test_map\n").find("cfg.yaml:2:1: malformed YAML"), std::string::npos)
      << errorOf("map: {plugin: test_map\n");
  EXPECT_NE(errorOf(std::string(kGood) + "sene: {}\n").find("unknown section; did you mean 'scene'?"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kGood) + "query: {start: [0, 0]}\n").find("query.start"),
            std::string::npos);
}

TEST(Configuration, SceneFileAndGeneratorAreExclusive) {
  // Both in the file: ambiguous.
  const std::string both = "scene: {generator: forest, file: x.pcd}\n"
                           "map: {plugin: test_map}\nsearcher: {plugin: test_line}\n"
                           "optimizer: {plugin: test_pass}\n";
  EXPECT_NE(errorOf(both).find("keep one of them"), std::string::npos) << errorOf(both);
  // A --set scene.file over a generated scene asks for the file.
  auto registry = test::testRegistry();
  const auto c = poiplan::experiments::parseConfiguration(kGood, "cfg.yaml", {"scene.file=/tmp/x.pcd"}, *registry);
  EXPECT_EQ(c.section("scene").getString("file"), "/tmp/x.pcd");
}

TEST(Configuration, MissingPluginSaysWhereItLooked) {
  const std::string msg = errorOf(kGood, {"searcher.plugin=hybrid_astar"});
  EXPECT_NE(msg.find("--set searcher.plugin=hybrid_astar: searcher.plugin: no searcher plugin named "
                     "'hybrid_astar'"),
            std::string::npos) << msg;
  EXPECT_NE(msg.find("searcher plugins found: test_line"), std::string::npos) << msg;
  EXPECT_NE(msg.find("folders searched: "), std::string::npos) << msg;
}

TEST(Configuration, MissingFileIsFileError) {
  auto registry = test::testRegistry();
  EXPECT_THROW(poiplan::experiments::loadConfiguration("/no/such/config.yaml", {}, *registry), FileError);
}

TEST(Configuration, AltitudeLimitsMustLeaveRoom) {
  const std::string msg = errorOf(kGood, {"planner.z_min=3", "planner.z_max=2"});
  EXPECT_NE(msg.find("--set planner.z_min=3: planner: z_min = 3 is not below z_max = 2"), std::string::npos)
      << msg;
  EXPECT_EQ(errorOf(kGood, {"planner.z_min=0.5", "planner.z_max=2"}), "(no error)");
}

// Found by fuzzing (tests/fuzz/corpus/config/regress-*): a key that is not a name (a tagged key
// yaml-cpp reads as a mapping, a list) escaped as yaml-cpp's TypedBadConversion instead of a
// ConfigError with the place.
TEST(Configuration, FuzzKeysThatAreNotNamesAreConfigErrors) {
  const std::string rest = "searcher: {plugin: test_line}\noptimizer: {plugin: test_pass}\n";
  // The fuzzer's input: after a tag glued to its colon, yaml-cpp reads the key as a mapping.
  const std::string top = errorOf(
      "{map: {plugin: test_map}, searcher: {plugin: test_line}, optimizer: {plugin: test_pass},"
      "!planner: {max_loops: 3}}");
  EXPECT_NE(top.find("cfg.yaml:1: a key of the top level is a mapping, not a name"), std::string::npos)
      << top;
  const std::string section = errorOf("map: {plugin: test_map}\nplanner: {[a, b]: 3}\n" + rest);
  EXPECT_NE(section.find("a key of 'planner' is a list, not a name"), std::string::npos) << section;
  const std::string component = errorOf("map: {plugin: test_map, {x: 1}: 2}\n" + rest);
  EXPECT_NE(component.find("a key of 'map' is a mapping, not a name"), std::string::npos)
      << component;
  const std::string params = errorOf("map: {plugin: test_map, params: {? [x]: 1}}\n" + rest);
  EXPECT_NE(params.find("a key of 'map.params' is a list, not a name"), std::string::npos) << params;
}

// An anchor bomb (each level aliases the one below ten times: 10^10 leaves if expanded) costs
// nothing: yaml-cpp shares aliased nodes, and the loader walks no value it does not need. It
// is refused as the wrong type; a recursion 10^5 lists deep is malformed YAML (yaml-cpp's depth
// guard), without a stack overflow.
TEST(Configuration, FuzzAnchorBombAndDeepNestingAreRefusedCheaply) {
  std::string bomb = "[&l0 [x, x, x, x, x, x, x, x, x, x]";
  for (int i = 1; i <= 9; ++i) {
    bomb += ", &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) bomb += (k ? ", *l" : "*l") + std::to_string(i - 1);
    bomb += "]";
  }
  bomb += "]";
  const std::string rest = "searcher: {plugin: test_line}\noptimizer: {plugin: test_pass}\n";
  const std::string in_file =
      errorOf("map: {plugin: test_map, params: {offset: " + bomb + "}}\n" + rest);
  EXPECT_NE(in_file.find("map.params.offset: is a list; expected a list of 3 numbers"),
            std::string::npos)
      << in_file;
  const std::string in_set =
      errorOf("map: {plugin: test_map}\n" + rest, {"map.params.offset=" + bomb});
  EXPECT_NE(in_set.find("map.params.offset: is a list; expected a list of 3 numbers"),
            std::string::npos)
      << in_set;
  const std::string deep =
      errorOf("map: " + std::string(100000, '[') + std::string(100000, ']') + "\n");
  EXPECT_NE(deep.find("malformed YAML"), std::string::npos) << deep.substr(0, 200);
}
