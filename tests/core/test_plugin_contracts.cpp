// The host's contract checks on plugin results (plugin_contracts.hpp), at their tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "poiplan/bspline_fit.hpp"
#include "poiplan/plugin_contracts.hpp"

using namespace poiplan;
using namespace poiplan::contracts;

namespace {
SearchResult line(const State& a, const State& b) {
  SearchResult r;
  r.status = SearchStatus::kSuccess;
  r.trajectory.append(PolySegment::minimumJerk(a, b, 4.0));
  return r;
}
}  // namespace

TEST(PluginContracts, SearchResultEndsWithinTheTolerance) {
  const State start{Vec3(0, 0, 1)}, goal{Vec3(6, 0, 1)};
  EXPECT_EQ(checkSearchResult(line(start, goal), start, goal), "");
  // Just inside and just outside the position tolerance, at either end.
  const Vec3 in(0.9 * kEndPositionTol, 0, 0), out(1.1 * kEndPositionTol, 0, 0);
  EXPECT_EQ(checkSearchResult(line(State{start.p + in}, goal), start, goal), "");
  EXPECT_NE(checkSearchResult(line(State{start.p + out}, goal), start, goal).find("it starts at"),
            std::string::npos);
  EXPECT_NE(checkSearchResult(line(start, State{goal.p + out}), start, goal).find("it ends at"),
            std::string::npos);
  // A moving start must be met in velocity too.
  const State moving{start.p, Vec3(1, 0, 0)};
  EXPECT_NE(checkSearchResult(line(start, goal), moving, goal).find("start velocity"),
            std::string::npos);
  EXPECT_EQ(checkSearchResult(line(moving, goal), moving, goal), "");
}

TEST(PluginContracts, EmptyOrNonFiniteSearchTrajectoriesAreRefused) {
  const State start{Vec3(0, 0, 1)}, goal{Vec3(6, 0, 1)};
  SearchResult empty;
  empty.status = SearchStatus::kSuccess;
  EXPECT_NE(checkSearchResult(empty, start, goal).find("empty"), std::string::npos);
  SearchResult nan = line(start, goal);
  nan.trajectory.append(PolySegment::minimumJerk(goal, State{Vec3::Constant(NAN)}, 1.0));
  EXPECT_NE(checkSearchResult(nan, start, goal).find("not finite"), std::string::npos);
}

TEST(PluginContracts, OptimizerKeepsTheFixedControlPoints) {
  const State start{Vec3(0, 0, 1)}, goal{Vec3(6, 0, 1)};
  const BSplineTrajectory input = fitBSpline(line(start, goal).trajectory, 0.3);
  OptimizeResult same;
  same.trajectory = input;
  EXPECT_EQ(checkOptimizeResult(same, input), "");
  PointList q = input.controlPoints();
  // Interior points may move freely; the first and last three may not.
  q[q.size() / 2] += Vec3(0, 1, 0);
  OptimizeResult interior;
  interior.trajectory = BSplineTrajectory(q, input.knotInterval());
  EXPECT_EQ(checkOptimizeResult(interior, input), "");
  for (std::size_t k : {std::size_t{0}, std::size_t{2}, q.size() - 3, q.size() - 1}) {
    PointList moved = input.controlPoints();
    moved[k] += Vec3(0, 10 * kFixedControlPointTol, 0);
    OptimizeResult r;
    r.trajectory = BSplineTrajectory(moved, input.knotInterval());
    EXPECT_NE(checkOptimizeResult(r, input).find("fixed control point " + std::to_string(k)),
              std::string::npos) << k;
  }
  OptimizeResult empty;
  EXPECT_NE(checkOptimizeResult(empty, input).find("0 control points"), std::string::npos);
  PointList bad = input.controlPoints();
  bad[4] = Vec3::Constant(NAN);
  OptimizeResult nan;
  nan.trajectory = BSplineTrajectory(bad, input.knotInterval());
  EXPECT_NE(checkOptimizeResult(nan, input).find("control point 4 is not finite"), std::string::npos);
}

TEST(PluginContracts, PunctualityAllowsTheBudgetTwiceOrTheGrace) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(checkPunctuality(1e9, inf), "");  // no end time: never late
  EXPECT_EQ(checkPunctuality(10.0 + kLateGraceMs, 10.0), "");
  EXPECT_NE(checkPunctuality(10.0 + kLateGraceMs + 1.0, 10.0), "");
  EXPECT_EQ(checkPunctuality(4000.0, 2000.0), "");
  EXPECT_NE(checkPunctuality(4001.0, 2000.0).find("left on its deadline"), std::string::npos);
  // Measured times to a tenth of a millisecond (issue 25: "5004.621079 ms").
  EXPECT_EQ(checkPunctuality(5004.621079, 2000.0),
            "it took 5004.6 ms with 2000 ms left on its deadline (allowed 4000 ms)");
}

TEST(MapContractChecks, DistanceAnswers) {
  const Vec3 p(1, 2, 3);
  EXPECT_EQ(checkDistance(DistanceResult{}, p), "");  // invalid: nothing promised
  EXPECT_EQ(checkDistance({0.4, Vec3::UnitX(), true, DistanceSource::kLongTerm}, p), "");
  EXPECT_EQ(checkDistance({0.4, Vec3(1.2, 0.9, 0.0), true, DistanceSource::kField}, p), "");
  EXPECT_EQ(checkDistance({0.4, Vec3(4.0, 0.0, 0.0), true, DistanceSource::kBlended}, p), "");
  EXPECT_NE(checkDistance({NAN, Vec3::UnitX(), true, DistanceSource::kField}, p).find("not finite"),
            std::string::npos);
  EXPECT_NE(checkDistance({0.4, Vec3(NAN, 0, 0), true, DistanceSource::kBlended}, p).find("gradient"),
            std::string::npos);
  EXPECT_NE(checkDistance({0.4, Vec3(0.9, 0, 0), true, DistanceSource::kShortTerm}, p).find("unit"),
            std::string::npos);
  EXPECT_EQ(checkDistance({0.4, Vec3(1.0005, 0, 0), true, DistanceSource::kShortTerm}, p), "");
  EXPECT_NE(checkDistance({0.4, Vec3(1.2, 1.2, 1.2), true, DistanceSource::kField}, p).find("sqrt(3)"),
            std::string::npos);
}

TEST(MapContractChecks, ClosestObstacleAnswers) {
  const Box3 bounds(Vec3(0, 0, 0), Vec3(4, 4, 2));
  const Vec3 p(1, 1, 1);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(checkClosestObstacle(std::nullopt, p, 0.5, 0.1, bounds), "");
  EXPECT_EQ(checkClosestObstacle(Vec3(1.4, 1, 1), p, 0.5, 0.1, bounds), "");
  EXPECT_EQ(checkClosestObstacle(Vec3(3.9, 3.9, 1.9), p, inf, 0.1, bounds), "");
  EXPECT_NE(checkClosestObstacle(Vec3(1.7, 1, 1), p, 0.5, 0.1, bounds).find("beyond the radius"),
            std::string::npos);
  EXPECT_NE(checkClosestObstacle(Vec3(9, 1, 1), p, inf, 0.1, bounds).find("outside the map"),
            std::string::npos);
  EXPECT_NE(checkClosestObstacle(Vec3(NAN, 1, 1), p, inf, 0.1, bounds).find("not finite"),
            std::string::npos);
}

TEST(PluginCallScope, NamesTheInnermostCallAndRestoresTheOuter) {
  EXPECT_STREQ(currentPluginCall(), "");
  {
    const PluginCallScope outer("searcher 'a' in search()");
    EXPECT_STREQ(currentPluginCall(), "searcher 'a' in search()");
    {
      const PluginCallScope inner(std::string(400, 'x'));
      EXPECT_EQ(std::string(currentPluginCall()), std::string(255, 'x'));  // cut, terminated
    }
    EXPECT_STREQ(currentPluginCall(), "searcher 'a' in search()");
  }
  EXPECT_STREQ(currentPluginCall(), "");
}
