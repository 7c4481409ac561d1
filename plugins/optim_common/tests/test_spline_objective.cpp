#include <gtest/gtest.h>

#include <random>

#include "spline_objective.hpp"

using namespace poiplan;
using namespace poiplan::optim;

namespace {
/// Distance to a ball of radius R at c: smooth everywhere outside the centre.
ObstacleTerm ballTerm(const Vec3& c, double R, double d_opt) {
  return [=](std::size_t, const Vec3& q, Vec3* grad) {
    const double d = (q - c).norm() - R;
    if (d >= d_opt) return 0.0;
    *grad += 2.0 * (d - d_opt) * (q - c).normalized();
    return (d - d_opt) * (d - d_opt);
  };
}

BSplineTrajectory wigglyTrajectory(std::uint32_t seed, double dt) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  PointList q;
  for (int i = 0; i < 14; ++i) q.emplace_back(0.5 * i + u(rng), u(rng), 1.0 + u(rng));
  return BSplineTrajectory(q, dt);
}

void expectGradientMatchesFiniteDifferences(const SplineObjective& f, std::vector<double> x) {
  std::vector<double> g(x.size());
  f.evaluate(x.data(), g.data());
  const double h = 1e-6;
  double worst = 0.0, scale = 1e-12;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double x0 = x[k];
    x[k] = x0 + h;
    const double fp = f.evaluate(x.data(), nullptr);
    x[k] = x0 - h;
    const double fm = f.evaluate(x.data(), nullptr);
    x[k] = x0;
    const double fd = (fp - fm) / (2 * h);
    worst = std::max(worst, std::abs(fd - g[k]));
    scale = std::max(scale, std::abs(g[k]));
  }
  EXPECT_LT(worst / scale, 1e-5) << "max |fd - analytic| = " << worst << " (max |g| " << scale << ")";
}
}  // namespace

TEST(SplineObjective, GradientMatchesFiniteDifferencesAllTerms) {
  Vehicle v;
  v.max_vel = 1.0;  // the wiggly curve at dt 0.2 is fast: feasibility terms active
  v.max_acc = 1.0;
  ObjectiveWeights w;
  w.d_opt = 1.0;
  const auto traj = wigglyTrajectory(5, 0.2);
  SplineObjective f(traj, w, v, ballTerm(Vec3(3.0, 0.3, 1.0), 0.3, w.d_opt));
  CostTerms terms;
  const auto x = f.initialVariables();
  f.evaluate(x.data(), nullptr, &terms);
  EXPECT_GT(terms.smoothness, 0.0);
  EXPECT_GT(terms.obstacle, 0.0);
  EXPECT_GT(terms.feasibility, 0.0);
  expectGradientMatchesFiniteDifferences(f, x);
}

TEST(SplineObjective, EachTermAloneMatchesFiniteDifferences) {
  Vehicle v;
  v.max_vel = 1.0;
  v.max_acc = 1.0;
  for (int term = 0; term < 3; ++term) {
    ObjectiveWeights w;
    w.lambda_s = term == 0 ? 1.0 : 0.0;
    w.lambda_o = term == 1 ? 1.0 : 0.0;
    w.lambda_f = term == 2 ? 1.0 : 0.0;
    SplineObjective f(wigglyTrajectory(7 + term, 0.25), w, v, ballTerm(Vec3(2.5, 0, 1), 0.2, 1.0));
    expectGradientMatchesFiniteDifferences(f, f.initialVariables());
  }
}

TEST(SplineObjective, VariablesAreTheInteriorAndBoundariesStay) {
  const auto traj = wigglyTrajectory(1, 0.3);
  SplineObjective f(traj, ObjectiveWeights{}, Vehicle{}, nullptr);
  EXPECT_EQ(f.numVariables(), 3u * (traj.controlPoints().size() - 6));
  auto x = f.initialVariables();
  for (auto& xi : x) xi += 0.7;  // move every free point
  const auto moved = f.trajectory(x.data());
  const State a = traj.startState(), b = moved.startState();
  EXPECT_LT((a.p - b.p).norm(), 1e-12);
  EXPECT_LT((a.v - b.v).norm(), 1e-12);
  EXPECT_LT((a.a - b.a).norm(), 1e-12);
  EXPECT_LT((traj.endState().p - moved.endState().p).norm(), 1e-12);
  EXPECT_LT((traj.endState().v - moved.endState().v).norm(), 1e-12);
  EXPECT_GT((traj.sample(1.0).p - moved.sample(1.0).p).norm(), 0.1);
}

TEST(SplineObjective, ObstacleTermOnlyPenalisesInsideDopt) {
  ObjectiveWeights w;
  w.lambda_s = 0.0;
  w.lambda_f = 0.0;
  PointList q;
  for (int i = 0; i < 8; ++i) q.emplace_back(i, 5.0, 1.0);  // 5 m from the ball at the origin
  SplineObjective far(BSplineTrajectory(q, 0.5), w, Vehicle{}, ballTerm(Vec3::Zero(), 0.5, 1.0));
  const auto x = far.initialVariables();
  EXPECT_DOUBLE_EQ(far.evaluate(x.data(), nullptr), 0.0);
  for (auto& p : q) p.y() = 1.0;  // d = 0.5..: inside d_opt for points near x = 0
  SplineObjective near(BSplineTrajectory(q, 0.5), w, Vehicle{}, ballTerm(Vec3(3, 0, 1), 0.5, 1.0));
  const auto y = near.initialVariables();
  EXPECT_GT(near.evaluate(y.data(), nullptr), 0.0);
}

namespace {
/// Fixed boundary points on the axis y = 0, z = 1; free points scattered 0.5 m
/// around it, so that many leave the box of tightBox() on both sides.
BSplineTrajectory scatteredTrajectory(std::uint32_t seed, double dt) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  PointList q;
  for (int i = 0; i < 14; ++i) {
    const bool fixed = i < 3 || i >= 11;
    q.emplace_back(0.5 * i, fixed ? 0.0 : u(rng), fixed ? 1.0 : 1.0 + u(rng));
  }
  return BSplineTrajectory(q, dt);
}
Box3 tightBox() {
  return Box3(Vec3(0.3, -0.1, 0.9), Vec3(6.0, 0.1, 1.1));
}
}  // namespace

TEST(SplineObjective, WorkspaceTermAloneMatchesFiniteDifferences) {
  ObjectiveWeights w;
  w.lambda_s = 0.0;
  w.lambda_o = 0.0;
  w.lambda_f = 0.0;
  w.lambda_b = 3.0;
  for (std::uint32_t seed : {11u, 12u, 13u}) {
    const SplineObjective f(scatteredTrajectory(seed, 0.25), w, Vehicle{}, nullptr, tightBox());
    const auto x = f.initialVariables();
    CostTerms terms;
    f.evaluate(x.data(), nullptr, &terms);
    EXPECT_GT(terms.feasibility, 0.0) << "seed " << seed << ": no control point outside the box";
    expectGradientMatchesFiniteDifferences(f, x);
  }
}

TEST(SplineObjective, GradientWithEveryTermAndTheWorkspaceMatchesFiniteDifferences) {
  Vehicle v;
  v.max_vel = 1.0;
  v.max_acc = 1.0;
  ObjectiveWeights w;
  w.lambda_b = 10.0;
  const SplineObjective f(scatteredTrajectory(5, 0.2), w, v,
                          ballTerm(Vec3(3.0, 0.3, 1.0), 0.3, 1.0), tightBox());
  CostTerms terms;
  const auto x = f.initialVariables();
  f.evaluate(x.data(), nullptr, &terms);
  EXPECT_GT(terms.obstacle, 0.0);
  expectGradientMatchesFiniteDifferences(f, x);
}

TEST(SplineObjective, WorkspaceTermPenalisesOnlyExcursionsSquared) {
  ObjectiveWeights w;
  w.lambda_s = 0.0;
  w.lambda_o = 0.0;
  w.lambda_f = 0.0;
  w.lambda_b = 2.0;
  PointList q;
  for (int i = 0; i < 10; ++i) q.emplace_back(i, 0.0, 1.0);
  const Box3 box(Vec3(-1, -1, 0.5), Vec3(10, 1, 2.0));
  const SplineObjective f(BSplineTrajectory(q, 0.5), w, Vehicle{}, nullptr, box);
  auto x = f.initialVariables();
  EXPECT_DOUBLE_EQ(f.evaluate(x.data(), nullptr), 0.0);  // all inside
  x[2] = 0.2;                                            // q_3 0.3 m below the floor
  x[3 * 2 + 2] = 2.5;                                    // q_5 0.5 m above the ceiling
  EXPECT_NEAR(f.evaluate(x.data(), nullptr), 2.0 * (0.3 * 0.3 + 0.5 * 0.5), 1e-12);
  // The same term without a box, or with lambda_b = 0: nothing.
  const SplineObjective unbounded(BSplineTrajectory(q, 0.5), w, Vehicle{}, nullptr);
  EXPECT_DOUBLE_EQ(unbounded.evaluate(x.data(), nullptr), 0.0);
  w.lambda_b = 0.0;
  const SplineObjective off(BSplineTrajectory(q, 0.5), w, Vehicle{}, nullptr, box);
  EXPECT_DOUBLE_EQ(off.evaluate(x.data(), nullptr), 0.0);
}

TEST(SplineObjective, WorkspaceIsWidenedToHoldTheFixedBoundaryPoints) {
  // Start and goal at z = 0.05, below a floor at 0.15: the fixed points stay
  // where they are, and a free point at their height is not penalised.
  PointList q;
  for (int i = 0; i < 3; ++i) q.emplace_back(0, 0, 0.05);
  for (int i = 1; i < 6; ++i) q.emplace_back(i, 0, 1.0);
  for (int i = 0; i < 3; ++i) q.emplace_back(6, 0, 0.05);
  const Box3 box(Vec3(-5, -5, 0.15), Vec3(5, 5, 4.85));  // the goal is outside in x too
  // The workspace term alone.
  ObjectiveWeights w;
  w.lambda_s = 0.0;
  w.lambda_o = 0.0;
  w.lambda_f = 0.0;
  const SplineObjective f(BSplineTrajectory(q, 0.5), w, Vehicle{}, nullptr, box);
  ASSERT_TRUE(f.bounds());
  EXPECT_DOUBLE_EQ(f.bounds()->min().z(), 0.05);
  EXPECT_DOUBLE_EQ(f.bounds()->max().x(), 6.0);
  EXPECT_DOUBLE_EQ(f.bounds()->max().z(), 4.85);
  auto x = f.initialVariables();
  x[2] = 0.05;
  EXPECT_DOUBLE_EQ(f.evaluate(x.data(), nullptr), 0.0);
  x[2] = 0.0;
  EXPECT_GT(f.evaluate(x.data(), nullptr), 0.0);
}

TEST(SplineObjective, WorkspaceWeightGrowsWithTheObstacleWeight) {
  ObjectiveWeights w;
  w.lambda_b = 100.0;
  EXPECT_DOUBLE_EQ(scaled(w, OptimizeRequest{Deadline(), 16.0, 1.0}).lambda_b, 1600.0);
  EXPECT_DOUBLE_EQ(scaled(w, OptimizeRequest{Deadline(), 0.5, 10.0}).lambda_b, 100.0);
}

TEST(SplineObjective, AltitudeTermMatchesFiniteDifferencesAndComesFromTheRequest) {
  // scaled() takes the preference from the request (issue 22), only when it is set.
  ObjectiveWeights w;
  OptimizeRequest request;
  EXPECT_DOUBLE_EQ(scaled(w, request).lambda_h, 0.0);
  request.preferred_z = 1.5;
  EXPECT_DOUBLE_EQ(scaled(w, request).lambda_h, 0.0);  // no weight
  request.height_weight = 0.3;
  const ObjectiveWeights h = scaled(w, request);
  EXPECT_DOUBLE_EQ(h.lambda_h, 0.3);
  EXPECT_DOUBLE_EQ(h.preferred_z, 1.5);

  ObjectiveWeights alone;
  alone.lambda_s = alone.lambda_o = alone.lambda_f = alone.lambda_b = 0.0;
  alone.lambda_h = 0.3;
  alone.preferred_z = 1.5;
  const auto traj = wigglyTrajectory(21, 0.25);
  const SplineObjective f(traj, alone, Vehicle{}, nullptr);
  const auto x = f.initialVariables();
  // Against the sum written out: 0.3 * sum over the free control points of (z - 1.5)^2.
  double expected = 0.0;
  const PointList& q = traj.controlPoints();
  for (std::size_t i = 3; i + 3 < q.size(); ++i) expected += 0.3 * (q[i].z() - 1.5) * (q[i].z() - 1.5);
  EXPECT_NEAR(f.evaluate(x.data(), nullptr), expected, 1e-12);
  expectGradientMatchesFiniteDifferences(f, x);
  // With every other term too.
  ObjectiveWeights all;
  all.lambda_h = 0.3;
  all.preferred_z = 1.5;
  Vehicle v;
  v.max_vel = 1.0;
  v.max_acc = 1.0;
  const SplineObjective g(traj, all, v, ballTerm(Vec3(3.0, 0.3, 1.0), 0.3, 1.0));
  expectGradientMatchesFiniteDifferences(g, g.initialVariables());
}
