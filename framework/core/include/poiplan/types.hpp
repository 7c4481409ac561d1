// Basic geometric types shared by every component.
//
// Positions are in the world frame W, in metres, unless a name says otherwise.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace poiplan {

using Vec3 = Eigen::Vector3d;
using Vec3i = Eigen::Vector3i;
using Box3 = Eigen::AlignedBox3d;
/// A list of points; std::vector of fixed-size Eigen types of 24 bytes needs no
/// aligned allocator (Vector3d is not a vectorisable fixed-size type).
using PointList = std::vector<Vec3>;

/// Kinematic state of the vehicle's reference point (flat outputs of a quadrotor).
struct State {
  Vec3 p{Vec3::Zero()};  ///< position [m]
  Vec3 v{Vec3::Zero()};  ///< velocity [m/s]
  Vec3 a{Vec3::Zero()};  ///< acceleration [m/s^2]
};

/// Dynamic limits and body of the vehicle, shared by searcher, optimizer and the safety check.
struct Vehicle {
  double max_vel = 3.0;  ///< [m/s]
  double max_acc = 2.0;  ///< [m/s^2]
  double radius = 0.15;  ///< body sphere radius used by the safety check [m]
};

}  // namespace poiplan
