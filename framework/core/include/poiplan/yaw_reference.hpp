// The heading reference a tracking controller can follow (issue 22): planning output beside the
// trajectory, used by the flight simulator and the ROS node alike.
//
// YawReference: the heading a vehicle should face, filtered so that a controller can track
//   it. The target is the direction of the reference velocity (held below min_speed); the yaw
//   runs toward it at no more than max_rate and changes its rate by no more than max_acc, and
//   it brakes in time so that it stops on the target (time-optimal for a double integrator,
//   discretised). Its state persists: the yaw is continuous across replans, at the start and
//   when the reference stops. max_rate 0 is the old rule, the velocity's heading at once (it
//   steps, and a real controller punishes that: see sim's QuadrotorModel).
//
// Thread safety: none (one owner each).
#pragma once

#include "poiplan/types.hpp"

namespace poiplan {

struct YawLimits {
  double max_rate = 3.14159265358979323846;       ///< [rad/s]; 0: no filter (the old rule)
  double max_acc = 3.0 * 3.14159265358979323846;  ///< [rad/s^2]
  double min_speed = 0.1;  ///< [m/s] below this the target heading is held
};

class YawReference {
 public:
  explicit YawReference(YawLimits limits = {}) : limits_(limits) {}
  /// At rest facing `yaw`.
  void reset(double yaw);
  /// Advances by dt toward the heading of `velocity`; returns the yaw [rad, in (-pi, pi]].
  double update(double dt, const Vec3& velocity);
  double yaw() const { return yaw_; }
  double rate() const { return rate_; }

 private:
  YawLimits limits_;
  double yaw_ = 0.0, rate_ = 0.0, target_ = 0.0;
};

/// Angle in (-pi, pi].
double wrapAngle(double a);

}  // namespace poiplan
