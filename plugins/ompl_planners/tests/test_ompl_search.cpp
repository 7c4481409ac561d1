#include <gtest/gtest.h>

#include <cmath>

#include "ompl_search.hpp"
#include "reference_map.hpp"

namespace poiplan::ompl_planners {
namespace {

using test::ReferenceMap;

State rest(const Vec3& p) { return State{p, Vec3::Zero(), Vec3::Zero()}; }

class OmplPlanners : public ::testing::TestWithParam<std::string> {
 protected:
  OmplConfig config() const {
    OmplConfig c;
    c.planner = GetParam();
    c.max_iterations = 1500;
    c.common.time_budget_ms = 0.0;  // iteration counts end the searches, not the clock
    return c;
  }
};

TEST_P(OmplPlanners, DoorInAWallIsDeterministicPerSeed) {
  ReferenceMap map({0.1, 0.5, 0.0});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(6, 4, 2)));
  PointList wall;
  for (const auto& p : map.boxPoints(Box3(Vec3(2.95, 0, 0), Vec3(3.05, 4, 2))))
    if (!(std::abs(p.y() - 2.0) < 0.4 && std::abs(p.z() - 1.0) < 0.4)) wall.push_back(p);
  map.insertObstacles(wall);
  PluginContext ctx;
  ctx.seed = 42;
  const State start = rest(Vec3(1, 1, 0.5)), goal = rest(Vec3(5, 3.2, 1.5));
  OmplSearch a(config(), ctx), b(config(), ctx);
  const SearchResult ra = a.search(map, start, goal, Deadline());
  const SearchResult rb = b.search(map, start, goal, Deadline());
  ASSERT_TRUE(ra.ok()) << ra.message;
  ASSERT_TRUE(rb.ok()) << rb.message;
  ASSERT_EQ(ra.waypoints.size(), rb.waypoints.size());
  for (std::size_t i = 0; i < ra.waypoints.size(); ++i) EXPECT_EQ(ra.waypoints[i], rb.waypoints[i]);
  EXPECT_EQ(ra.trajectory.duration(), rb.trajectory.duration());
  double clearance = 1e9;
  for (const auto& s : ra.trajectory.sampleEvery(0.01)) {
    EXPECT_LE(s.v.norm(), 3.0 + 1e-6);
    EXPECT_LE(s.a.norm(), 2.0 + 1e-6);
    for (const auto& o : wall) clearance = std::min(clearance, (s.p - o).norm());
  }
  EXPECT_GE(clearance, 0.2 - 0.5 * std::sqrt(3.0) * 0.1 - 0.025);
  EXPECT_FALSE(ra.pois.empty());
}

TEST_P(OmplPlanners, UnreachableGoalEndsAtTheDeadline) {
  ReferenceMap map({0.1, 0.5, 0.0});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(4, 2, 1)));
  map.insertBox(Box3(Vec3(1.95, 0, 0), Vec3(2.05, 2, 1)));
  OmplConfig c = config();
  c.max_iterations = 1000000000;
  OmplSearch search(c, PluginContext{});
  // The deadline expires at its 200th poll: OMPL's termination condition must end the
  // planner there, however fast or slow the machine is.
  std::int64_t polls = 0;
  const Deadline deadline = Deadline::when([&] { return ++polls > 200; });
  const SearchResult r =
      search.search(map, rest(Vec3(0.5, 1, 0.5)), rest(Vec3(3.5, 1, 0.5)), deadline);
  EXPECT_EQ(r.status, SearchStatus::kBudgetExceeded) << r.message;
  // Without the deadline the planner would run a billion iterations (the test would time out).
  EXPECT_GT(polls, 200);
  EXPECT_LT(polls, 1000);
}

INSTANTIATE_TEST_SUITE_P(All, OmplPlanners, ::testing::ValuesIn(omplPlannerNames()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(OmplConfig, RejectsAnUnknownPlanner) {
  OmplConfig c;
  c.planner = "PRM";
  EXPECT_THROW(OmplSearch(c, PluginContext{}), ConfigError);
}

}  // namespace
}  // namespace poiplan::ompl_planners
