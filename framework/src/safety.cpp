#include "poiplan/safety.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <cmath>
#include <memory>
#include <sstream>

namespace poiplan {

namespace {

std::string formatPoint(const Vec3& p) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

/// A capsule from a to b with radius r collides with any occupied voxel (as a box)?
bool sweptBodyCollides(const Map& map, const Vec3& a, const Vec3& b, double r,
                       const std::shared_ptr<fcl::Boxd>& voxel_box) {
  const double res = map.resolution();
  const Vec3 d = b - a;
  const double len = d.norm();
  fcl::Transform3d capsule_tf = fcl::Transform3d::Identity();
  capsule_tf.translation() = 0.5 * (a + b);
  if (len > 1e-9) {
    capsule_tf.linear() =
        Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d / len).toRotationMatrix();
  }
  // FCL's capsule: cylinder of length `lz` along z with hemispherical caps.
  fcl::CollisionObjectd capsule(std::make_shared<fcl::Capsuled>(r, len), capsule_tf);
  // Every voxel whose box can touch the capsule lies in this axis-aligned box.
  const Vec3 lo = a.cwiseMin(b) - Vec3::Constant(r + res);
  const Vec3 hi = a.cwiseMax(b) + Vec3::Constant(r + res);
  const Vec3 c0 = map.voxelCenter(lo);
  const int nx = static_cast<int>(std::ceil((hi.x() - c0.x()) / res)) + 1;
  const int ny = static_cast<int>(std::ceil((hi.y() - c0.y()) / res)) + 1;
  const int nz = static_cast<int>(std::ceil((hi.z() - c0.z()) / res)) + 1;
  fcl::CollisionRequestd request;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        const Vec3 c = c0 + Vec3(i, j, k) * res;
        if (map.occupancy(c) != Occupancy::kOccupied) continue;
        // Cheap reject: farther than radius + half the voxel diagonal from the segment.
        const double s = len > 1e-9 ? std::clamp((c - a).dot(d) / (len * len), 0.0, 1.0) : 0.0;
        if ((a + s * d - c).norm() > r + 0.87 * res) continue;
        fcl::Transform3d box_tf = fcl::Transform3d::Identity();
        box_tf.translation() = c;
        fcl::CollisionObjectd box(voxel_box, box_tf);
        fcl::CollisionResultd result;
        if (fcl::collide(&capsule, &box, request, result) > 0) return true;
      }
    }
  }
  return false;
}

/// False when the long-term map proves no occupied voxel is near enough for
/// the body swept from a to b to touch it (most samples), so FCL is skipped.
bool bodyMayTouch(const Map& map, const Vec3& a, const Vec3& b, double r) {
  const double reach = r + 0.87 * map.resolution() + (b - a).norm();
  const DistanceResult d = map.longTermDistance(a);
  if (d.valid) return d.distance <= reach;
  // Unknown distance: beyond the band, which is wide enough, or no band at all.
  return !(map.bandWidth() > reach);
}

}  // namespace

SafetyReport checkSafety(const Trajectory& trajectory, const Map& map, const Vehicle& vehicle,
                         const SafetyOptions& options) {
  SafetyReport report;
  const double dt = std::min(0.01, 0.25 * map.resolution() / std::max(vehicle.max_vel, 0.1));
  const auto samples = trajectory.sampleEvery(dt);
  report.samples = samples.size();
  auto voxel_box = std::make_shared<fcl::Boxd>(map.resolution(), map.resolution(), map.resolution());
  const auto collide = [&](const TrajectorySample& s, const std::string& why) {
    if (!report.collision_free) return;
    report.collision_free = false;
    report.first_unsafe_t = s.t;
    report.first_unsafe_p = s.p;
    std::ostringstream os;
    os.precision(3);
    os << std::fixed << why << " at t = " << s.t << " s, p = " << formatPoint(s.p);
    report.reason = os.str();
  };
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    report.max_speed = std::max(report.max_speed, s.v.norm());
    report.max_acc = std::max(report.max_acc, s.a.norm());
    if (!report.collision_free) continue;
    const Occupancy occ = map.occupancy(s.p);
    if (occ == Occupancy::kOutOfBounds) {
      collide(s, "the trajectory leaves the map");
    } else if (map.isInflatedOccupied(s.p)) {
      collide(s, "the trajectory enters the inflated occupancy");
    } else if (options.check_body && vehicle.radius > 0.0 && i + 1 < samples.size() &&
               bodyMayTouch(map, s.p, samples[i + 1].p, vehicle.radius) &&
               sweptBodyCollides(map, s.p, samples[i + 1].p, vehicle.radius, voxel_box)) {
      collide(s, "the vehicle body (radius " + std::to_string(vehicle.radius) +
                     " m) touches an occupied voxel");
    }
  }
  const double vlim = vehicle.max_vel * (1.0 + options.limit_tolerance);
  const double alim = vehicle.max_acc * (1.0 + options.limit_tolerance);
  if (report.max_speed > vlim || report.max_acc > alim) {
    report.dynamics_ok = false;
    std::ostringstream os;
    os.precision(3);
    os << std::fixed << "dynamic limits exceeded: max speed " << report.max_speed << " m/s (limit "
       << vehicle.max_vel << "), max acceleration " << report.max_acc << " m/s^2 (limit "
       << vehicle.max_acc << ")";
    report.reason = report.reason.empty() ? os.str() : report.reason + "; " + os.str();
  }
  return report;
}

}  // namespace poiplan
