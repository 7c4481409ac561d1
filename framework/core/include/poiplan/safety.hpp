// Safety validation of a final trajectory (paper §3.2.1 "Safety
// enforcement"): the short-term POI proxy is no certificate, so every
// trajectory is checked against the long-term map before it is returned.
#pragma once

#include <optional>
#include <string>

#include "poiplan/map.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan {

struct SafetyOptions {
  /// Check the vehicle's body sphere swept between consecutive samples (a
  /// capsule) against the occupied voxels (as boxes), exactly (segmentBoxDistance).
  bool check_body = true;
  /// Relative slack on the dynamic limits (numerical noise of sampling); the
  /// same as the metrics' (metrics.hpp) so that "safe" and "dynamics_ok" agree.
  double limit_tolerance = 1e-3;
  /// When set, a sample farther than kWorkspaceTolerance outside this box is unsafe (the
  /// planner's workspace: the map's bounds shrunk by the body, z within z_min..z_max).
  std::optional<Box3> workspace;
  static constexpr double kWorkspaceTolerance = 1e-3;  ///< [m]
};

struct SafetyReport {
  bool collision_free = true;  ///< no sample in inflated occupancy, no body contact
  bool dynamics_ok = true;     ///< |v| <= max_vel, |a| <= max_acc (with tolerance)
  bool safe() const { return collision_free && dynamics_ok; }
  double max_speed = 0.0;
  double max_acc = 0.0;
  double first_unsafe_t = -1.0;  ///< time of the first collision (s), -1 when none
  Vec3 first_unsafe_p{Vec3::Zero()};
  std::string reason;            ///< empty when safe
  std::size_t samples = 0;
};

/// Samples `trajectory` densely (steps of at most a quarter voxel at the speed
/// limit, and at most 0.01 s) against `map`'s inflated occupancy, leaving the
/// map counts as a collision; then sweeps the body (radius `vehicle.radius`)
/// against occupied voxels wherever the map's long-term distance does
/// not already prove the body clear; then checks the dynamic limits.
/// Distance between the segment a-b and the axis-aligned box [box_min, box_max] (0 when they
/// meet): exact, from the convex piecewise-quadratic distance along the segment. A capsule of
/// radius r around a-b touches the box exactly when this is <= r. tests/framework/test_safety
/// checks it against FCL's capsule-box collision and against dense sampling.
double segmentBoxDistance(const Vec3& a, const Vec3& b, const Vec3& box_min, const Vec3& box_max);

SafetyReport checkSafety(const Trajectory& trajectory, const MapQueries& map, const Vehicle& vehicle,
                         const SafetyOptions& options = {});

}  // namespace poiplan
