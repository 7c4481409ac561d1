// The planner's closest-obstacle queries along a chain of nearby points (a trajectory's
// samples, or its corridor points on one side), with fewer and smaller map queries than one
// closestObstacleWithin per point, and the same answers (issue 23). Private to the planner
// (sequential_planner.cpp); tests/core/test_closest_chain.cpp checks it against the map.
//
// Why it is exact. Let D(x) be the distance from x to the nearest occupied voxel centre (the
// answer of an exact map's closestObstacleWithin, when it is within the radius). D is
// 1-Lipschitz (the triangle inequality): D(q) >= D(p) - |q - p|. After a query at p the chain
// keeps
//   - a lower bound L <= D(p): D(p) itself when an obstacle was found, or the radius R asked
//     when none was (then D(p) > R);
//   - the obstacle c found at p, if any: an occupied centre, so D(q) <= |q - c| for every q.
// At the next point q, asked within r:
//   1. if L - |q - p| > r, then D(q) > r: there is no obstacle within r, and the map is not
//      asked at all;
//   2. otherwise the map is asked within R = min(r + margin, |q - c|): the nearest obstacle
//      lies within |q - c|, so the smaller radius finds the same one; when it lies within r it
//      is the answer, when it lies between r and R the answer is "none" (D(q) > r), and either
//      way D(q) (or R, when nothing is within R) is the next lower bound.
// The margin makes rule 1 apply to the following points: a query asked `margin` further than
// r proves that the next points within `margin` of it have nothing within r either.
// Two obstacles at exactly the same distance may be answered by either one: the distance is
// the same (the map's own tie-breaking depends on the radius too).
//
// It assumes a map whose closestObstacleWithin is exact out to the radius, as map_common's
// maps are (map.hpp): the default implementation knows the band only, and its "none" says
// nothing beyond the band. With such a map rule 1 could skip an obstacle the band knows.
#pragma once

#include <optional>

#include "poiplan/map.hpp"

namespace poiplan::detail {

class ClosestChain {
 public:
  /// What one query did.
  struct Asked {
    bool map = false;   ///< whether the map was asked
    double radius = 0;  ///< the radius it was asked within
    std::optional<Vec3> answer;  ///< the map's own answer (within `radius`)
  };

  /// `margin` [m]: how much further than asked the map is queried (0: never further).
  explicit ClosestChain(double margin) : margin_(margin) {}

  /// The centre of the occupied voxel nearest to q among those within r of it, as
  /// map.closestObstacleWithin(q, r) answers, from the chain's bounds where they suffice.
  /// `asked` (may be null) says what the map was asked and answered, for the host's checks.
  std::optional<Vec3> within(const MapQueries& map, const Vec3& q, double r, Asked* asked = nullptr) {
    Asked a;
    if (known_) {
      const double step = (q - p_).norm();
      // The tolerance covers the rounding of the distances compared here and in the map.
      if (lower_ - step > r + kTol) {
        p_ = q;
        lower_ -= step;  // D(q) >= D(p) - |q - p|; c_ stays an occupied centre
        if (asked) *asked = a;
        return std::nullopt;
      }
    }
    double radius = r + margin_;
    if (known_ && has_c_) radius = std::min(radius, (q - c_).norm() + kTol);
    a.map = true;
    a.radius = radius;
    a.answer = map.closestObstacleWithin(q, radius);
    if (asked) *asked = a;
    known_ = true;
    p_ = q;
    if (a.answer) {
      const double d = (*a.answer - q).norm();
      lower_ = d;
      c_ = *a.answer;
      has_c_ = true;
      if (d > r) return std::nullopt;  // nearest beyond r: nothing within r
      return a.answer;
    }
    // Nothing within `radius`: D(q) > radius. (The radius is below r + margin only through
    // |q - c| with c occupied, which an exact map finds: then this is r + margin.) c_ stays.
    lower_ = radius;
    return std::nullopt;
  }

  /// Starts again: the next point has no bounds (after a point inside an obstacle).
  void forget() {
    known_ = false;
    has_c_ = false;
  }

 private:
  static constexpr double kTol = 1e-9;
  double margin_;
  bool known_ = false;
  Vec3 p_{Vec3::Zero()};
  double lower_ = 0.0;  ///< D(p_) >= lower_
  bool has_c_ = false;
  /// An occupied centre, when has_c_ (not std::optional: GCC 12 warns maybe-uninitialized).
  Vec3 c_{Vec3::Zero()};
};

}  // namespace poiplan::detail
