#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "poiplan/search_common/dynamic_limits.hpp"
#include "poiplan/search_common/time_parameterization.hpp"

namespace poiplan::search {
namespace {

Vec3 randomVec(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}

// Brute-force maxima by dense sampling.
std::pair<double, double> sampledMax(const PolySegment& s) {
  double v = 0.0, a = 0.0;
  const int n = 2000;
  for (int i = 0; i <= n; ++i) {
    const auto x = s.sample(s.duration * i / n);
    v = std::max(v, x.v.norm());
    a = std::max(a, x.a.norm());
  }
  return {v, a};
}

TEST(DynamicLimits, ExactMaximaMatchDenseSamplingOnRandomSegments) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const State s0{randomVec(rng, 5), randomVec(rng, 3), randomVec(rng, 2)};
    const State s1{randomVec(rng, 5), randomVec(rng, 3), randomVec(rng, 2)};
    const double T = 0.5 + (trial % 10) * 0.4;
    const PolySegment seg = trial % 3 == 0 ? PolySegment::constantJerk(s0, randomVec(rng, 4), T)
                                           : PolySegment::minimumJerk(s0, s1, T);
    const auto [v_ref, a_ref] = sampledMax(seg);
    const double v = maxSpeed(seg), a = maxAcceleration(seg);
    // The exact maximum is never below a sample and at most the sampling error above it.
    EXPECT_GE(v, v_ref - 1e-9) << trial;
    EXPECT_GE(a, a_ref - 1e-9) << trial;
    EXPECT_LE(v, v_ref * (1 + 1e-4) + 1e-9) << trial;
    EXPECT_LE(a, a_ref * (1 + 1e-4) + 1e-9) << trial;
  }
}

/// The constant-jerk fast path of maxSpeed (a cubic v.a written out) against dense sampling,
/// with interior maxima (v0 against a strong jerk); sampledMaxNorm is a lower bound of both maxima.
TEST(DynamicLimits, ConstantJerkSpeedAndSampledBoundsMatchDenseSampling) {
  std::mt19937 rng(12);
  int interior = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const State s0{randomVec(rng, 5), randomVec(rng, 3), randomVec(rng, 2)};
    const PolySegment seg = PolySegment::constantJerk(s0, randomVec(rng, 6), 0.2 + 0.001 * trial);
    const auto [v_ref, a_ref] = sampledMax(seg);
    const double v = maxSpeed(seg);
    EXPECT_GE(v, v_ref - 1e-9) << trial;
    EXPECT_LE(v, v_ref * (1 + 1e-4) + 1e-9) << trial;
    const double ends = std::max(seg.sample(0.0).v.norm(), seg.sample(seg.duration).v.norm());
    if (v > ends + 1e-3) ++interior;
    EXPECT_LE(sampledMaxNorm(seg, 1, 4), v + 1e-12) << trial;
    EXPECT_LE(sampledMaxNorm(seg, 2, 4), maxAcceleration(seg) + 1e-12) << trial;
    const PolySegment q = PolySegment::minimumJerk(s0, State{randomVec(rng, 5), randomVec(rng, 3),
                                                             randomVec(rng, 2)}, 0.5 + 0.002 * trial);
    EXPECT_LE(sampledMaxNorm(q, 1, 4), maxSpeed(q) + 1e-12) << trial;
    EXPECT_LE(sampledMaxNorm(q, 2, 4), maxAcceleration(q) + 1e-12) << trial;
  }
  EXPECT_GT(interior, 50);  // the roots of v.a are exercised, not only the ends
}

TEST(DynamicLimits, RestToRestDurationIsTheTightFeasibleOne) {
  const DynamicLimits lim{3.0, 2.0};
  for (double L : {0.05, 0.5, 2.0, 10.0, 40.0}) {
    const State s0{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    const State s1{Vec3(L, 0, 0), Vec3::Zero(), Vec3::Zero()};
    const double T = restToRestDuration(L, lim);
    EXPECT_TRUE(withinLimits(PolySegment::minimumJerk(s0, s1, T), lim)) << L;
    EXPECT_FALSE(withinLimits(PolySegment::minimumJerk(s0, s1, 0.99 * T), lim)) << L;
    const auto scanned = feasibleMinimumJerkDuration(s0, s1, lim, durationLowerBound(s0, s1, lim));
    ASSERT_TRUE(scanned);
    EXPECT_NEAR(*scanned, T, 0.011 * T) << L;
  }
}

TEST(DynamicLimits, FeasibleDurationFromMovingStates) {
  const DynamicLimits lim{3.0, 2.0};
  std::mt19937 rng(5);
  int found = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Vec3 v0 = randomVec(rng, 2.0), a0 = randomVec(rng, 1.0);
    const State s0{Vec3::Zero(), v0, a0};
    const State s1{randomVec(rng, 8.0), Vec3::Zero(), Vec3::Zero()};
    const auto T = feasibleMinimumJerkDuration(s0, s1, lim, durationLowerBound(s0, s1, lim));
    if (!T) continue;
    ++found;
    EXPECT_TRUE(withinLimits(PolySegment::minimumJerk(s0, s1, *T), lim));
    const auto [v, a] = sampledMax(PolySegment::minimumJerk(s0, s1, *T));
    EXPECT_LE(v, lim.max_vel + 1e-6);
    EXPECT_LE(a, lim.max_acc + 1e-6);
  }
  EXPECT_GT(found, 90);
}

}  // namespace
}  // namespace poiplan::search
