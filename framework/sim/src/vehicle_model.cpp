#include "poiplan/sim/vehicle_model.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace poiplan::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.81;  // [m/s^2]

/// The vector of a skew-symmetric matrix.
Vec3 vee(const Eigen::Matrix3d& S) { return Vec3(S(2, 1), S(0, 2), S(1, 0)); }

/// Rows: collective thrust, roll, pitch and yaw torque of the four rotor thrusts, rotors in an X
/// at (d, d), (-d, d), (-d, -d), (d, -d) spinning alternately.
Eigen::Matrix4d allocation(const QuadrotorParams& q) {
  const double d = q.arm_length / std::sqrt(2.0);
  const double k = q.yaw_moment_ratio;
  Eigen::Matrix4d A;
  A << 1.0, 1.0, 1.0, 1.0,  //
      d, d, -d, -d,         //
      -d, d, d, -d,         //
      k, -k, k, -k;
  return A;
}

}  // namespace

// -------------------------------------------------------------- QuadrotorModel ---

QuadrotorModel::QuadrotorModel(QuadrotorParams params)
    : params_(params), allocation_(allocation(params)), allocation_inverse_(allocation_.inverse()) {
  reset(Vec3::Zero(), 0.0);
}

void QuadrotorModel::reset(const Vec3& p, double yaw) {
  p_ = p;
  v_ = a_ = w_ = Vec3::Zero();
  R_ = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  for (double& f : rotor_) f = 0.25 * params_.mass * kGravity;
  saturated_ = 0;
}

double QuadrotorModel::yaw() const { return std::atan2(R_(1, 0), R_(0, 0)); }

double QuadrotorModel::tilt() const { return std::acos(std::clamp(R_(2, 2), -1.0, 1.0)); }

void QuadrotorModel::step(double dt, const State& reference, double yaw_ref, double yaw_rate_ref) {
  const int n = std::max(1, static_cast<int>(std::ceil(dt / params_.substep - 1e-9)));
  const double h = dt / n;
  for (int i = 0; i < n; ++i) substep(h, reference, yaw_ref, yaw_rate_ref);
}

void QuadrotorModel::substep(double h, const State& ref, double yaw_ref, double yaw_rate_ref) {
  const QuadrotorParams& q = params_;
  const Eigen::Matrix4d& A = allocation_;
  const Vec3 e3 = Vec3::UnitZ();
  const Vec3 J = q.inertia;

  // Position loop: the thrust vector the reference asks for.
  Vec3 a_cmd = ref.a + q.kp * (ref.p - p_) + q.kv * (ref.v - v_) + q.drag * v_ + kGravity * e3;
  if (a_cmd.norm() < 1e-6) a_cmd = 1e-6 * e3;
  const Vec3 b3 = R_.col(2);
  const double f_cmd = std::max(0.0, q.mass * a_cmd.dot(b3));

  // Attitude loop: body z along the thrust vector, heading yaw_ref.
  const Vec3 b3d = a_cmd.normalized();
  const Vec3 b1c(std::cos(yaw_ref), std::sin(yaw_ref), 0.0);
  Vec3 b2d = b3d.cross(b1c);
  if (b2d.norm() < 1e-6) b2d = b3d.cross(Vec3::UnitX());
  b2d.normalize();
  Eigen::Matrix3d Rd;
  Rd.col(0) = b2d.cross(b3d);
  Rd.col(1) = b2d;
  Rd.col(2) = b3d;
  const Vec3 e_R = 0.5 * vee(Rd.transpose() * R_ - R_.transpose() * Rd);
  const Vec3 e_w = w_ - R_.transpose() * (yaw_rate_ref * e3);
  const Vec3 Jw = J.cwiseProduct(w_);
  const Vec3 tau_cmd = J.cwiseProduct(-q.k_att * e_R - q.k_rate * e_w) + w_.cross(Jw);

  // Mixer: rotor commands, each clipped to what the rotor can give.
  const double f_max = q.thrust_to_weight * q.mass * kGravity / 4.0;
  Eigen::Vector4d cmd = allocation_inverse_ * Eigen::Vector4d(f_cmd, tau_cmd.x(), tau_cmd.y(), tau_cmd.z());
  bool clipped = false;
  for (int k = 0; k < 4; ++k) {
    if (cmd[k] < 0.0 || cmd[k] > f_max) clipped = true;
    cmd[k] = std::clamp(cmd[k], 0.0, f_max);
  }
  if (clipped) ++saturated_;
  const double lag = 1.0 - std::exp(-h / q.motor_time_constant);
  Eigen::Vector4d rotor;
  for (int k = 0; k < 4; ++k) {
    rotor_[k] += (cmd[k] - rotor_[k]) * lag;
    rotor[k] = rotor_[k];
  }
  const Eigen::Vector4d wrench = A * rotor;
  const Vec3 tau(wrench[1], wrench[2], wrench[3]);

  // Rigid body.
  a_ = wrench[0] / q.mass * R_.col(2) - kGravity * e3 - q.drag * v_;
  v_ += a_ * h;
  p_ += v_ * h;
  const Vec3 w_dot = (tau - w_.cross(J.cwiseProduct(w_))).cwiseQuotient(J);
  w_ += w_dot * h;
  const double angle = w_.norm() * h;
  if (angle > 0.0) R_ = R_ * Eigen::AngleAxisd(angle, w_.normalized()).toRotationMatrix();
  R_ = Eigen::Quaterniond(R_).normalized().toRotationMatrix();
}

}  // namespace poiplan::sim
