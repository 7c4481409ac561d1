#include <gtest/gtest.h>

#include <cmath>

#include "poiplan/search_common/time_parameterization.hpp"
#include "reference_map.hpp"

namespace poiplan::search {
namespace {

using test::ReferenceMap;

std::unique_ptr<ReferenceMap> emptyMap() {
  auto map = std::make_unique<ReferenceMap>(ReferenceMap::Config{0.1, 0.5, 0.0});
  map->reset(Box3(Vec3(0, 0, 0), Vec3(8, 6, 3)));
  return map;
}

double bruteForceClearance(const Vec3& p, const PointList& obstacles) {
  double d = 1e9;
  for (const auto& o : obstacles) d = std::min(d, (p - o).norm());
  return d;
}

void expectFeasible(const PolyTrajectory& traj, const State& start, const State& goal,
                    const DynamicLimits& lim) {
  ASSERT_FALSE(traj.empty());
  const auto s0 = traj.sample(0.0), s1 = traj.sample(traj.duration());
  EXPECT_LT((s0.p - start.p).norm(), 1e-9);
  EXPECT_LT((s0.v - start.v).norm(), 1e-9);
  EXPECT_LT((s0.a - start.a).norm(), 1e-9);
  EXPECT_LT((s1.p - goal.p).norm(), 1e-6);
  EXPECT_LT((s1.v - goal.v).norm(), 1e-6);
  EXPECT_LT((s1.a - goal.a).norm(), 1e-6);
  for (const auto& s : traj.sampleEvery(0.002)) {
    EXPECT_LE(s.v.norm(), lim.max_vel + 1e-6) << s.t;
    EXPECT_LE(s.a.norm(), lim.max_acc + 1e-6) << s.t;
  }
}

TEST(TimeParameterization, StraightPathRestToRestIsExactAndTight) {
  auto map = emptyMap();
  const ClearanceChecker checker(*map, 0.2);
  const DynamicLimits lim{3.0, 2.0};
  const State start{Vec3(1, 3, 1.5), Vec3::Zero(), Vec3::Zero()};
  const State goal{Vec3(7, 3, 1.5), Vec3::Zero(), Vec3::Zero()};
  const auto traj = parameterizePath({start.p, Vec3(4, 3, 1.5), goal.p}, start, goal, lim,
                                     checker, TimeParameterizationConfig{});
  ASSERT_TRUE(traj);
  expectFeasible(*traj, start, goal, lim);
  for (const auto& s : traj->sampleEvery(0.01)) EXPECT_NEAR(s.p.y(), 3.0, 1e-9);
  // A collinear vertex is passed at speed, so the whole motion is faster than stopping there.
  EXPECT_LT(traj->duration(), 2.0 * restToRestDuration(3.0, lim));
}

TEST(TimeParameterization, CornerStaysClearOfAnObstacleAtTheCorner) {
  auto map = emptyMap();
  // A block inside the corner of an L-shaped path.
  const Box3 block(Vec3(4.3, 0.0, 0.0), Vec3(5.0, 2.7, 3.0));
  const PointList pts = map->boxPoints(block);
  map->insertObstacles(pts);
  const ClearanceChecker checker(*map, 0.2);
  const DynamicLimits lim{3.0, 2.0};
  const State start{Vec3(1, 3, 1.5), Vec3::Zero(), Vec3::Zero()};
  const State goal{Vec3(4, 0.5, 1.5), Vec3::Zero(), Vec3::Zero()};
  const PointList path{start.p, Vec3(4.0, 3.0, 1.5), goal.p};
  ASSERT_TRUE(checker.isSegmentFree(path[0], path[1]));
  ASSERT_TRUE(checker.isSegmentFree(path[1], path[2]));
  const auto traj = parameterizePath(path, start, goal, lim, checker, TimeParameterizationConfig{});
  ASSERT_TRUE(traj);
  expectFeasible(*traj, start, goal, lim);
  for (const auto& s : traj->sampleEvery(0.01))
    EXPECT_GE(bruteForceClearance(s.p, pts), 0.2 - 0.5 * std::sqrt(3.0) * 0.1 - 0.025) << s.t;
}

TEST(TimeParameterization, MovingStartAndGoalAreMetExactly) {
  auto map = emptyMap();
  const ClearanceChecker checker(*map, 0.2);
  const DynamicLimits lim{3.0, 2.0};
  const State start{Vec3(1, 3, 1.5), Vec3(1.0, -1.5, 0.3), Vec3(0.5, 0.5, -0.2)};
  const State goal{Vec3(7, 2, 1.0), Vec3(0.5, 0.0, 0.0), Vec3::Zero()};
  const auto traj = parameterizePath({start.p, Vec3(4, 4, 1.5), goal.p}, start, goal, lim, checker,
                                     TimeParameterizationConfig{});
  ASSERT_TRUE(traj);
  expectFeasible(*traj, start, goal, lim);
}

TEST(TimeParameterization, StopsAtVerticesWhenAsked) {
  auto map = emptyMap();
  const ClearanceChecker checker(*map, 0.2);
  const DynamicLimits lim{3.0, 2.0};
  const State start{Vec3(1, 1, 1), Vec3::Zero(), Vec3::Zero()};
  const State goal{Vec3(6, 5, 2), Vec3::Zero(), Vec3::Zero()};
  TimeParameterizationConfig config;
  config.corner_speed_ratio = 0.0;
  const PointList path{start.p, Vec3(5, 1, 1), Vec3(5, 5, 1), goal.p};
  const auto traj = parameterizePath(path, start, goal, lim, checker, config);
  ASSERT_TRUE(traj);
  expectFeasible(*traj, start, goal, lim);
  ASSERT_EQ(traj->segments().size(), 3u);
  EXPECT_LT(traj->segments()[0].sample(traj->segments()[0].duration).v.norm(), 1e-9);
}

TEST(TimeParameterization, ShortcutRemovesVerticesOnlyWhereClear) {
  auto map = emptyMap();
  const Box3 wall(Vec3(3.95, 0.0, 0.0), Vec3(4.05, 4.0, 3.0));
  map->insertBox(wall);
  const ClearanceChecker checker(*map, 0.2);
  // A staircase path around the wall end at y = 4.
  PointList path;
  for (double y = 1.0; y <= 5.0; y += 0.5) path.emplace_back(1.0, y, 1.0);
  for (double x = 1.5; x <= 7.0; x += 0.5) path.emplace_back(x, 5.0, 1.0);
  for (double y = 4.5; y >= 1.0; y -= 0.5) path.emplace_back(7.0, y, 1.0);
  const PointList short_path = shortcutPath(path, checker);
  EXPECT_LT(short_path.size(), path.size() / 3);
  EXPECT_EQ(short_path.front(), path.front());
  EXPECT_EQ(short_path.back(), path.back());
  for (std::size_t i = 0; i + 1 < short_path.size(); ++i)
    EXPECT_TRUE(checker.isSegmentFree(short_path[i], short_path[i + 1]));
}

TEST(TimeParameterization, FailsWithAReasonWhenThePathIsBlocked) {
  auto map = emptyMap();
  map->insertBox(Box3(Vec3(3.95, 0.0, 0.0), Vec3(4.05, 6.0, 3.0)));
  const ClearanceChecker checker(*map, 0.2);
  const State start{Vec3(1, 3, 1.5), Vec3::Zero(), Vec3::Zero()};
  const State goal{Vec3(7, 3, 1.5), Vec3::Zero(), Vec3::Zero()};
  std::string why;
  EXPECT_FALSE(parameterizePath({start.p, goal.p}, start, goal, {3.0, 2.0}, checker,
                                TimeParameterizationConfig{}, &why));
  EXPECT_NE(why.find("not clear"), std::string::npos) << why;
}

}  // namespace
}  // namespace poiplan::search
