#include <gtest/gtest.h>

#include "lbfgs_optimizer.hpp"
#include "poiplan/bspline_fit.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::optim;

/// Every test runs with both backends (parameter `backend`).
class LbfgsBackends : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Both, LbfgsBackends, ::testing::Values("native", "nlopt"));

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
/// The plugin's defaults with the backend under test (both run every test below).
ParamSet paramsWith(const std::string& backend) {
  auto p = ParamSet::defaults(LbfgsOptimizer::schema(), "lbfgs");
  p.set("backend", backend);
  return p;
}
double clearance(const Trajectory& t, const PointList& obstacles) {
  double m = 1e9;
  for (const auto& s : t.sampleEvery(0.01))
    for (const auto& o : obstacles) m = std::min(m, (s.p - o).norm());
  return m;
}
}  // namespace

TEST_P(LbfgsBackends, ReachesTheClearanceTargetWhereThereIsRoom) {
  auto registry = test::testRegistry();
  PointList pillar;
  auto map = pillarMap(*registry, &pillar);
  PolyTrajectory line;
  line.append(PolySegment::minimumJerk(State{Vec3(0, 0, 1.5)}, State{Vec3(10, 0, 1.5)}, 7.0));
  // Knots 0.2 s apart at about 2.5 m/s: the planner's default control point spacing (0.5 m).
  const auto initial = fitBSpline(line, 0.2);
  LbfgsOptimizer opt(paramsWith(GetParam()), PluginContext{});
  const double before = clearance(initial, pillar);
  ASSERT_LT(before, 0.5);
  const auto r = opt.optimize(*map, initial, OptimizeRequest{Deadline(), 1.0, 1.0});
  EXPECT_NE(r.status, OptimizeStatus::kFailed) << r.stop_reason;
  // Voxel centres are the obstacle points; the map's distance is to them too.
  EXPECT_GT(clearance(r.trajectory, pillar), 0.9 * 1.0) << r.stop_reason;
  EXPECT_LT(r.final_cost.total(), r.initial_cost.total());
  EXPECT_LT((r.trajectory.startState().p - initial.startState().p).norm(), 1e-12);
  EXPECT_LT((r.trajectory.endState().p - initial.endState().p).norm(), 1e-12);
}

TEST_P(LbfgsBackends, StopsAtItsDeadline) {
  auto registry = test::testRegistry();
  PointList pillar;
  auto map = pillarMap(*registry, &pillar);
  PolyTrajectory line;
  line.append(PolySegment::minimumJerk(State{Vec3(0, 0, 1.5)}, State{Vec3(10, 0, 1.5)}, 7.0));
  const auto initial = fitBSpline(line, 0.2);
  LbfgsOptimizer opt(paramsWith(GetParam()), PluginContext{});
  // Expires at its fourth poll: a deadline independent of the machine's speed. The solver
  // needs far more than four evaluations here (the first test above), so only the deadline
  // can stop it this early.
  const auto r = opt.optimize(*map, initial, OptimizeRequest{Deadline::afterChecks(3), 1.0, 1.0});
  EXPECT_EQ(r.status, OptimizeStatus::kBudgetExceeded) << r.stop_reason;
  EXPECT_EQ(r.evaluations, 4);
  // What it returns is still a trajectory with the fixed ends.
  EXPECT_LT((r.trajectory.startState().p - initial.startState().p).norm(), 1e-12);
  EXPECT_LT((r.trajectory.endState().p - initial.endState().p).norm(), 1e-12);
}

TEST_P(LbfgsBackends, LargerObstacleWeightScaleNeverLowersClearance) {
  auto registry = test::testRegistry();
  PointList pillar;
  auto map = pillarMap(*registry, &pillar);
  PolyTrajectory line;
  line.append(PolySegment::minimumJerk(State{Vec3(0, 0, 1.5)}, State{Vec3(10, 0, 1.5)}, 7.0));
  const auto initial = fitBSpline(line, 0.2);
  auto params = paramsWith(GetParam());
  params.set("lambda_s", 200.0);  // stiff: the pillar cannot push it all the way
  LbfgsOptimizer opt(params, PluginContext{});
  const auto weak = opt.optimize(*map, initial, OptimizeRequest{Deadline(), 1.0, 1.0});
  const auto strong = opt.optimize(*map, initial, OptimizeRequest{Deadline(), 100.0, 1.0});
  EXPECT_LT(clearance(weak.trajectory, pillar), 0.9);
  EXPECT_GT(clearance(strong.trajectory, pillar), clearance(weak.trajectory, pillar) + 0.05);
}

namespace {
/// A 1 m wide slab over the whole width of the test map at z 1.0..1.2 around
/// x = 5: below it the distance field points straight down.
PluginPtr<Map> slabMap(PluginRegistry& registry) {
  const auto& info = registry.find(PluginKind::kMap, "test_map");
  auto map = registry.makeMap("test_map", ParamSet::defaults(info.descriptor.schema, "m"), {});
  map->reset(Box3(Vec3(-1, -5, 0), Vec3(11, 5, 3)));
  PointList slab;
  for (double x = 4.55; x < 5.5; x += 0.1)
    for (double y = -4.95; y < 5.0; y += 0.1)
      for (double z = 1.05; z < 1.2; z += 0.1) slab.emplace_back(x, y, z);
  map->insertObstacles(slab);
  return map;
}
double lowestZ(const BSplineTrajectory& t) {
  double z = 1e9;
  for (const auto& s : t.sampleEvery(0.01)) z = std::min(z, s.p.z());
  return z;
}
}  // namespace

// The slab pushes a line at z = 0.5 (0.5 m under it, d_opt 1 m) towards the
// floor; the workspace box (the map shrunk by a 0.15 m body) stops it there.
TEST_P(LbfgsBackends, WorkspaceBoundKeepsTheTrajectoryAboveTheFloor) {
  auto registry = test::testRegistry();
  auto map = slabMap(*registry);
  PolyTrajectory line;
  line.append(PolySegment::minimumJerk(State{Vec3(0, 0, 0.5)}, State{Vec3(10, 0, 0.5)}, 7.0));
  const auto initial = fitBSpline(line, 0.2);
  const Box3 box(Vec3(-0.85, -4.85, 0.15), Vec3(10.85, 4.85, 2.85));
  auto params = paramsWith(GetParam());
  params.set("lambda_o", 10.0);  // a strong push, as after safety retries
  LbfgsOptimizer opt(params, PluginContext{});
  const auto bounded = opt.optimize(*map, initial, OptimizeRequest{Deadline(), 1.0, 1.0, box});
  const auto unbounded = opt.optimize(*map, initial, OptimizeRequest{Deadline(), 1.0, 1.0});
  params.set("lambda_b", 0.0);
  LbfgsOptimizer off(params, PluginContext{});
  const auto disabled = off.optimize(*map, initial, OptimizeRequest{Deadline(), 1.0, 1.0, box});
  EXPECT_NE(bounded.status, OptimizeStatus::kFailed) << bounded.stop_reason;
  // Without the bound the slab pushes the curve below the box (even below z = 0).
  EXPECT_LT(lowestZ(unbounded.trajectory), 0.15 - 0.05);
  EXPECT_LT(lowestZ(disabled.trajectory), 0.15 - 0.05);
  // With it, every control point and so the curve stays above the floor (a
  // penalty: within a few millimetres of it), and it is still pushed down.
  for (const auto& q : bounded.trajectory.controlPoints()) EXPECT_GE(q.z(), 0.15 - 0.005);
  EXPECT_GE(lowestZ(bounded.trajectory), 0.15 - 0.005);
  EXPECT_LT(lowestZ(bounded.trajectory), 0.3);
  EXPECT_LT((bounded.trajectory.endState().p - initial.endState().p).norm(), 1e-12);
}

// The native solver against NLopt's on the pillar problem, with the same stopping rules: both
// run to the 200 evaluations here (the valley along the pillar is flat), and the native one
// ends within a few per cent of NLopt's cost (2 % above it to 10 % below, by scale).
TEST(LbfgsOptimizer, NativeReachesNloptsCostOnThePillar) {
  auto registry = test::testRegistry();
  PointList pillar;
  auto map = pillarMap(*registry, &pillar);
  PolyTrajectory line;
  line.append(PolySegment::minimumJerk(State{Vec3(0, 0, 1.5)}, State{Vec3(10, 0, 1.5)}, 7.0));
  const auto initial = fitBSpline(line, 0.2);
  LbfgsOptimizer native(paramsWith("native"), PluginContext{});
  LbfgsOptimizer nlopt(paramsWith("nlopt"), PluginContext{});
  for (double scale : {1.0, 4.0, 16.0}) {
    const OptimizeRequest request{Deadline(), scale, 1.0};
    const auto a = native.optimize(*map, initial, request);
    const auto b = nlopt.optimize(*map, initial, request);
    EXPECT_NE(a.status, OptimizeStatus::kFailed) << a.stop_reason;
    EXPECT_DOUBLE_EQ(a.initial_cost.total(), b.initial_cost.total());
    EXPECT_LT(a.final_cost.total(), 1.05 * b.final_cost.total()) << "scale " << scale;
    EXPECT_LT(a.final_cost.total(), 0.1 * a.initial_cost.total()) << "scale " << scale;
    EXPECT_GT(clearance(a.trajectory, pillar), 0.9) << "scale " << scale;
  }
}
