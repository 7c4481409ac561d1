// What a real vehicle makes of a reference (issue 22): a quadrotor that follows references the
// way a real one does, from the heading of poiplan/yaw_reference.hpp.
//
// QuadrotorModel: a rigid body of mass m and inertia J with four rotors in an X, each a thrust
//   in [0, f_max] that follows its command with a first-order lag (motor_time_constant). On it
//   runs a geometric tracking controller on SE(3) (Lee, Leok, McClamroch, "Geometric tracking
//   control of a quadrotor UAV on SE(3)", CDC 2010): a position loop gives the desired thrust
//   vector m (a_ref + kp e_p + kv e_v + g), the attitude loop the torques from the SO(3) error
//   to the attitude that points the body's z along it with the reference yaw. The mixer turns
//   thrust and torques into rotor commands and clips each to its range, as a plain mixer does:
//   a large yaw torque (a yaw step) drives two rotors to zero and two to full, which takes the
//   roll and pitch authority away and changes the collective thrust. The vehicle then tilts
//   where the controller did not ask it to and leaves its altitude: the fault issue 22 saw in
//   EGO-Planner's SO(3) simulator (a climb, then a fall). Linear drag; no ground contact (the flight judges that).
//   Integrated with semi-implicit Euler steps of at most `substep`.
//
// Thread safety: none (one owner each).
#pragma once

#include <cstddef>

#include "poiplan/types.hpp"
#include "poiplan/yaw_reference.hpp"

namespace poiplan::sim {

struct QuadrotorParams {
  double mass = 1.0;                  ///< [kg]
  Vec3 inertia{0.005, 0.005, 0.009};  ///< [kg m^2] diagonal
  double arm_length = 0.17;           ///< [m] rotor to centre
  double yaw_moment_ratio = 0.016;    ///< [m] rotor drag torque per newton of thrust
  double thrust_to_weight = 2.2;      ///< all four rotors at full thrust over m g
  double motor_time_constant = 0.025;  ///< [s]
  double drag = 0.05;                 ///< [1/s] linear drag per unit mass
  /// Controller gains: position [1/s^2], velocity [1/s], attitude [1/s^2] and rate [1/s]
  /// (per unit inertia).
  double kp = 6.0, kv = 4.0, k_att = 300.0, k_rate = 30.0;
  double substep = 0.001;  ///< [s] integration step
};

class QuadrotorModel {
 public:
  explicit QuadrotorModel(QuadrotorParams params = {});
  /// At rest (hovering) at p facing yaw; the rotors at hover thrust.
  void reset(const Vec3& p, double yaw);
  /// Advances dt following `reference` (p, v, a) with heading `yaw_ref` turning at
  /// `yaw_rate_ref`.
  void step(double dt, const State& reference, double yaw_ref, double yaw_rate_ref = 0.0);

  const Vec3& position() const { return p_; }
  const Vec3& velocity() const { return v_; }
  /// The last substep's acceleration [m/s^2].
  const Vec3& acceleration() const { return a_; }
  const Eigen::Matrix3d& attitude() const { return R_; }
  const Vec3& bodyRates() const { return w_; }
  double yaw() const;
  /// Angle between the body's z and the world's z [rad].
  double tilt() const;
  /// Rotor commands clipped by the mixer since reset() (substeps with at least one).
  std::size_t saturatedSubsteps() const { return saturated_; }

 private:
  void substep(double h, const State& reference, double yaw_ref, double yaw_rate_ref);

  QuadrotorParams params_;
  Eigen::Matrix4d allocation_, allocation_inverse_;  ///< thrust and torques <- rotor thrusts
  Vec3 p_{Vec3::Zero()}, v_{Vec3::Zero()}, a_{Vec3::Zero()}, w_{Vec3::Zero()};
  Eigen::Matrix3d R_{Eigen::Matrix3d::Identity()};
  double rotor_[4] = {0, 0, 0, 0};  ///< [N] actual thrusts
  std::size_t saturated_ = 0;
};

}  // namespace poiplan::sim
