#include <gtest/gtest.h>

#include "poiplan/error.hpp"
#include "poiplan/sequential_planner.hpp"
#include "test_support.hpp"

using namespace poiplan;

namespace {
/// The defaults without the wall-clock budget: no verdict depends on the machine's speed.
PlannerOptions untimed() {
  PlannerOptions o;
  o.time_budget_ms = 0.0;
  return o;
}

struct Components {
  std::unique_ptr<PluginRegistry> registry = test::testRegistry();
  PluginPtr<Map> map;
  PluginPtr<Searcher> searcher;
  PluginPtr<Optimizer> optimizer;
  Components() {
    const auto params = [&](PluginKind k, const char* n) {
      return ParamSet::defaults(registry->find(k, n).descriptor.schema, n);
    };
    map = registry->makeMap("test_map", params(PluginKind::kMap, "test_map"), {});
    searcher = registry->makeSearcher("test_line", params(PluginKind::kSearcher, "test_line"), {});
    optimizer =
        registry->makeOptimizer("test_pass", params(PluginKind::kOptimizer, "test_pass"), {});
    map->reset(Box3(Vec3(-5, -5, 0), Vec3(5, 5, 3)));
  }
};
}  // namespace

TEST(SequentialPlanner, PlansAndValidatesInFreeSpace) {
  Components c;
  c.map->insertObstacles({Vec3(0, 3, 1)});
  SequentialPlanner planner(*c.map, *c.searcher, *c.optimizer, Vehicle{}, untimed());
  const State start{Vec3(-3, 0, 1)}, goal{Vec3(3, 0, 1)};
  const auto r = planner.plan(start, goal);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.loops.size(), 1u);  // the test map keeps no POIs: one pass
  EXPECT_FALSE(r.used_search_fallback);
  EXPECT_LT((r.trajectory->sample(0).p - start.p).norm(), 1e-9);
  EXPECT_LT((r.trajectory->sample(r.trajectory->duration()).p - goal.p).norm(), 1e-9);
  EXPECT_TRUE(r.safety.safe());
  EXPECT_GT(r.timing.total_ms, 0.0);
}

TEST(SequentialPlanner, ReportsUnsafeWhenNothingAvoidsTheObstacle) {
  Components c;
  c.map->insertObstacles({Vec3(0.05, 0.05, 1.05)});
  SequentialPlanner planner(*c.map, *c.searcher, *c.optimizer, Vehicle{}, untimed());
  const auto r = planner.plan(State{Vec3(-3, 0.05, 1.05)}, State{Vec3(3, 0.05, 1.05)});
  EXPECT_EQ(r.status, PlanStatus::kUnsafe);
  EXPECT_NE(r.message.find("no safe trajectory"), std::string::npos) << r.message;
  EXPECT_EQ(r.safety_retries, 2);
}

TEST(SequentialPlanner, SearchFailureIsReported) {
  Components c;
  c.map->insertObstacles({Vec3(-3, 0, 1)});
  SequentialPlanner planner(*c.map, *c.searcher, *c.optimizer, Vehicle{}, untimed());
  const auto r = planner.plan(State{Vec3(-3, 0, 1)}, State{Vec3(3, 0, 1)});
  EXPECT_EQ(r.status, PlanStatus::kSearchFailed);
  EXPECT_NE(r.message.find("start_infeasible"), std::string::npos) << r.message;
}

TEST(SequentialPlanner, RescalesTimeToMeetLimits) {
  Components c;
  Vehicle slow;
  slow.max_vel = 1.0;  // the test searcher times its line for the default 3 m/s
  SequentialPlanner planner(*c.map, *c.searcher, *c.optimizer, slow, untimed());
  const auto r = planner.plan(State{Vec3(-3, 0, 1)}, State{Vec3(3, 0, 1)});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.time_rescaled);
  EXPECT_LE(r.safety.max_speed, 1.0 * 1.02);
}

TEST(SequentialPlanner, WorkspaceBoxIsTheMapShrunkByTheBodyAndClippedInZ) {
  const Box3 map(Vec3(-20, -20, 0), Vec3(20, 20, 5));
  Vehicle v;
  v.radius = 0.15;
  PlannerOptions o;  // default altitude limits lie outside any map: no effect
  Box3 b = SequentialPlanner::workspaceBox(map, v, o);
  EXPECT_TRUE(b.min().isApprox(Vec3(-19.85, -19.85, 0.15)));
  EXPECT_TRUE(b.max().isApprox(Vec3(19.85, 19.85, 4.85)));
  o.z_min = 0.5;
  o.z_max = 3.0;
  b = SequentialPlanner::workspaceBox(map, v, o);
  EXPECT_DOUBLE_EQ(b.min().z(), 0.5);
  EXPECT_DOUBLE_EQ(b.max().z(), 3.0);
  // Limits above the whole map, or a map thinner than the body: never empty.
  o.z_min = 8.0;
  o.z_max = 9.0;
  b = SequentialPlanner::workspaceBox(map, v, o);
  EXPECT_FALSE(b.isEmpty());
  EXPECT_DOUBLE_EQ(b.min().z(), 2.5);
  v.radius = 30.0;
  b = SequentialPlanner::workspaceBox(map, v, PlannerOptions{});
  EXPECT_FALSE(b.isEmpty());
  EXPECT_TRUE(b.center().isApprox(map.center()));
}

namespace {
/// The heuristic map (it keeps POIs) with a wall beside the straight line at 0.3 m, inside
/// its 0.5 m band, so every trajectory along the line exposes the wall's voxels as POIs.
struct PoiComponents {
  std::unique_ptr<PluginRegistry> bundled = test::bundledRegistry();
  std::unique_ptr<PluginRegistry> registry = test::testRegistry();
  PluginPtr<Map> map;
  PluginPtr<Searcher> searcher;
  PluginPtr<Optimizer> optimizer;
  /// `wall_y`: the wall's distance from the line (0.35 m: inside the band).
  explicit PoiComponents(double wall_y = 0.35) {
    const auto params = [](const PluginRegistry& r, PluginKind k, const char* n) {
      return ParamSet::defaults(r.find(k, n).descriptor.schema, n);
    };
    map =
        bundled->makeMap("heuristic_map", params(*bundled, PluginKind::kMap, "heuristic_map"), {});
    searcher = registry->makeSearcher("test_line",
                                      params(*registry, PluginKind::kSearcher, "test_line"), {});
    optimizer = registry->makeOptimizer("test_pass",
                                        params(*registry, PluginKind::kOptimizer, "test_pass"), {});
    map->reset(Box3(Vec3(-5, -5, 0), Vec3(5, 5, 3)));
    PointList wall;
    for (double x = -2.0; x <= 2.0; x += 0.1)
      for (double z = 0.05; z < 2.0; z += 0.1) wall.emplace_back(x, wall_y, z);
    map->insertObstacles(wall);
  }
};
}  // namespace

TEST(SequentialPlanner, LoopStopsWhenTheTrajectoryConverges) {
  PoiComponents c;
  const State start{Vec3(-3, 0.05, 1.05)}, goal{Vec3(3, 0.05, 1.05)};
  // The pass-through optimizer never moves the trajectory: converged after one loop,
  // although that loop exposed new POIs.
  SequentialPlanner planner(*c.map, *c.searcher, *c.optimizer, Vehicle{}, untimed());
  const auto r = planner.plan(start, goal);
  ASSERT_EQ(r.loops.size(), 1u);
  EXPECT_GT(r.loops[0].new_pois, 0u);
  EXPECT_TRUE(r.loops[0].converged);
  EXPECT_EQ(r.loops[0].max_displacement, 0.0);

  // Without the rule the loop runs on until no new POI appears: the second pass exposes
  // the same obstacles as the first.
  c.map->pois()->clearPois();
  PlannerOptions only_pois = untimed();
  only_pois.converge_tolerance = 0.0;
  only_pois.poi.tolerance = 0.0;  // the paper's rule: any new POI loops again
  SequentialPlanner poi_rule(*c.map, *c.searcher, *c.optimizer, Vehicle{}, only_pois);
  const auto r2 = poi_rule.plan(start, goal);
  ASSERT_EQ(r2.loops.size(), 2u);
  EXPECT_GT(r2.loops[0].new_pois, 0u);
  EXPECT_EQ(r2.loops[1].new_pois, 0u);
  EXPECT_FALSE(r2.loops[0].converged);
}

TEST(SequentialPlanner, TheCallersDeadlineEndsTheLoop) {
  PoiComponents c;
  const State start{Vec3(-3, 0.05, 1.05)}, goal{Vec3(3, 0.05, 1.05)};
  PlannerOptions o = untimed();
  o.converge_tolerance = 0.0;  // without a deadline: two loops (the test above)
  o.poi.tolerance = 0.0;
  SequentialPlanner planner(*c.map, *c.searcher, *c.optimizer, Vehicle{}, o);
  // Polled by the planner after each loop (the test plugins never poll it): expired at once.
  const auto r = planner.plan(start, goal, Deadline::expiredNow());
  ASSERT_EQ(r.loops.size(), 1u);
  EXPECT_GT(r.loops[0].new_pois, 0u);
}

TEST(SequentialPlanner, PoiRadiusReachesObstaclesBeyondTheBand) {
  // The wall's voxel centres lie 0.8 m from the line: outside the 0.5 m band.
  const State start{Vec3(-3, 0.05, 1.05)}, goal{Vec3(3, 0.05, 1.05)};
  {
    PoiComponents c(0.85);
    ASSERT_EQ(c.map->bandWidth(), 0.5);
    SequentialPlanner paper(*c.map, *c.searcher, *c.optimizer, Vehicle{}, untimed());
    const auto r = paper.plan(start, goal);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.pois_from_search, 0u);  // the band knows nothing of the wall
    ASSERT_EQ(r.loops.size(), 1u);
    EXPECT_EQ(r.loops[0].new_pois, 0u);
    EXPECT_TRUE(r.pois.empty());
  }
  PoiComponents c(0.85);
  PlannerOptions o = untimed();
  o.poi.parse("1.5");
  o.poi.corridor = 0.0;  // the samples alone (the corridor: the test below)
  SequentialPlanner extended(*c.map, *c.searcher, *c.optimizer, Vehicle{}, o);
  const auto r = extended.plan(start, goal);
  ASSERT_TRUE(r.ok()) << r.message;
  // The search trajectory's samples find the wall; all of it lies beyond the band.
  EXPECT_GT(r.pois_from_search_beyond, 10u);
  EXPECT_EQ(r.pois_from_search, r.pois_from_search_beyond);
  ASSERT_FALSE(r.pois.empty());
  for (const Vec3& p : r.pois) {
    EXPECT_EQ(c.map->occupancy(p), Occupancy::kOccupied) << p.transpose();
    EXPECT_NEAR(p.y(), 0.85, 1e-9);  // the wall's voxel centres
  }
  // The pass-through optimizer leaves the line where it was: the loop's samples (at other
  // places along it) may add a neighbouring wall voxel, but none the map did not know
  // within the tolerance, so one loop.
  ASSERT_EQ(r.loops.size(), 1u);
  EXPECT_EQ(r.loops[0].informative, 0u);
  EXPECT_EQ(r.loops[0].new_pois_band + r.loops[0].new_pois_beyond, r.loops[0].new_pois);
}

TEST(SequentialPlanner, PoiRadiusIsReadFromTheConfiguration) {
  const auto radius = [](const std::string& text, double target) {
    PoiPolicy p;
    p.parse(text);
    EXPECT_EQ(p.text(), text);
    return p.radiusFor(target);
  };
  EXPECT_EQ(radius("band", 1.0), 0.0);
  EXPECT_EQ(radius("d_opt", 1.5), 1.5);
  EXPECT_EQ(radius("0.75", 1.5), 0.75);
  // An optimizer that declares no clearance target gets the band's rule.
  EXPECT_EQ(radius("d_opt", 0.0), 0.0);
  for (const char* bad : {"", "far", "-1", "1.5m", "nan", "1000"}) {
    PoiPolicy p;
    EXPECT_THROW(p.parse(bad), ConfigError) << bad;
    EXPECT_TRUE(PlannerOptions::problemWith("poi_radius", std::string(bad))) << bad;
  }
  EXPECT_FALSE(PlannerOptions::problemWith("poi_radius", std::string("band")));
  EXPECT_TRUE(PlannerOptions::problemWith("preferred_z", std::string("high")));
  EXPECT_FALSE(PlannerOptions::problemWith("preferred_z", std::string("1.5")));
}

namespace {
/// The pass-through optimizer with a clearance target, declared through the interface.
class TargetOptimizer final : public Optimizer {
 public:
  explicit TargetOptimizer(double target) : target_(target) {}
  OptimizeResult optimize(const MapQueries&, const BSplineTrajectory& initial,
                          const OptimizeRequest&) override {
    OptimizeResult r;
    r.status = OptimizeStatus::kConverged;
    r.trajectory = initial;
    return r;
  }
  double clearanceTarget() const override { return target_; }

 private:
  double target_;
};
}  // namespace

TEST(SequentialPlanner, TheClearanceTargetComesFromTheOptimizersInterface) {
  PoiComponents c;
  PlannerOptions o = untimed();  // poi_radius: d_opt, the default
  ASSERT_EQ(o.poi.reach, PoiPolicy::Reach::kClearanceTarget);
  TargetOptimizer with(1.25), without(0.0);
  EXPECT_EQ(SequentialPlanner(*c.map, *c.searcher, with, Vehicle{}, o).poiRadius(), 1.25);
  EXPECT_EQ(SequentialPlanner(*c.map, *c.searcher, without, Vehicle{}, o).poiRadius(), 0.0);
  o.poi.parse("band");
  EXPECT_EQ(SequentialPlanner(*c.map, *c.searcher, with, Vehicle{}, o).poiRadius(), 0.0);
  // A target that is no distance is the optimizer's fault, named.
  TargetOptimizer broken(std::numeric_limits<double>::quiet_NaN());
  o.poi.parse("d_opt");
  try {
    SequentialPlanner p(*c.map, *c.searcher, broken, Vehicle{}, o, ComponentNames{"m", "s", "mine"});
    FAIL() << "a NaN clearance target was taken";
  } catch (const PluginError& e) {
    EXPECT_NE(std::string(e.what()).find("optimizer 'mine'"), std::string::npos) << e.what();
  }
  // Options out of their declared range are refused as the YAML's would be.
  o.max_loops = 0;
  EXPECT_THROW(SequentialPlanner(*c.map, *c.searcher, with, Vehicle{}, o), ConfigError);
}

TEST(SequentialPlanner, PoiToleranceEndsTheLoopWhenNewPoisTellNothingNew) {
  PoiComponents c;
  const State start{Vec3(-3, 0.05, 1.05)}, goal{Vec3(3, 0.05, 1.05)};
  // The paper's rule: the second pass of the pass-through optimizer exposes no new POI, so
  // two loops (LoopStopsWhenTheTrajectoryConverges). With a tolerance, the first loop's POIs
  // are the band's own closest voxels: the map's distance already knows them, so one loop.
  PlannerOptions o = untimed();
  o.converge_tolerance = 0.0;
  o.poi.tolerance = 0.05;
  SequentialPlanner planner(*c.map, *c.searcher, *c.optimizer, Vehicle{}, o);
  const auto r = planner.plan(start, goal);
  ASSERT_EQ(r.loops.size(), 1u);
  EXPECT_GT(r.loops[0].new_pois, 0u);
  EXPECT_EQ(r.loops[0].informative, 0u);
}

TEST(SequentialPlanner, PoiCorridorSeesObstaclesBesideTheTrajectory) {
  // A wall 1.3 m from the line: beyond a 1.0 m radius of the line's samples, within it of
  // points 0.5 m to the side.
  const State start{Vec3(-3, 0.05, 1.05)}, goal{Vec3(3, 0.05, 1.05)};
  const auto run = [&](double corridor) {
    PoiComponents c(1.35);
    PlannerOptions o = untimed();
    o.poi.parse("1");
    o.poi.corridor = corridor;
    SequentialPlanner planner(*c.map, *c.searcher, *c.optimizer, Vehicle{}, o);
    const auto r = planner.plan(start, goal);
    EXPECT_TRUE(r.ok()) << r.message;
    for (const Vec3& p : r.pois) EXPECT_EQ(c.map->occupancy(p), Occupancy::kOccupied);
    return r.pois.size();
  };
  EXPECT_EQ(run(0.0), 0u);
  EXPECT_GT(run(0.5), 5u);
}
