// Issue 17, fault 1: every trajectory a plan returns, the search's included, stays inside the
// workspace (the map's bounds shrunk by the body, z within planner.z_min..z_max). A wall
// whose top is the short way across and z_max below that top: each bundled searcher must go
// round the wall's end, and the optimizer and the safety check keep to the box too.
#include <gtest/gtest.h>

#include "poiplan/assembly.hpp"
#include "poiplan/sequential_planner.hpp"
#include "test_support.hpp"

using namespace poiplan;

namespace {

constexpr double kZMax = 1.6;

/// A wall across the x axis at x = 0: y in [-3, 3], z up to 1.3 m. Over it (z >= 1.3 m plus
/// the clearance) is 6 m and round its ends about 7.5 m, so a searcher that does not know z_max
/// goes over it.
PointList wall() {
  PointList pts;
  for (double y = -2.95; y < 3.0; y += 0.1)
    for (double z = 0.05; z < 1.3; z += 0.1)
      for (double x = -0.05; x < 0.1; x += 0.1) pts.emplace_back(x, y, z);
  return pts;
}

struct Case {
  std::string searcher;
  std::string params;  ///< --set style overrides of searcher.params
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.searcher; }

class Workspace : public ::testing::TestWithParam<Case> {};

TEST_P(Workspace, EveryTrajectoryOfAPlanStaysBelowZMax) {
  auto registry = test::bundledRegistry();
  bool found = false;
  for (const auto& p : registry->plugins()) found |= p.descriptor.name == GetParam().searcher;
  if (!found) GTEST_SKIP() << GetParam().searcher << " is not built";
  std::vector<std::string> sets{"planner.time_budget_ms=0", "planner.z_max=" + std::to_string(kZMax)};
  std::string searcher_params = "{d_sear: 0.2" + GetParam().params + "}";
  const std::string yaml =
      "vehicle: {max_vel: 2.0, max_acc: 2.0, radius: 0.15}\n"
      "map: {plugin: heuristic_map, params: {resolution: 0.1, d_map: 0.5}}\n"
      "searcher: {plugin: " + GetParam().searcher + ", params: " + searcher_params + "}\n"
      "optimizer: {plugin: nlopt_lbfgs, params: {d_opt: 1.0}}\n"
      "planner: {max_loops: 8}\n";
  const Configuration config = Configuration::parse(yaml, "inline.yaml", sets, *registry);
  Components c = buildComponents(config, *registry);
  c.map->reset(Box3(Vec3(-4, -5, 0), Vec3(4, 5, 3)));
  c.map->insertObstacles(wall());
  SequentialPlanner planner(*c.map, *c.searcher, *c.optimizer, config.vehicle(),
                            config.plannerOptions(), c.names);
  const State start{Vec3(-2.5, 0, 1.0)}, goal{Vec3(2.5, 0, 1.0)};
  const PlanResult r = planner.plan(start, goal);
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  const Box3 box =
      SequentialPlanner::workspaceBox(c.map->bounds(), config.vehicle(), config.plannerOptions());
  const auto inside = [&](const Trajectory& t, const char* what) {
    double worst = 0.0;
    for (const auto& s : t.sampleEvery(0.01))
      worst = std::max(worst, (s.p - s.p.cwiseMax(box.min()).cwiseMin(box.max())).norm());
    EXPECT_LE(worst, SafetyOptions::kWorkspaceTolerance) << what << " leaves the workspace";
  };
  ASSERT_TRUE(r.search.ok());
  inside(r.search.trajectory, "the search trajectory");
  inside(*r.trajectory, "the returned trajectory");
}

INSTANTIATE_TEST_SUITE_P(Bundled, Workspace,
                         ::testing::Values(Case{"hybrid_astar", ", time_budget_ms: 0"},
                                           Case{"astar", ", time_budget_ms: 0"},
                                           Case{"jps", ", time_budget_ms: 0"},
                                           Case{"ompl", ", time_budget_ms: 0, planner: RRTConnect, max_iterations: 5000"}),
                         [](const auto& param_info) { return param_info.param.searcher; });

TEST(Workspace, TheSafetyCheckRejectsASampleOutsideTheBox) {
  auto registry = test::testRegistry();
  const auto& info = registry->find(PluginKind::kMap, "test_map");
  auto map = registry->makeMap("test_map", ParamSet::defaults(info.descriptor.schema, "m"), {});
  map->reset(Box3(Vec3(-5, -5, 0), Vec3(5, 5, 3)));
  PolyTrajectory up;
  up.append(PolySegment::minimumJerk(State{Vec3(-2, 0, 1)}, State{Vec3(2, 0, 2.5)}, 4.0));
  SafetyOptions options;
  EXPECT_TRUE(checkSafety(up, *map, Vehicle{}, options).safe());
  options.workspace = Box3(Vec3(-4.85, -4.85, 0.15), Vec3(4.85, 4.85, 2.0));
  const SafetyReport report = checkSafety(up, *map, Vehicle{}, options);
  EXPECT_FALSE(report.safe());
  EXPECT_NE(report.reason.find("leaves the workspace"), std::string::npos) << report.reason;
  EXPECT_GT(report.first_unsafe_p.z(), 2.0);
}

}  // namespace
