// Ground truth for judging maps and trajectories (paper §4.1.2).
//
// GroundTruth holds every obstacle point of a scene in a k-d tree
// (nanoflann) and answers the exact Euclidean distance d(x) = min_o |x - o|
// (Eq. 4) and its gradient, the unit vector from the nearest point to x.
// The error fields compare a Map's estimate against it:
//   e_d(x) = |d_hat(x) - d(x)|                                   (Eq. 14)
//   e_g(x) = 1 - <g_hat(x), g(x)> / (|g_hat(x)| |g(x)|)          (Eq. 15)
// e_g is in [0, 2]: 0 same direction, 1 perpendicular, 2 opposite.
//
// Thread safety: const queries may run concurrently. Not copyable (the tree
// refers to the point storage); movable.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>

#include "poiplan/map.hpp"
#include "poiplan/types.hpp"

namespace poiplan::sim {


/// The nearest obstacle point to a query and what follows from it.
struct NearestObstacle {
  double distance = 0.0;       ///< [m] |x - point|; infinity when there are no points
  Vec3 gradient{Vec3::Zero()}; ///< (x - point) / distance; zero at a point or with no points
  Vec3 point{Vec3::Zero()};    ///< the nearest obstacle point
  std::size_t index = 0;       ///< its index in points()
};

class GroundTruth {
 public:
  /// Builds the k-d tree over `points` (which may be empty: every distance is then infinite).
  explicit GroundTruth(PointList points);
  ~GroundTruth();
  GroundTruth(GroundTruth&&) noexcept;
  GroundTruth& operator=(GroundTruth&&) noexcept;
  GroundTruth(const GroundTruth&) = delete;
  GroundTruth& operator=(const GroundTruth&) = delete;

  NearestObstacle nearest(const Vec3& p_W) const;
  /// Exact distance to the nearest point [m]; infinity with no points.
  double distance(const Vec3& p_W) const { return nearest(p_W).distance; }
  /// Unit gradient of distance() (away from the nearest point); zero where undefined.
  Vec3 gradient(const Vec3& p_W) const { return nearest(p_W).gradient; }

  const PointList& points() const { return points_; }
  std::size_t size() const { return points_.size(); }

 private:
  struct Tree;
  PointList points_;
  std::unique_ptr<Tree> tree_;
};

/// Eq. (14): |d_hat - d|.
double distanceError(double d_hat, double d);
/// Eq. (15): 1 - cos(angle between g_hat and g); nothing when either vector is zero.
std::optional<double> gradientError(const Vec3& g_hat, const Vec3& g);

/// Both errors of a map at one point.
struct FieldError {
  std::optional<double> e_d;  ///< nothing where the map's distance is invalid
  std::optional<double> e_g;  ///< nothing where the map's distance is invalid or a gradient is zero
};
/// Compares map.distance(p) (the estimate the optimizer uses) against the truth.
FieldError fieldError(const MapQueries& map, const GroundTruth& truth, const Vec3& p_W);

}  // namespace poiplan::sim
