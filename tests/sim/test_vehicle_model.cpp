// The heading filter and the quadrotor model (sim/vehicle_model.hpp): limits by brute force over
// every step, against the time-optimal bound, and the model's response to the reference that
// crashed a controller (issue 22) beside the filtered one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "poiplan/sim/vehicle_model.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(WrapAngle, MapsIntoTheHalfOpenCircle) {
  for (double a = -20.0; a <= 20.0; a += 0.37) {
    const double w = wrapAngle(a);
    EXPECT_GT(w, -kPi - 1e-12);
    EXPECT_LE(w, kPi + 1e-12);
    EXPECT_NEAR(std::remainder(w - a, 2.0 * kPi), 0.0, 1e-9) << a;
  }
  EXPECT_NEAR(wrapAngle(kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-12);
}

/// Time-optimal rest-to-rest turn by `e` with rate and acceleration limits.
double optimalTurnTime(double e, double w, double a) {
  e = std::abs(e);
  return e < w * w / a ? 2.0 * std::sqrt(e / a) : e / w + w / a;
}

TEST(YawReference, KeepsItsLimitsAndTurnsTheShortWayAboutAsFastAsTheyAllow) {
  const YawLimits limits;  // pi rad/s, 3 pi rad/s^2
  const double dt = 0.01;
  for (const double from : {0.0, 3.0, -3.0, 1.0}) {
    for (const double to : {-2.15, 3.1, -3.1, 0.5, 1.0}) {
      YawReference yaw(limits);
      yaw.reset(from);
      const Vec3 v(std::cos(to), std::sin(to), 0.0);
      const double e = wrapAngle(to - from);
      double prev_yaw = yaw.yaw(), prev_rate = 0.0, reached = -1.0;
      for (int k = 1; k <= 500; ++k) {
        yaw.update(dt, v);
        const double step = wrapAngle(yaw.yaw() - prev_yaw);
        ASSERT_LE(std::abs(step), limits.max_rate * dt + 1e-9) << from << " -> " << to;
        ASSERT_LE(std::abs(yaw.rate()), limits.max_rate + 1e-9);
        ASSERT_LE(std::abs(yaw.rate() - prev_rate), limits.max_acc * dt + 1e-9);
        // The short way: it never turns against the error's sign.
        // (The discrete stop may pass the target by less than one step's change of rate.)
        if (std::abs(e) > 1e-9) {
          ASSERT_GE(step * e, -limits.max_acc * dt * dt) << from << " -> " << to;
        }
        if (reached < 0.0 && std::abs(wrapAngle(yaw.yaw() - to)) < 1e-3) reached = k * dt;
        prev_yaw = yaw.yaw();
        prev_rate = yaw.rate();
      }
      EXPECT_NEAR(wrapAngle(yaw.yaw() - to), 0.0, 1e-6) << from << " -> " << to;
      EXPECT_NEAR(yaw.rate(), 0.0, 1e-6);
      if (std::abs(e) > 1e-3) {
        const double bound = optimalTurnTime(e, limits.max_rate, limits.max_acc);
        EXPECT_GE(reached, bound - 3 * dt) << from << " -> " << to;
        EXPECT_LE(reached, 1.15 * bound + 5 * dt) << from << " -> " << to;
      }
    }
  }
}

TEST(YawReference, HoldsItsHeadingWhenSlowAndStepsWithoutLimits) {
  YawReference held;
  held.reset(0.7);
  for (int k = 0; k < 100; ++k) held.update(0.01, Vec3(0.05, -0.05, 1.0));  // slow sideways, climbing
  EXPECT_NEAR(held.yaw(), 0.7, 1e-12);

  YawReference unlimited(YawLimits{0.0, 0.0, 0.1});
  unlimited.reset(0.0);
  unlimited.update(0.02, Vec3(std::cos(-2.15), std::sin(-2.15), 0.0));
  EXPECT_NEAR(unlimited.yaw(), -2.15, 1e-12);  // the old rule: one step
}

TEST(QuadrotorModel, HoversWhereItIsPut) {
  QuadrotorModel q;
  const Vec3 p(1.0, -2.0, 1.5);
  q.reset(p, 0.4);
  for (int k = 0; k < 500; ++k) q.step(0.01, State{p}, 0.4);
  EXPECT_LT((q.position() - p).norm(), 1e-6);
  EXPECT_LT(q.tilt(), 1e-6);
  EXPECT_NEAR(q.yaw(), 0.4, 1e-6);
  EXPECT_EQ(q.saturatedSubsteps(), 0u);
}

struct LegRun {
  double max_error = 0.0;     ///< [m] |p - p_ref|
  double min_z = 1e9, max_z = -1e9;
  double max_acc = 0.0;       ///< [m/s^2] the vehicle's
  std::size_t saturated = 0;
};

/// A 10 m leg along `heading` at 1 m height (minimum jerk, rest to rest, in 10 s: peak speed
/// 1.9 m/s, peak acceleration 0.58 m/s^2), the vehicle facing +x at the start; its yaw follows `yaw`.
LegRun flyLeg(double heading, YawLimits limits) {
  const Vec3 start(0.0, 0.0, 1.0);
  const Vec3 goal = start + 10.0 * Vec3(std::cos(heading), std::sin(heading), 0.0);
  const PolySegment leg = PolySegment::minimumJerk(State{start}, State{goal}, 10.0);
  QuadrotorModel q;
  q.reset(start, 0.0);
  YawReference yaw(limits);
  yaw.reset(0.0);
  LegRun run;
  const double dt = 0.01;
  for (int k = 1; k <= 1300; ++k) {
    const TrajectorySample s = leg.sample(std::min(k * dt, leg.duration));
    yaw.update(dt, s.v);
    q.step(dt, s.state(), yaw.yaw(), yaw.rate());
    run.max_error = std::max(run.max_error, (q.position() - s.p).norm());
    run.min_z = std::min(run.min_z, q.position().z());
    run.max_z = std::max(run.max_z, q.position().z());
    run.max_acc = std::max(run.max_acc, q.acceleration().norm());
  }
  run.saturated = q.saturatedSubsteps();
  return run;
}

TEST(QuadrotorModel, FollowsALegWithAFilteredHeading) {
  const LegRun run = flyLeg(-2.15, YawLimits{});
  EXPECT_LT(run.max_error, 0.1);
  EXPECT_GT(run.min_z, 0.95);
  EXPECT_LT(run.max_z, 1.05);
  EXPECT_LT(run.max_acc, 0.58 * 1.2);  // the reference's, a little tracking on top
  EXPECT_LT(run.saturated, 10u);
}

TEST(QuadrotorModel, LeavesItsAltitudeOnAYawStepAsARealControllerDoes) {
  // The reference issue 22 flew: the heading of the velocity at once, -2.15 rad from the
  // vehicle's yaw when the leg starts. The rotors saturate, the body tilts where the position
  // loop did not ask, and the vehicle leaves its altitude by far more than it tracks.
  const LegRun stepped = flyLeg(-2.15, YawLimits{0.0, 0.0, 0.1});
  const LegRun filtered = flyLeg(-2.15, YawLimits{});
  const double stepped_height = std::max(1.0 - stepped.min_z, stepped.max_z - 1.0);
  const double filtered_height = std::max(1.0 - filtered.min_z, filtered.max_z - 1.0);
  EXPECT_GT(stepped.saturated, 100u);
  EXPECT_GT(stepped_height, 0.3);
  EXPECT_LT(filtered_height, 0.02);
  EXPECT_GT(stepped.max_error, 10.0 * filtered.max_error);
}

}  // namespace
}  // namespace poiplan::sim
