#include "poiplan/safety.hpp"

#include <algorithm>
#include <array>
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

}  // namespace

double segmentBoxDistance(const Vec3& a, const Vec3& b, const Vec3& box_min, const Vec3& box_max) {
  // The squared distance from a + s (b - a) to the box is convex and piecewise quadratic in s,
  // with pieces that change where the point crosses a face plane of the box. Each piece's
  // minimum is found in closed form; the smallest over the pieces in [0, 1] is the answer.
  const Vec3 d = b - a;
  std::array<double, 8> cuts{};
  std::size_t n = 0;
  cuts[n++] = 0.0;
  cuts[n++] = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    for (const double bound : {box_min[i], box_max[i]}) {
      const double s = (bound - a[i]) / d[i];
      if (s > 0.0 && s < 1.0) cuts[n++] = s;
    }
  }
  for (std::size_t i = 1; i < n; ++i)  // insertion sort: at most eight values
    for (std::size_t j = i; j > 0 && cuts[j - 1] > cuts[j]; --j) std::swap(cuts[j - 1], cuts[j]);
  const auto squared = [&](double s) {
    const Vec3 p = a + s * d;
    return (p - p.cwiseMax(box_min).cwiseMin(box_max)).squaredNorm();
  };
  double best = std::min(squared(0.0), squared(1.0));
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double s0 = cuts[k], s1 = cuts[k + 1];
    if (!(s1 > s0)) continue;
    // On this piece every axis is below, inside or above the box throughout.
    const Vec3 mid = a + 0.5 * (s0 + s1) * d;
    double num = 0.0, den = 0.0;
    for (int i = 0; i < 3; ++i) {
      double bound;
      if (mid[i] < box_min[i]) bound = box_min[i];
      else if (mid[i] > box_max[i]) bound = box_max[i];
      else continue;
      num -= d[i] * (a[i] - bound);
      den += d[i] * d[i];
    }
    const double s = den > 0.0 ? std::clamp(num / den, s0, s1) : s0;
    best = std::min(best, squared(s));
  }
  return std::sqrt(best);
}

namespace {

/// A capsule from a to b with radius r touches an occupied voxel (as a box)?
bool sweptBodyCollides(const MapQueries& map, const Vec3& a, const Vec3& b, double r) {
  const double res = map.resolution();
  const Vec3 half = Vec3::Constant(0.5 * res);
  // Every voxel whose box can touch the capsule lies in this axis-aligned box.
  const Vec3 lo = a.cwiseMin(b) - Vec3::Constant(r + res);
  const Vec3 hi = a.cwiseMax(b) + Vec3::Constant(r + res);
  const Vec3 c0 = map.voxelCenter(lo);
  const int nx = static_cast<int>(std::ceil((hi.x() - c0.x()) / res)) + 1;
  const int ny = static_cast<int>(std::ceil((hi.y() - c0.y()) / res)) + 1;
  const int nz = static_cast<int>(std::ceil((hi.z() - c0.z()) / res)) + 1;
  const Vec3 d = b - a;
  const double len = d.norm();
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        const Vec3 c = c0 + Vec3(i, j, k) * res;
        if (map.occupancy(c) != Occupancy::kOccupied) continue;
        // Cheap reject: farther than radius + half the voxel diagonal from the segment.
        const double s = len > 1e-9 ? std::clamp((c - a).dot(d) / (len * len), 0.0, 1.0) : 0.0;
        if ((a + s * d - c).norm() > r + 0.87 * res) continue;
        if (segmentBoxDistance(a, b, c - half, c + half) <= r) return true;
      }
    }
  }
  return false;
}

/// The long-term map's proof that the body swept along a segment touches no occupied voxel, so
/// that the voxels are not visited (most samples). One distance read at a point c proves every
/// segment inside the ball around c of radius d(c) - (r + 0.87 voxel): by the triangle
/// inequality each of its points is farther than that from every occupied voxel's centre, and
/// a voxel's box reaches 0.87 voxel from its centre. Consecutive samples share a ball until
/// they leave it, so a trajectory in the open reads the map once every few samples.
class BodyClearance {
 public:
  BodyClearance(const MapQueries& map, double r) : map_(map), reach_(r + 0.87 * map.resolution()) {}
  /// False when the segment a-b is proven clear.
  bool mayTouch(const Vec3& a, const Vec3& b) {
    if (radius_ > 0.0 && (a - centre_).norm() < radius_ && (b - centre_).norm() < radius_)
      return false;
    const DistanceResult d = map_.longTermDistance(a);
    // Unknown distance: beyond the band (as far as its width), or no band at all (nothing).
    const double width = map_.bandWidth();
    const double known = d.valid ? d.distance : (width > 0.0 ? width : -1.0);
    centre_ = a;
    radius_ = known - reach_;
    return !(known > reach_ + (b - a).norm());
  }

 private:
  const MapQueries& map_;
  double reach_;
  Vec3 centre_{Vec3::Zero()};
  double radius_ = -1.0;
};

}  // namespace

SafetyReport checkSafety(const Trajectory& trajectory, const MapQueries& map, const Vehicle& vehicle,
                         const SafetyOptions& options) {
  SafetyReport report;
  const double dt = std::min(0.01, 0.25 * map.resolution() / std::max(vehicle.max_vel, 0.1));
  const auto samples = trajectory.sampleEvery(dt);
  std::optional<Box3> workspace;
  if (options.workspace) {
    const Vec3 tol = Vec3::Constant(SafetyOptions::kWorkspaceTolerance);
    workspace = Box3(options.workspace->min() - tol, options.workspace->max() + tol);
  }
  report.samples = samples.size();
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
  BodyClearance body(map, vehicle.radius);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    report.max_speed = std::max(report.max_speed, s.v.norm());
    report.max_acc = std::max(report.max_acc, s.a.norm());
    if (!report.collision_free) continue;
    const Occupancy occ = map.occupancy(s.p);
    if (occ == Occupancy::kOutOfBounds) {
      collide(s, "the trajectory leaves the map");
    } else if (workspace && !workspace->contains(s.p)) {
      collide(s, "the trajectory leaves the workspace (the map's bounds shrunk by the body, "
                 "z within planner.z_min..z_max)");
    } else if (map.isInflatedOccupied(s.p)) {
      collide(s, "the trajectory enters the inflated occupancy");
    } else if (options.check_body && vehicle.radius > 0.0 && i + 1 < samples.size() &&
               body.mayTouch(s.p, samples[i + 1].p) &&
               sweptBodyCollides(map, s.p, samples[i + 1].p, vehicle.radius)) {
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
