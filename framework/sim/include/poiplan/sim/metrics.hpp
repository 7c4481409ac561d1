// Metrics of a trajectory against ground truth and the vehicle's limits
// (report.json "metrics", DESIGN.md; definitions in docs/scenes.md).
//
// Clearance c(x) is the ground-truth distance from the trajectory's reference
// point to the nearest obstacle point (the body radius is not subtracted).
// With samples x_0 .. x_n taken every `clearance_step` (0.1 m) of arc length,
// both ends included:
//   accumulated_clearance = sum_k c(x_k)          [m]  (the paper's "accumulated distance")
//   mean_clearance        = accumulated / (n + 1) [m]
//   min_clearance         = min of c over samples every `min_clearance_step` (0.01 m) of arc length
// Path length is the length of the polyline through time samples every
// `length_time_step`; speed, acceleration and jerk maxima are over samples
// every `dynamics_time_step` (0.01 s, the rows of trajectory.csv) plus both ends.
#pragma once

#include <string>

#include "poiplan/trajectory.hpp"
#include "poiplan/types.hpp"

namespace poiplan::sim {

class GroundTruth;

struct MetricsOptions {
  double clearance_step = 0.1;       ///< [m] arc-length spacing of the clearance samples
  double min_clearance_step = 0.01;  ///< [m] finer spacing for the minimum
  double dynamics_time_step = 0.01;  ///< [s]
  double length_time_step = 0.001;   ///< [s]
  /// Relative slack of the dynamics check: |v| <= max_vel (1 + tol), |a| <= max_acc (1 + tol).
  double dynamics_tolerance = 1e-3;
};

struct TrajectoryMetrics {
  double path_length = 0.0;            ///< [m]
  double min_clearance = 0.0;          ///< [m]
  double mean_clearance = 0.0;         ///< [m]
  double accumulated_clearance = 0.0;  ///< [m] sum over samples every clearance_step
  double max_speed = 0.0;              ///< [m/s]
  double max_acc = 0.0;                ///< [m/s^2]
  double max_jerk = 0.0;               ///< [m/s^3]
  double duration = 0.0;               ///< [s]
  bool dynamics_ok = true;             ///< max_speed and max_acc within the vehicle's limits
  std::size_t clearance_samples = 0;   ///< n + 1 in the definitions above

  /// A JSON object with the keys path_length, min_clearance, mean_clearance,
  /// accumulated_clearance, max_speed, max_acc, max_jerk, duration, dynamics_ok.
  /// A non-finite value (no obstacles: infinite clearance) is written as null.
  std::string toJson() const;
};

/// Measures `trajectory`. An empty trajectory (duration 0) is measured at its
/// single point: length 0, clearance of that point.
TrajectoryMetrics computeMetrics(const Trajectory& trajectory, const GroundTruth& truth,
                                 const Vehicle& vehicle, const MetricsOptions& options = {});

}  // namespace poiplan::sim
