#include "poiplan/search_common/poi_recorder.hpp"

#include <cmath>

namespace poiplan::search {

PoiRecorder::PoiRecorder(const MapQueries& map)
    : map_(map), origin_(map.bounds().min()), inv_resolution_(1.0 / map.resolution()) {
  seen_.reserve(256);
}

std::uint64_t PoiRecorder::key(const Vec3& centre) const {
  // 21 bits per axis; voxel indices relative to the map's corner (offset so that
  // centres slightly outside the box still get distinct keys).
  auto axis = [&](int i) {
    const auto v = static_cast<std::int64_t>(std::floor((centre[i] - origin_[i]) * inv_resolution_)) +
                   (std::int64_t{1} << 19);
    return static_cast<std::uint64_t>(v) & ((std::uint64_t{1} << 21) - 1);
  };
  return axis(0) | (axis(1) << 21) | (axis(2) << 42);
}

bool PoiRecorder::recordVoxel(const Vec3& centre) {
  if (!seen_.insert(key(centre)).second) return false;
  pois_.push_back(centre);
  return true;
}

bool PoiRecorder::recordNear(const Vec3& p) {
  const auto c = map_.closestObstacle(p);
  return c && recordVoxel(*c);
}

std::size_t PoiRecorder::recordAlong(const PointList& waypoints, const PolyTrajectory& trajectory,
                                     double spacing) {
  std::size_t added = 0;
  for (const Vec3& w : waypoints) added += recordNear(w) ? 1 : 0;
  if (trajectory.empty()) return added;
  for (const Vec3& p : trajectory.samplePositionsByArcLength(spacing)) added += recordNear(p) ? 1 : 0;
  return added;
}

}  // namespace poiplan::search
