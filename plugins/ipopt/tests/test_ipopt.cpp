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
  const auto r = opt.optimizeWith(initial, w, nullptr, Deadline::inMs(5000));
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
  const auto r = opt.optimizeWith(initial, w, ballTerm(ball, 0.3, 1.0), Deadline::inMs(5000));
  EXPECT_NE(r.status, OptimizeStatus::kFailed) << r.stop_reason;
  EXPECT_LT(clearance(initial), 0.0);
  EXPECT_GT(clearance(r.trajectory), 0.8);
  EXPECT_LT(r.final_cost.total(), r.initial_cost.total());
  for (const auto& p : r.trajectory.velocityControlPoints()) EXPECT_LE(p.norm(), 3.0 + 1e-3);
}
