#include <gtest/gtest.h>

#include "lbfgs_optimizer.hpp"
#include "poiplan/bspline_fit.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::optim;

namespace {
/// A 0.2 m square pillar at (5, 0.3), full height, in the brute-force test map.
PluginPtr<Map> pillarMap(PluginRegistry& registry, PointList* points) {
  const auto& info = registry.find(PluginKind::kMap, "test_map");
  auto map = registry.makeMap("test_map", ParamSet::defaults(info.descriptor.schema, "m"), {});
  map->reset(Box3(Vec3(-1, -5, 0), Vec3(11, 5, 3)));
  for (double x = 4.95; x < 5.1; x += 0.1)
    for (double y = 0.25; y < 0.4; y += 0.1)
      for (double z = 0.05; z < 3.0; z += 0.1) points->emplace_back(x, y, z);
  map->insertObstacles(*points);
  return map;
}
double clearance(const Trajectory& t, const PointList& obstacles) {
  double m = 1e9;
  for (const auto& s : t.sampleEvery(0.01))
    for (const auto& o : obstacles) m = std::min(m, (s.p - o).norm());
  return m;
}
}  // namespace

TEST(LbfgsOptimizer, ReachesTheClearanceTargetWhereThereIsRoom) {
  auto registry = test::testRegistry();
  PointList pillar;
  auto map = pillarMap(*registry, &pillar);
  PolyTrajectory line;
  line.append(PolySegment::minimumJerk(State{Vec3(0, 0, 1.5)}, State{Vec3(10, 0, 1.5)}, 7.0));
  // Knots 0.2 s apart at about 2.5 m/s: the planner's default control point spacing (0.5 m).
  const auto initial = fitBSpline(line, 0.2);
  LbfgsOptimizer opt(ParamSet::defaults(LbfgsOptimizer::schema(), "lbfgs"), PluginContext{});
  const double before = clearance(initial, pillar);
  ASSERT_LT(before, 0.5);
  const auto r = opt.optimize(*map, initial, OptimizeRequest{Deadline::inMs(5000), 1.0, 1.0});
  EXPECT_NE(r.status, OptimizeStatus::kFailed) << r.stop_reason;
  // Voxel centres are the obstacle points; the map's distance is to them too.
  EXPECT_GT(clearance(r.trajectory, pillar), 0.9 * 1.0) << r.stop_reason;
  EXPECT_LT(r.final_cost.total(), r.initial_cost.total());
  EXPECT_LT((r.trajectory.startState().p - initial.startState().p).norm(), 1e-12);
  EXPECT_LT((r.trajectory.endState().p - initial.endState().p).norm(), 1e-12);
}

TEST(LbfgsOptimizer, LargerObstacleWeightScaleNeverLowersClearance) {
  auto registry = test::testRegistry();
  PointList pillar;
  auto map = pillarMap(*registry, &pillar);
  PolyTrajectory line;
  line.append(PolySegment::minimumJerk(State{Vec3(0, 0, 1.5)}, State{Vec3(10, 0, 1.5)}, 7.0));
  const auto initial = fitBSpline(line, 0.2);
  auto params = ParamSet::defaults(LbfgsOptimizer::schema(), "lbfgs");
  params.set("lambda_s", 200.0);  // stiff: the pillar cannot push it all the way
  LbfgsOptimizer opt(params, PluginContext{});
  const auto weak = opt.optimize(*map, initial, OptimizeRequest{Deadline(), 1.0, 1.0});
  const auto strong = opt.optimize(*map, initial, OptimizeRequest{Deadline(), 100.0, 1.0});
  EXPECT_LT(clearance(weak.trajectory, pillar), 0.9);
  EXPECT_GT(clearance(strong.trajectory, pillar), clearance(weak.trajectory, pillar) + 0.05);
}
