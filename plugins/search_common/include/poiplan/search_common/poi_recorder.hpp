// POI recording (Algorithm 2, lines 11-13): the closest occupied voxel c_oc(x)
// of every examined position inside the long-term band, each voxel once.
#pragma once

#include <cstdint>
#include <unordered_set>

#include "poiplan/map.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan::search {

/// Collects unique closest-obstacle voxels in the order they were first seen.
/// Thread safety: none; one recorder per search.
class PoiRecorder {
 public:
  explicit PoiRecorder(const MapQueries& map);

  /// Records c_oc(p) when the map knows it (p inside the band). Returns true when it was new.
  bool recordNear(const Vec3& p);
  /// Records an occupied voxel centre directly (already known to be c_oc of something).
  bool recordVoxel(const Vec3& centre);
  /// Records c_oc of the path's waypoints and of its trajectory's positions `spacing` apart in
  /// arc length (ends included): the obstacles that shape it (poi_source: path). Returns how
  /// many were new.
  std::size_t recordAlong(const PointList& waypoints, const PolyTrajectory& trajectory,
                          double spacing);

  const PointList& pois() const { return pois_; }
  PointList take() { return std::move(pois_); }
  std::size_t size() const { return pois_.size(); }

 private:
  std::uint64_t key(const Vec3& centre) const;

  const MapQueries& map_;
  Vec3 origin_;
  double inv_resolution_;
  std::unordered_set<std::uint64_t> seen_;
  PointList pois_;
};

}  // namespace poiplan::search
