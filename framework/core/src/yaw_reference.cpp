#include "poiplan/yaw_reference.hpp"

#include <algorithm>
#include <cmath>

namespace poiplan {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

// ---------------------------------------------------------------- YawReference ---

void YawReference::reset(double yaw) {
  yaw_ = target_ = wrapAngle(yaw);
  rate_ = 0.0;
}

double YawReference::update(double dt, const Vec3& velocity) {
  if (velocity.head<2>().norm() > limits_.min_speed)
    target_ = std::atan2(velocity.y(), velocity.x());
  if (!(dt > 0.0)) return yaw_;
  if (!(limits_.max_rate > 0.0)) {  // no filter: the heading at once
    rate_ = wrapAngle(target_ - yaw_) / dt;
    yaw_ = target_;
    return yaw_;
  }
  const double e = wrapAngle(target_ - yaw_);
  // The fastest rate from which a stop at max_acc, in steps of dt, still ends on the target:
  // w with w^2 / (2 a) + w dt / 2 = |e|; and never more than reaches it in this step.
  const double a = limits_.max_acc;
  const double braking = a * (std::sqrt(0.25 * dt * dt + 2.0 * std::abs(e) / a) - 0.5 * dt);
  double wanted = std::min({limits_.max_rate, braking, std::abs(e) / dt});
  wanted = std::copysign(wanted, e);
  const double dw = std::clamp(wanted - rate_, -limits_.max_acc * dt, limits_.max_acc * dt);
  rate_ += dw;
  yaw_ = wrapAngle(yaw_ + rate_ * dt);
  return yaw_;
}

}  // namespace poiplan
