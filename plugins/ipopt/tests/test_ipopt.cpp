#include <gtest/gtest.h>

#include <random>

#include "ipopt_optimizer.hpp"

using namespace poiplan;
using namespace poiplan::optim;

namespace {
ObstacleTerm ballTerm(const Vec3& c, double R, double d_opt) {
  return [=](std::size_t, const Vec3& q, Vec3* grad) {
    const double d = (q - c).norm() - R;
    if (d >= d_opt) return 0.0;
    *grad += 2.0 * (d - d_opt) * (q - c).normalized();
    return (d - d_opt) * (d - d_opt);
  };
}

ParamSet defaults() { return ParamSet::defaults(IpoptOptimizer::schema(), "ipopt"); }

/// A rest-to-rest line with enough time overall, but control points bunched at
/// the start so that the last stretch is too fast.
BSplineTrajectory unevenLine(double length, int points, double dt) {
  PointList q;
  const int m = points - 5;
  for (int i = 0; i < 3; ++i) q.emplace_back(0, 0, 1);
  for (int i = 1; i < m; ++i) q.emplace_back(length * (double(i) / m) * (double(i) / m), 0, 1);
  for (int i = 0; i < 3; ++i) q.emplace_back(length, 0, 1);
  return BSplineTrajectory(q, dt);
}
}  // namespace

TEST(IpoptConstraints, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  PointList q;
  for (int i = 0; i < 11; ++i) q.emplace_back(i + u(rng), u(rng), u(rng));
  const double dt = 0.3;
  const auto layout = ConstraintLayout::of(q.size());
  std::vector<int> rows, cols;
  constraintJacobianStructure(layout, q.size(), &rows, &cols);
  const auto values = constraintJacobianValues(q, dt, layout);
  ASSERT_EQ(values.size(), rows.size());
  const std::size_t nfree = q.size() - 6;
  Eigen::MatrixXd analytic = Eigen::MatrixXd::Zero(static_cast<long>(layout.size()), static_cast<long>(3 * nfree));
  for (std::size_t e = 0; e < values.size(); ++e) analytic(rows[e], cols[e]) += values[e];
  const double h = 1e-6;
  for (std::size_t k = 0; k < nfree; ++k) {
    for (int c = 0; c < 3; ++c) {
      PointList qp = q, qm = q;
      qp[3 + k][c] += h;
      qm[3 + k][c] -= h;
      const auto gp = constraintValues(qp, dt, layout), gm = constraintValues(qm, dt, layout);
      for (std::size_t r = 0; r < gp.size(); ++r) {
        const double fd = (gp[r] - gm[r]) / (2 * h);
        EXPECT_NEAR(analytic(static_cast<long>(r), static_cast<long>(3 * k) + c), fd,
                    1e-4 * std::max(1.0, std::abs(fd)));
      }
    }
  }
}

TEST(IpoptHessian, MatchesFiniteDifferencesOfTheLagrangianGradient) {
  // Without the obstacle term (whose Hessian is Gauss-Newton) everything is exact.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  PointList q;
  for (int i = 0; i < 12; ++i) q.emplace_back(0.6 * i + u(rng), u(rng), 1 + u(rng));
  const BSplineTrajectory traj(q, 0.2);  // fast: feasibility penalties active
  ObjectiveWeights w;
  w.lambda_f = 0.5;
  Vehicle v;
  v.max_vel = 1.5;
  v.max_acc = 1.0;
  const SplineObjective f(traj, w, v, nullptr);
  const auto layout = ConstraintLayout::of(q.size());
  std::vector<double> lambda(layout.size());
  for (auto& l : lambda) l = 0.3 + u(rng);
  const double sigma = 0.7;
  auto x = f.initialVariables();
  const std::size_t n = x.size();
  // Gradient of the Lagrangian, via the objective and the sparse Jacobian.
  std::vector<int> jr, jc;
  constraintJacobianStructure(layout, q.size(), &jr, &jc);
  const auto lagrangianGradient = [&](const std::vector<double>& xv) {
    std::vector<double> g(n);
    f.evaluate(xv.data(), g.data());
    for (auto& gi : g) gi *= sigma;
    const auto jv = constraintJacobianValues(f.controlPoints(xv.data()), 0.2, layout);
    for (std::size_t e = 0; e < jv.size(); ++e) g[static_cast<std::size_t>(jc[e])] += lambda[static_cast<std::size_t>(jr[e])] * jv[e];
    return g;
  };
  std::vector<int> hr, hc;
  hessianStructure(q.size(), &hr, &hc);
  const auto hv = lagrangianHessian(f, x.data(), sigma, lambda.data(), layout, true);
  ASSERT_EQ(hv.size(), hr.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(static_cast<long>(n), static_cast<long>(n));
  for (std::size_t e = 0; e < hv.size(); ++e) {
    EXPECT_GE(hr[e], hc[e]);  // lower triangle
    H(hr[e], hc[e]) += hv[e];
    if (hr[e] != hc[e]) H(hc[e], hr[e]) += hv[e];
  }
  // Gradients reach 1e4 here: a larger step keeps round-off below the tolerance;
  // the pieces are polynomials, so the truncation error stays small.
  const double h = 1e-4;
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    auto xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    const auto gp = lagrangianGradient(xp), gm = lagrangianGradient(xm);
    for (std::size_t r = 0; r < n; ++r) {
      const double fd = (gp[r] - gm[r]) / (2 * h);
      worst = std::max(worst, std::abs(fd - H(static_cast<long>(r), static_cast<long>(k))) /
                                  std::max(1.0, std::abs(fd)));
    }
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(IpoptOptimizer, StopsAtItsDeadline) {
  Vehicle v;
  PluginContext ctx;
  ctx.vehicle = v;
  IpoptOptimizer opt(defaults(), ctx);
  const auto initial = unevenLine(8.0, 14, 0.5);
  ObjectiveWeights w;
  w.lambda_f = 0.0;
  // Ipopt polls the deadline once per iteration; this one expires at the third poll, so the
  // solve ends there however fast the machine is (it needs more iterations to converge).
  const auto r = opt.optimizeWith(initial, w, nullptr, Deadline::afterChecks(2));
  EXPECT_EQ(r.status, OptimizeStatus::kBudgetExceeded) << r.stop_reason;
  EXPECT_LE(r.iterations, 3);
}

TEST(IpoptOptimizer, SolutionSatisfiesTheLimits) {
  Vehicle v;  // 3 m/s, 2 m/s^2
  PluginContext ctx;
  ctx.vehicle = v;
  IpoptOptimizer opt(defaults(), ctx);
  const auto initial = unevenLine(8.0, 14, 0.5);  // 5.5 s for 8 m: feasible
  double vmax0 = 0;
  for (const auto& p : initial.velocityControlPoints()) vmax0 = std::max(vmax0, p.norm());
  ASSERT_GT(vmax0, v.max_vel);  // the start breaks the limit, so the test can fail
  ObjectiveWeights w;
  w.lambda_f = 0.0;  // constraints only
  const auto r = opt.optimizeWith(initial, w, nullptr, Deadline());
  EXPECT_EQ(r.status, OptimizeStatus::kConverged) << r.stop_reason;
  for (const auto& p : r.trajectory.velocityControlPoints()) EXPECT_LE(p.norm(), v.max_vel + 1e-3);
  for (const auto& p : r.trajectory.accelerationControlPoints()) EXPECT_LE(p.norm(), v.max_acc + 1e-3);
  for (const auto& s : r.trajectory.sampleEvery(0.01)) {
    EXPECT_LE(s.v.norm(), v.max_vel + 1e-3);
    EXPECT_LE(s.a.norm(), v.max_acc + 1e-3);
  }
  EXPECT_LT((r.trajectory.endState().p - Vec3(8, 0, 1)).norm(), 1e-9);
}

TEST(IpoptOptimizer, PushesAwayFromAnObstacleWithinLimits) {
  PluginContext ctx;
  IpoptOptimizer opt(defaults(), ctx);
  PointList q;
  for (int i = 0; i < 3; ++i) q.emplace_back(0, 0, 1);
  for (int i = 1; i < 20; ++i) q.emplace_back(0.5 * i, 0, 1);
  for (int i = 0; i < 3; ++i) q.emplace_back(10, 0, 1);
  const BSplineTrajectory initial(q, 0.3);
  const Vec3 ball(5, 0.2, 1);
  const auto clearance = [&](const BSplineTrajectory& t) {
    double m = 1e9;
    for (const auto& s : t.sampleEvery(0.01)) m = std::min(m, (s.p - ball).norm() - 0.3);
    return m;
  };
  ObjectiveWeights w;
  const auto r = opt.optimizeWith(initial, w, ballTerm(ball, 0.3, 1.0), Deadline());
  EXPECT_NE(r.status, OptimizeStatus::kFailed) << r.stop_reason;
  EXPECT_LT(clearance(initial), 0.0);
  EXPECT_GT(clearance(r.trajectory), 0.8);
  EXPECT_LT(r.final_cost.total(), r.initial_cost.total());
  for (const auto& p : r.trajectory.velocityControlPoints()) EXPECT_LE(p.norm(), 3.0 + 1e-3);
}

namespace {
/// Rest to rest along x at height z, 10 m in 0.3 s knots.
BSplineTrajectory lineAt(double z) {
  PointList q;
  for (int i = 0; i < 3; ++i) q.emplace_back(0, 0, z);
  for (int i = 1; i < 20; ++i) q.emplace_back(0.5 * i, 0, z);
  for (int i = 0; i < 3; ++i) q.emplace_back(10, 0, z);
  return BSplineTrajectory(q, 0.3);
}
}  // namespace

// A ball above the line pushes it down; the workspace box becomes hard bounds.
TEST(IpoptOptimizer, SolutionMeetsTheWorkspaceBounds) {
  IpoptOptimizer opt(defaults(), PluginContext{});
  const auto initial = lineAt(1.0);
  const Vec3 ball(5, 0, 1.6);  // 0.1 m above the line; d_opt 1 wants z <= 0.1 under it
  ObjectiveWeights w;
  w.lambda_o = 10.0;
  const Box3 box(Vec3(-1, -5, 0.3), Vec3(11, 5, 2.5));
  const auto bounded =
      opt.optimizeWith(initial, w, ballTerm(ball, 0.5, 1.0), Deadline(), box);
  const auto unbounded =
      opt.optimizeWith(initial, w, ballTerm(ball, 0.5, 1.0), Deadline());
  EXPECT_NE(bounded.status, OptimizeStatus::kFailed) << bounded.stop_reason;
  double unbounded_min = 1e9;
  for (const auto& q : unbounded.trajectory.controlPoints())
    unbounded_min = std::min(unbounded_min, q.z());
  EXPECT_LT(unbounded_min, 0.3 - 0.05);  // without the bounds it goes below
  const auto& q = bounded.trajectory.controlPoints();
  double bounded_min = 1e9;
  for (std::size_t i = 3; i + 3 < q.size(); ++i) {
    EXPECT_TRUE(box.contains(q[i]) || box.exteriorDistance(q[i]) < 1e-6)
        << "q_" << i << " = " << q[i].transpose();
    bounded_min = std::min(bounded_min, q[i].z());
  }
  EXPECT_LT(bounded_min, 0.35);  // pushed against the floor, not left alone
  for (const auto& s : bounded.trajectory.sampleEvery(0.01)) EXPECT_GE(s.p.z(), 0.3 - 1e-6);
}

TEST(IpoptOptimizer, BoundaryStatesOutsideTheWorkspaceKeepItFeasible) {
  IpoptOptimizer opt(defaults(), PluginContext{});
  const auto initial = lineAt(0.1);  // start and goal below the floor of the box
  const Box3 box(Vec3(-1, -5, 0.3), Vec3(11, 5, 2.5));
  const auto r = opt.optimizeWith(initial, ObjectiveWeights{}, nullptr, Deadline(), box);
  EXPECT_EQ(r.status, OptimizeStatus::kConverged) << r.stop_reason;
  EXPECT_LT((r.trajectory.startState().p - Vec3(0, 0, 0.1)).norm(), 1e-12);
  EXPECT_LT((r.trajectory.endState().p - Vec3(10, 0, 0.1)).norm(), 1e-12);
  for (const auto& q : r.trajectory.controlPoints()) EXPECT_GE(q.z(), 0.1 - 1e-6);
}

TEST(IpoptHessian, WorkspacePenaltyIsExact) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  PointList q;  // fixed points on the axis (inside the box), free ones scattered
  for (int i = 0; i < 12; ++i) {
    const bool fixed = i < 3 || i >= 9;
    q.emplace_back(0.6 * i, fixed ? 0.0 : u(rng), fixed ? 1.0 : 1.0 + u(rng));
  }
  ObjectiveWeights w;
  w.lambda_s = 0.0;
  w.lambda_o = 0.0;
  w.lambda_f = 0.0;
  w.lambda_b = 5.0;
  const Box3 box(Vec3(0.5, -0.2, 0.8), Vec3(6.0, 0.2, 1.2));
  const SplineObjective f(BSplineTrajectory(q, 0.3), w, Vehicle{}, nullptr, box);
  const auto layout = ConstraintLayout::of(q.size());
  const std::vector<double> lambda(layout.size(), 0.0);
  const auto x = f.initialVariables();
  const std::size_t n = x.size();
  std::vector<int> hr, hc;
  hessianStructure(q.size(), &hr, &hc);
  const auto hv = lagrangianHessian(f, x.data(), 1.0, lambda.data(), layout, true);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(static_cast<long>(n), static_cast<long>(n));
  for (std::size_t e = 0; e < hv.size(); ++e) {
    H(hr[e], hc[e]) += hv[e];
    if (hr[e] != hc[e]) H(hc[e], hr[e]) += hv[e];
  }
  // The penalty is separable: 2 lambda_b on the diagonal of every coordinate outside.
  ASSERT_TRUE(f.bounds());
  const Box3 b = *f.bounds();  // widened by the fixed points
  int outside = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double v = x[k];
    const int c = static_cast<int>(k % 3);
    const bool out = v < b.min()[c] || v > b.max()[c];
    outside += out ? 1 : 0;
    EXPECT_DOUBLE_EQ(H(static_cast<long>(k), static_cast<long>(k)), out ? 10.0 : 0.0) << k;
  }
  EXPECT_GT(outside, 2);
  EXPECT_DOUBLE_EQ(H.norm(), std::sqrt(100.0 * outside));
}
