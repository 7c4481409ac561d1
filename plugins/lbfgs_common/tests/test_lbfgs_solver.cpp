// The native L-BFGS (lbfgs.hpp) against problems whose minima are known: Rosenbrock's valley
// (2-D and the extended n-D form, minimum 0 at (1, ..., 1)) and convex quadratics
// 0.5 x'Ax - b'x with random SPD A (minimum at A^-1 b, solved by Eigen's LLT); its stopping
// rules, its deadline polling, and that it returns the best point it evaluated.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "lbfgs.hpp"

using namespace poiplan;
using namespace poiplan::optim;

namespace {
/// A function from a lambda, recording every value evaluated.
class Recorded final : public LbfgsFunction {
 public:
  using Fn = std::function<double(const double*, double*)>;
  explicit Recorded(Fn fn) : fn_(std::move(fn)) {}
  double evaluate(const double* x, double* g) override {
    const double f = fn_(x, g);
    values.push_back(f);
    return f;
  }
  std::vector<double> values;

 private:
  Fn fn_;
};

/// Extended Rosenbrock: sum over pairs of 100 (x_{2i+1} - x_{2i}^2)^2 + (1 - x_{2i})^2.
double rosenbrock(const double* x, double* g, std::size_t n) {
  double f = 0.0;
  for (std::size_t i = 0; i < n; i += 2) {
    const double a = x[i + 1] - x[i] * x[i], b = 1.0 - x[i];
    f += 100.0 * a * a + b * b;
    g[i] = -400.0 * a * x[i] - 2.0 * b;
    g[i + 1] = 200.0 * a;
  }
  return f;
}

double infNorm(const std::vector<double>& v) {
  double m = 0.0;
  for (double e : v) m = std::max(m, std::abs(e));
  return m;
}

/// Options that leave only the gradient test (and the evaluation cap) to stop the solver.
LbfgsOptions gradientOnly(double gtol) {
  LbfgsOptions o;
  o.ftol_rel = 0.0;
  o.xtol_rel = 0.0;
  o.gtol = gtol;
  o.max_evaluations = 5000;
  return o;
}
}  // namespace

TEST(LbfgsSolver, FindsRosenbrocksMinimumIn2D) {
  std::vector<double> x = {-1.2, 1.0};
  Recorded f([](const double* p, double* g) { return rosenbrock(p, g, 2); });
  LbfgsSolver solver;
  const LbfgsOutcome out = solver.minimise(f, x.data(), 2, gradientOnly(1e-9), Deadline());
  EXPECT_EQ(out.stop, LbfgsStop::kGradient) << toString(out.stop);
  EXPECT_NEAR(x[0], 1.0, 1e-6);
  EXPECT_NEAR(x[1], 1.0, 1e-6);
  EXPECT_LT(out.f, 1e-12);
  // The gradient at the returned point meets the tolerance (|f| < 1 there: absolute).
  std::vector<double> g(2);
  rosenbrock(x.data(), g.data(), 2);
  EXPECT_LE(infNorm(g), 1e-9);
  EXPECT_EQ(out.evaluations, static_cast<int>(f.values.size()));
  EXPECT_GT(out.iterations, 10);  // not by luck: the valley takes dozens of steps
}

TEST(LbfgsSolver, FindsTheExtendedRosenbrocksMinimumWithEveryMemoryLength) {
  const std::size_t n = 20;
  for (int memory : {1, 3, 8, 20}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; i += 2) x[i] = -1.2, x[i + 1] = 1.0;
    Recorded f([n](const double* p, double* g) { return rosenbrock(p, g, n); });
    LbfgsOptions o = gradientOnly(1e-8);
    o.memory = memory;
    LbfgsSolver solver;
    const LbfgsOutcome out = solver.minimise(f, x.data(), n, o, Deadline());
    EXPECT_EQ(out.stop, LbfgsStop::kGradient) << "memory " << memory << ": " << toString(out.stop);
    for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(x[i], 1.0, 1e-5) << "memory " << memory;
    std::vector<double> g(n);
    rosenbrock(x.data(), g.data(), n);
    EXPECT_LE(infNorm(g), 1e-8) << "memory " << memory;
  }
}

// A convex quadratic's minimiser is A^-1 b, and |x - x*| <= |g| / lambda_min(A): the gradient
// test bounds the error, which is checked against the exact solution (and f - f* likewise).
TEST(LbfgsSolver, FindsTheMinimiserOfRandomConvexQuadratics) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 5 + 7 * trial;
    Eigen::MatrixXd m(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) m(i, j) = normal(rng);
    // Eigenvalues from 0.01 to about 100: condition numbers up to 10^4.
    const Eigen::MatrixXd a = m * m.transpose() / n + 0.01 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) b(i) = normal(rng);
    const Eigen::VectorXd exact = a.llt().solve(b);
    const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues()(0);
    Recorded f([&](const double* p, double* g) {
      const Eigen::Map<const Eigen::VectorXd> xv(p, n);
      const Eigen::VectorXd ax = a * xv;
      Eigen::Map<Eigen::VectorXd>(g, n) = ax - b;
      return 0.5 * xv.dot(ax) - b.dot(xv);
    });
    std::vector<double> x(static_cast<std::size_t>(n), 0.0);
    // Reachable by a line search on values: near the minimum f changes by about
    // |g|^2 / lambda_min, which must stay above f's rounding (n terms of |f| ~ 100).
    const double gtol = 1e-6;
    LbfgsSolver solver;
    const LbfgsOutcome out =
        solver.minimise(f, x.data(), x.size(), gradientOnly(gtol), Deadline());
    EXPECT_EQ(out.stop, LbfgsStop::kGradient) << "n " << n << ": " << toString(out.stop);
    const Eigen::Map<const Eigen::VectorXd> xv(x.data(), n);
    const Eigen::VectorXd g = a * xv - b;
    const double f_min = -0.5 * b.dot(exact);
    EXPECT_LE(g.lpNorm<Eigen::Infinity>(), gtol * std::max(1.0, std::abs(out.f))) << "n " << n;
    EXPECT_LE((xv - exact).norm(), g.norm() / lambda_min * (1.0 + 1e-9) + 1e-12) << "n " << n;
    // f - f* = g'A^-1 g / 2 <= |g|^2 / (2 lambda_min), up to f's rounding.
    const double rounding = 1e-12 * std::abs(f_min);
    EXPECT_LE(out.f - f_min, 0.5 * g.squaredNorm() / lambda_min + rounding) << "n " << n;
    EXPECT_GE(out.f - f_min, -rounding) << "n " << n;
  }
}

// NLopt's relative tolerances: with ftol_rel the solver stops at the first step whose change
// of f is below ftol_rel times the mean of |f|, and the last two values it accepted show it.
TEST(LbfgsSolver, StopsByTheRelativeChangeOfF) {
  std::vector<double> x = {-1.2, 1.0};
  Recorded f([](const double* p, double* g) { return rosenbrock(p, g, 2) + 1.0; });
  LbfgsOptions o;
  o.ftol_rel = 1e-3;
  o.xtol_rel = 0.0;
  o.gtol = 0.0;
  o.max_evaluations = 1000;
  LbfgsSolver solver;
  const LbfgsOutcome out = solver.minimise(f, x.data(), 2, o, Deadline());
  ASSERT_EQ(out.stop, LbfgsStop::kFtol);
  // f >= 1 everywhere, so a 1e-3 relative change means f moved by less than about 2e-3 at the
  // end; Rosenbrock's start is at 25.2: the stop came from the rule, well before the minimum.
  EXPECT_LT(out.f, f.values.front());
  EXPECT_GE(out.f, 1.0);
  EXPECT_LT(out.evaluations, 1000);
}

// With a deadline that expires at its (k + 1)-th poll the solver evaluates k + 1 times (the
// first evaluation is not polled for), stops, and returns the best point it evaluated.
TEST(LbfgsSolver, StopsAtItsDeadlineWithTheBestPointEvaluated) {
  for (int k : {0, 1, 3, 7}) {
    std::vector<double> x = {-1.2, 1.0};
    Recorded f([](const double* p, double* g) { return rosenbrock(p, g, 2); });
    LbfgsSolver solver;
    const LbfgsOutcome out =
        solver.minimise(f, x.data(), 2, gradientOnly(1e-9), Deadline::afterChecks(k));
    EXPECT_EQ(out.stop, LbfgsStop::kDeadline) << k;
    EXPECT_EQ(out.evaluations, k + 1);
    ASSERT_EQ(f.values.size(), static_cast<std::size_t>(k + 1));
    const double best = *std::min_element(f.values.begin(), f.values.end());
    EXPECT_EQ(out.f, best);
    std::vector<double> g(2);
    EXPECT_EQ(rosenbrock(x.data(), g.data(), 2), best);
  }
}

TEST(LbfgsSolver, EvaluatesAtMostMaxEvaluationsTimes) {
  for (int cap : {1, 2, 5, 17}) {
    std::vector<double> x = {-1.2, 1.0};
    Recorded f([](const double* p, double* g) { return rosenbrock(p, g, 2); });
    LbfgsOptions o = gradientOnly(1e-12);
    o.max_evaluations = cap;
    LbfgsSolver solver;
    const LbfgsOutcome out = solver.minimise(f, x.data(), 2, o, Deadline());
    EXPECT_EQ(out.stop, LbfgsStop::kMaxEvaluations) << cap;
    EXPECT_EQ(out.evaluations, cap);
    EXPECT_EQ(f.values.size(), static_cast<std::size_t>(cap));
    EXPECT_EQ(out.f, *std::min_element(f.values.begin(), f.values.end()));
  }
}

TEST(LbfgsSolver, AStationaryStartStopsAtOnce) {
  std::vector<double> x = {1.0, 1.0};
  Recorded f([](const double* p, double* g) { return rosenbrock(p, g, 2); });
  LbfgsSolver solver;
  const LbfgsOutcome out = solver.minimise(f, x.data(), 2, LbfgsOptions{}, Deadline());
  EXPECT_EQ(out.stop, LbfgsStop::kGradient);
  EXPECT_EQ(out.evaluations, 1);
  EXPECT_EQ(x[0], 1.0);
  EXPECT_EQ(x[1], 1.0);
}

TEST(LbfgsSolver, ANonFiniteStartIsReported) {
  std::vector<double> x = {0.0};
  Recorded f([](const double*, double* g) {
    g[0] = 0.0;
    return std::numeric_limits<double>::quiet_NaN();
  });
  LbfgsSolver solver;
  const LbfgsOutcome out = solver.minimise(f, x.data(), 1, LbfgsOptions{}, Deadline());
  EXPECT_EQ(out.stop, LbfgsStop::kNotFinite);
  EXPECT_FALSE(converged(out.stop));
  EXPECT_EQ(x[0], 0.0);
}

// Trial points where f is not finite (outside a domain) are backed off from, not taken.
TEST(LbfgsSolver, BacksOffFromPointsWhereFIsNotFinite) {
  // f = -log(1 - x) - 2 x on x < 1, infinite beyond: f' = 1 / (1 - x) - 2, minimum at 0.5.
  // From -5 the slope is gentle and the secant steps overshoot past 1.
  std::vector<double> x = {-5.0};
  int outside = 0;
  Recorded f([&](const double* p, double* g) {
    if (p[0] >= 1.0) {
      ++outside;
      g[0] = 0.0;
      return std::numeric_limits<double>::infinity();
    }
    g[0] = 1.0 / (1.0 - p[0]) - 2.0;
    return -std::log(1.0 - p[0]) - 2.0 * p[0];
  });
  LbfgsSolver solver;
  const LbfgsOutcome out = solver.minimise(f, x.data(), 1, gradientOnly(1e-10), Deadline());
  EXPECT_TRUE(converged(out.stop)) << toString(out.stop);
  EXPECT_NEAR(x[0], 0.5, 1e-8);
  EXPECT_TRUE(std::isfinite(out.f));
  EXPECT_GT(outside, 0);  // the premise: some trial point fell outside
}

// The storage is kept from one solve to the next: a second solve of another size on the
// same solver gives what a fresh solver gives.
TEST(LbfgsSolver, ASolverReusedForAnotherSizeAnswersAsAFreshOne) {
  LbfgsSolver reused;
  for (std::size_t n : {10, 4, 10, 30}) {
    std::vector<double> a(n), b(n);
    for (std::size_t i = 0; i < n; i += 2) a[i] = b[i] = -1.2, a[i + 1] = b[i + 1] = 1.0;
    Recorded fa([n](const double* p, double* g) { return rosenbrock(p, g, n); });
    Recorded fb([n](const double* p, double* g) { return rosenbrock(p, g, n); });
    LbfgsSolver fresh;
    const auto ra = reused.minimise(fa, a.data(), n, gradientOnly(1e-8), Deadline());
    const auto rb = fresh.minimise(fb, b.data(), n, gradientOnly(1e-8), Deadline());
    EXPECT_EQ(ra.evaluations, rb.evaluations) << n;
    EXPECT_EQ(a, b) << n;
  }
}
