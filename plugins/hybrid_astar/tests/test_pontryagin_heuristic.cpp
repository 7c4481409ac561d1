#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "pontryagin_heuristic.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan::hybrid_astar {
namespace {

Vec3 randomVec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

State randomState(std::mt19937& rng, double p, double v, double a) {
  return State{randomVec(rng, p), randomVec(rng, v), randomVec(rng, a)};
}

// Energy of an actual connection: integral of |jerk|^2 by Gauss-Legendre (3 points on each of
// 8 pieces; exact for the quartic |j|^2, independent of the closed form under test).
double numericEnergy(const PolySegment& s) {
  constexpr double kX[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
  constexpr double kW[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  const int pieces = 8;
  const double h = s.duration / pieces;
  double sum = 0.0;
  for (int k = 0; k < pieces; ++k)
    for (int i = 0; i < 3; ++i) sum += kW[i] * s.sample(h * (k + 0.5 * (kX[i] + 1.0))).j.squaredNorm();
  return 0.5 * h * sum;
}

// Independent reference for min_T E(T) + rho T: the positive real eigenvalues of the
// companion matrix of the stationarity sextic.
double companionMinimum(const ConnectionEnergy& e, double rho) {
  const auto q = e.stationarity(rho);
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 1; i < 6; ++i) C(i, i - 1) = 1.0;
  for (int i = 0; i < 6; ++i) C(i, 5) = -q[static_cast<std::size_t>(i)] / q[6];
  const Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(C);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 6; ++i) {
    const auto r = es.eigenvalues()[i];
    if (std::abs(r.imag()) > 1e-7 * std::max(1.0, std::abs(r.real())) || !(r.real() > 0)) continue;
    // Polish the root with Newton on q: eigenvalues of companion matrices are only ~1e-8 accurate.
    double T = r.real();
    for (int it = 0; it < 5; ++it) {
      double f = q[6], d = 6 * q[6];
      for (int k = 5; k >= 0; --k) f = f * T + q[static_cast<std::size_t>(k)];
      for (int k = 5; k >= 1; --k) d = d * T + k * q[static_cast<std::size_t>(k)];
      if (d != 0) T -= f / d;
    }
    best = std::min(best, e(T) + rho * T);
  }
  return best;
}

TEST(PontryaginHeuristic, ClosedFormEnergyEqualsTheEnergyOfTheMinimumJerkConnection) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const State a = randomState(rng, 5, 3, 2), b = randomState(rng, 5, 3, 2);
    const double T = 0.3 + 0.1 * trial;
    const double closed = ConnectionEnergy::between(a, b)(T);
    const double numeric = numericEnergy(PolySegment::minimumJerk(a, b, T));
    EXPECT_NEAR(closed, numeric, 1e-6 * std::max(1.0, numeric)) << trial;
  }
}

TEST(PontryaginHeuristic, Eq10CoefficientsGiveTheSameJerkAsTheQuinticConnection) {
  // Eq. (9)-(10) with the residuals dp, dv, da of docs/searchers.md, against the framework's
  // minimum-jerk segment: the same optimal control.
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    const State a = randomState(rng, 5, 3, 2), b = randomState(rng, 5, 3, 2);
    const double T = 1.0 + 0.2 * trial;
    const PolySegment seg = PolySegment::minimumJerk(a, b, T);
    for (int i = 0; i < 3; ++i) {
      const double dp = b.p[i] - a.p[i] - a.v[i] * T - 0.5 * a.a[i] * T * T;
      const double dv = b.v[i] - a.v[i] - a.a[i] * T;
      const double da = b.a[i] - a.a[i];
      const double T5 = std::pow(T, 5);
      const double alpha = (720 * dp - 360 * T * dv + 60 * T * T * da) / T5;
      const double beta = (-360 * T * dp + 168 * T * T * dv - 24 * T * T * T * da) / T5;
      const double gamma = (60 * T * T * dp - 24 * T * T * T * dv + 3 * std::pow(T, 4) * da) / T5;
      for (double t : {0.0, 0.3 * T, 0.7 * T, T}) {
        const double u = 0.5 * alpha * t * t + beta * t + gamma;
        EXPECT_NEAR(seg.sample(t).j[i], u, 1e-7 * std::max(1.0, std::abs(u)));
      }
    }
  }
}

TEST(PontryaginHeuristic, MinimumAgreesWithCompanionMatrixAndExactRootFinder) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 2000; ++trial) {
    const double rho = trial % 3 == 0 ? 1.0 : (trial % 3 == 1 ? 10.0 : 100.0);
    const State a = randomState(rng, trial % 2 ? 10 : 1, 3, 2);
    const State b = trial % 4 == 0 ? State{randomVec(rng, 10), Vec3::Zero(), Vec3::Zero()}
                                   : randomState(rng, 10, 3, 2);
    const auto e = ConnectionEnergy::between(a, b);
    const double ref = companionMinimum(e, rho);
    const auto fast = pontryaginHeuristic(a, b, rho);
    const auto exact = pontryaginHeuristicExact(a, b, rho);
    EXPECT_NEAR(fast.cost, ref, 1e-9 * ref) << trial;
    EXPECT_NEAR(exact.cost, ref, 1e-9 * ref) << trial;
    EXPECT_NEAR(fast.cost, e(fast.duration) + rho * fast.duration, 1e-9 * fast.cost);
  }
}

TEST(PontryaginHeuristic, NeverOverestimatesTheCostOfActualOptimalConnections) {
  // h against connections that exist: for every duration on a fine grid, the minimum-jerk
  // segment (the optimal control for that duration) costs its jerk energy plus rho T, and h
  // must not exceed any of them; the best of them is h to the grid's resolution.
  std::mt19937 rng(17);
  const double rho = 10.0;
  for (int trial = 0; trial < 60; ++trial) {
    const State a = randomState(rng, 6, 2, 1.5), b = randomState(rng, 6, 2, 1.5);
    const auto h = pontryaginHeuristic(a, b, rho);
    double best = std::numeric_limits<double>::infinity();
    for (double T = 0.2; T < 40.0; T *= 1.03) {
      const double J = numericEnergy(PolySegment::minimumJerk(a, b, T)) + rho * T;
      EXPECT_LE(h.cost, J * (1 + 1e-7)) << trial << " T=" << T;
      best = std::min(best, J);
    }
    EXPECT_LE(best, h.cost * 1.002) << trial;
  }
}

TEST(PontryaginHeuristic, RestToRestHasTheKnownOptimum) {
  // E(T) = 720 L^2 / T^5, so T* = (3600 L^2 / rho)^(1/6).
  const double L = 10.0, rho = 10.0;
  const auto h = pontryaginHeuristic(State{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()},
                                     State{Vec3(L, 0, 0), Vec3::Zero(), Vec3::Zero()}, rho);
  const double T = std::pow(3600.0 * L * L / rho, 1.0 / 6.0);
  EXPECT_NEAR(h.duration, T, 1e-9 * T);
  EXPECT_NEAR(h.cost, 720 * L * L / std::pow(T, 5) + rho * T, 1e-9 * h.cost);
  const auto zero = pontryaginHeuristic(State{}, State{}, rho);
  EXPECT_EQ(zero.cost, 0.0);
}

}  // namespace
}  // namespace poiplan::hybrid_astar
