#include <gtest/gtest.h>

#include "poiplan/bspline_fit.hpp"

using namespace poiplan;

TEST(BSplineFit, KeepsBoundaryStatesExactly) {
  const State a{Vec3(0, 0, 1), Vec3(1, 0.5, 0), Vec3(0.2, -0.1, 0)};
  const State b{Vec3(6, 3, 2), Vec3(0, 0, 0), Vec3(0, 0, 0)};
  PolyTrajectory traj;
  traj.append(PolySegment::minimumJerk(a, b, 4.0));
  const auto fit = fitBSpline(traj, 0.25);
  EXPECT_NEAR(fit.duration(), 4.0, 1e-12);
  EXPECT_NEAR(fit.knotInterval(), 0.25, 1e-12);
  const State s0 = fit.startState(), s1 = fit.endState();
  EXPECT_LT((s0.p - a.p).norm(), 1e-9);
  EXPECT_LT((s0.v - a.v).norm(), 1e-9);
  EXPECT_LT((s0.a - a.a).norm(), 1e-9);
  EXPECT_LT((s1.p - b.p).norm(), 1e-9);
  EXPECT_LT((s1.v - b.v).norm(), 1e-9);
  EXPECT_LT((s1.a - b.a).norm(), 1e-9);
}

TEST(BSplineFit, FollowsTheTrajectoryClosely) {
  // A chain of constant-jerk primitives, as hybrid A* returns.
  PolyTrajectory traj;
  State s{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  const Vec3 jerks[] = {{2, 0, 0}, {0, 1, 0}, {-2, 0, 0}, {0, -1, 0.5}, {0, 0, -0.5}, {1, 1, 0}};
  for (const auto& j : jerks) {
    const auto seg = PolySegment::constantJerk(s, j, 0.5);
    traj.append(seg);
    s = seg.sample(0.5).state();
  }
  const auto fit = fitBSpline(traj, 0.1);
  double worst = 0.0;
  for (double t = 0; t <= traj.duration(); t += 0.01)
    worst = std::max(worst, (fit.sample(t).p - traj.sample(t).p).norm());
  EXPECT_LT(worst, 0.005);  // 5 mm on a 3 s, metre-scale trajectory
  // A coarser knot interval fits less well: the test can tell them apart.
  const auto coarse = fitBSpline(traj, 1.0);
  double worst_coarse = 0.0;
  for (double t = 0; t <= traj.duration(); t += 0.01)
    worst_coarse = std::max(worst_coarse, (coarse.sample(t).p - traj.sample(t).p).norm());
  EXPECT_GT(worst_coarse, worst);
}

TEST(BSplineFit, ShortTrajectoryGetsFourSegments) {
  PolyTrajectory traj;
  traj.append(PolySegment::minimumJerk(State{}, State{Vec3(0.1, 0, 0)}, 0.3));
  const auto fit = fitBSpline(traj, 1.0);
  EXPECT_EQ(fit.controlPoints().size(), 7u);
  EXPECT_LT((fit.endState().p - Vec3(0.1, 0, 0)).norm(), 1e-12);
  EXPECT_THROW(fitBSpline(PolyTrajectory(), 0.1), std::invalid_argument);
}
