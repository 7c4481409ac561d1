#include "occupancy_map.hpp"

#include <chrono>

#include "map_params.hpp"

namespace poiplan::map_common {

namespace {
double millisecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

OccupancyMap::OccupancyMap(const OccupancyConfig& config, double inflation)
    : occupancy_(config), inflation_sq_(inflationSqVoxels(inflation, config.resolution)) {}

void OccupancyMap::resetOccupancy(const Box3& bounds_W) {
  occupancy_.reset(bounds_W);
  bricks_.reset(occupancy_.grid());
  changes_.clear();
  last_update_ms_ = last_occupancy_ms_ = last_distance_ms_ = 0.0;
  last_changed_voxels_ = 0;
}

void OccupancyMap::insertFrame(const SensorFrame& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  occupancy_.insertFrame(frame, &changes_);
  const auto t1 = std::chrono::steady_clock::now();
  last_changed_voxels_ = changes_.occupied.size() + changes_.freed.size();
  commitChanges();
  last_occupancy_ms_ = std::chrono::duration<double, std::milli>(t1 - t0).count();
  last_distance_ms_ = millisecondsSince(t1);
  last_update_ms_ = millisecondsSince(t0);
}

void OccupancyMap::insertObstacles(const PointList& points_W) {
  const auto t0 = std::chrono::steady_clock::now();
  occupancy_.insertObstacles(points_W, &changes_);
  const auto t1 = std::chrono::steady_clock::now();
  last_changed_voxels_ = changes_.occupied.size() + changes_.freed.size();
  commitChanges();
  last_occupancy_ms_ = std::chrono::duration<double, std::milli>(t1 - t0).count();
  last_distance_ms_ = millisecondsSince(t1);
  last_update_ms_ = millisecondsSince(t0);
}

void OccupancyMap::commitChanges() {
  bricks_.apply(changes_);
  applyChanges(changes_);
  changes_.clear();
}

std::optional<Vec3> OccupancyMap::closestObstacleWithin(const Vec3& p_W, double radius_m) const {
  const auto c = bricks_.closestWithin(p_W, radius_m);
  if (!c) return std::nullopt;
  return occupancy_.grid().centre(c->voxel);
}

MapStats OccupancyMap::occupancyStats() const {
  MapStats s;
  s.voxels = occupancy_.grid().size();
  s.occupied_voxels = occupancy_.occupiedCount();
  s.memory_bytes =
      occupancy_.memoryBytes() + bricks_.memoryBytes() +
      (changes_.occupied.capacity() + changes_.freed.capacity()) * sizeof(std::uint32_t);
  s.last_update_ms = last_update_ms_;
  s.last_occupancy_ms = last_occupancy_ms_;
  s.last_distance_ms = last_distance_ms_;
  s.last_changed_voxels = last_changed_voxels_;
  return s;
}

}  // namespace poiplan::map_common
