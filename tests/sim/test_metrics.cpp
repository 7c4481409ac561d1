#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "poiplan/sim/ground_truth.hpp"
#include "poiplan/sim/metrics.hpp"

using namespace poiplan;
using namespace poiplan::sim;

namespace {

/// Constant velocity from a to b in time T.
PolyTrajectory straight(const Vec3& a, const Vec3& b, double T) {
  PolySegment s;
  s.coeffs[0] = a;
  s.coeffs[1] = (b - a) / T;
  s.duration = T;
  return PolyTrajectory({s});
}

/// The surface of a vertical cylinder of radius R around the z axis, z in [0, 3]:
/// points every 0.25 degrees and 0.05 m (the closest one to the test line is on it).
PointList cylinderSurface(double R) {
  PointList out;
  for (int a = 0; a < 1440; ++a) {
    const double t = a * M_PI / 720.0;
    for (int k = 0; k <= 60; ++k) out.emplace_back(R * std::cos(t), R * std::sin(t), 0.05 * k);
  }
  return out;
}

}  // namespace

// A straight line at y = 1, z = 1.5 from x = -5 to 5 passes a cylinder of radius
// R = 0.3 on the z axis: clearance sqrt(x^2 + 1) - R, smallest (0.7) at x = 0.
TEST(Metrics, StraightLinePastOneCylinderMatchesHandComputedValues) {
  const double R = 0.3, T = 5.0;
  const GroundTruth truth(cylinderSurface(R));
  const auto traj = straight(Vec3(-5, 1, 1.5), Vec3(5, 1, 1.5), T);
  Vehicle vehicle;
  vehicle.max_vel = 3.0;
  vehicle.max_acc = 2.0;
  const TrajectoryMetrics m = computeMetrics(traj, truth, vehicle);

  // Samples every 0.1 m of arc length: x_k = -5 + 0.1 k, k = 0..100.
  double accumulated = 0.0;
  for (int k = 0; k <= 100; ++k) accumulated += std::hypot(-5.0 + 0.1 * k, 1.0) - R;
  EXPECT_EQ(m.clearance_samples, 101u);
  EXPECT_NEAR(m.path_length, 10.0, 1e-9);
  EXPECT_NEAR(m.duration, 5.0, 1e-12);
  EXPECT_NEAR(m.min_clearance, 0.7, 1e-6);
  EXPECT_NEAR(m.accumulated_clearance, accumulated, 101 * 1e-5);
  EXPECT_NEAR(m.mean_clearance, accumulated / 101.0, 1e-5);
  EXPECT_NEAR(m.max_speed, 2.0, 1e-12);
  EXPECT_NEAR(m.max_acc, 0.0, 1e-12);
  EXPECT_NEAR(m.max_jerk, 0.0, 1e-12);
  EXPECT_TRUE(m.dynamics_ok);

  vehicle.max_vel = 1.9;  // 2 m/s is over the limit
  EXPECT_FALSE(computeMetrics(traj, truth, vehicle).dynamics_ok);
}

// Rest to rest minimum-jerk over L in T: |v| peaks at 1.875 L/T, |a| at (10/sqrt(3)) L/T^2,
// |j| at 60 L/T^3 (at both ends).
TEST(Metrics, MinimumJerkDynamicsMatchClosedForm) {
  const double L = 6.0, T = 4.0;
  PolyTrajectory traj({PolySegment::minimumJerk(State{Vec3(0, 0, 1)}, State{Vec3(L, 0, 1)}, T)});
  const GroundTruth truth(PointList{Vec3(3, 2, 1)});
  Vehicle vehicle;
  vehicle.max_vel = 3.0;
  vehicle.max_acc = 2.5;
  const TrajectoryMetrics m = computeMetrics(traj, truth, vehicle);
  EXPECT_NEAR(m.path_length, L, 1e-6);
  EXPECT_NEAR(m.max_speed, 1.875 * L / T, 1e-12);  // t = T/2 is a sample
  EXPECT_NEAR(m.max_acc, 10.0 / std::sqrt(3.0) * L / (T * T), 2e-4);
  EXPECT_NEAR(m.max_jerk, 60.0 * L / (T * T * T), 1e-9);
  EXPECT_NEAR(m.min_clearance, 2.0, 1e-7);  // passing (3, 0, 1) below the point
  EXPECT_TRUE(m.dynamics_ok);               // 2.81 m/s <= 3, 2.17 m/s^2 <= 2.5
  vehicle.max_acc = 2.0;
  EXPECT_FALSE(computeMetrics(traj, truth, vehicle).dynamics_ok);
}

TEST(Metrics, JsonHasTheReportKeys) {
  const GroundTruth truth(PointList{Vec3(0, 5, 0)});
  const auto m = computeMetrics(straight(Vec3(-1, 0, 0), Vec3(1, 0, 0), 2.0), truth, Vehicle{});
  const auto j = nlohmann::json::parse(m.toJson());
  for (const char* key : {"path_length", "min_clearance", "mean_clearance", "accumulated_clearance",
                          "max_speed", "max_acc", "max_jerk", "duration", "dynamics_ok"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["path_length"].get<double>(), 2.0, 1e-9);
  EXPECT_TRUE(j["dynamics_ok"].get<bool>());
  // Without obstacles clearance is infinite, written as null.
  const GroundTruth none(PointList{});
  const auto k = nlohmann::json::parse(
      computeMetrics(straight(Vec3(0, 0, 0), Vec3(1, 0, 0), 1.0), none, Vehicle{}).toJson());
  EXPECT_TRUE(k["min_clearance"].is_null());
}
