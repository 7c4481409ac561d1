#include "occupancy_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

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
  const OccupancyConfig& config = occupancy_.config();
  const Vec3 extent = bounds_W.max() - bounds_W.min();
  max_offset_ = Vec3i::Zero();
  Vec3i start = Vec3i::Zero();
  if (!config.rolling || !bounds_W.min().allFinite() || !extent.allFinite() ||
      !(extent.minCoeff() > 0.0)) {
    occupancy_.reset(bounds_W);  // a bad box gets the grid's own message
  } else {
    constexpr int kBrick = OccupiedBricks::kEdge;
    Vec3 window_max = bounds_W.max();
    for (int a = 0; a < 3; ++a) {
      // As VoxelGrid counts voxels, so that the window's lattice is the box's.
      const double whole = std::ceil(extent[a] / config.resolution - 1e-9);
      const double size = a < 2 ? config.window_xy : config.window_z;
      if (!(size > 0.0)) continue;
      const double n = std::ceil(std::ceil(size / config.resolution - 1e-9) / kBrick) * kBrick;
      if (n >= whole) continue;  // the box is no larger: this axis keeps the box
      max_offset_[a] = int(std::ceil((whole - n) / kBrick)) * kBrick;
      start[a] = int(std::lround((whole - n) / 2.0 / kBrick)) * kBrick;
      window_max[a] = bounds_W.min()[a] + n * config.resolution;
    }
    occupancy_.reset(Box3(bounds_W.min(), window_max));
    occupancy_.moveWindow(start);  // nothing to clear yet
  }
  bricks_.reset(occupancy_.grid());
  changes_.clear();
  last_update_ms_ = last_occupancy_ms_ = last_distance_ms_ = last_move_ms_ = 0.0;
  last_changed_voxels_ = 0;
  window_moves_ = 0;
}

bool OccupancyMap::recentre(const Vec3& p_W) {
  if (!rolling() || !p_W.allFinite() || occupancy_.grid().empty()) return false;
  constexpr int kBrick = OccupiedBricks::kEdge;
  const VoxelGrid& g = occupancy_.grid();
  const OccupancyConfig& config = occupancy_.config();
  Vec3i shift = Vec3i::Zero();
  for (int a = 0; a < 3; ++a) {
    if (max_offset_[a] == 0) continue;
    // How far p is from the window's centre [voxels]; once that is window_recentre or more,
    // the window moves by the whole bricks of it (toward zero), within the box.
    const double off = (p_W[a] - g.origin()[a]) / g.resolution() - 0.5 * g.dims()[a];
    if (!(std::abs(off) < 1e9) || std::abs(off) * g.resolution() < config.window_recentre)
      continue;
    const int bricks = int(off / kBrick);
    const int to = std::clamp(g.offset()[a] + bricks * kBrick, 0, max_offset_[a]);
    shift[a] = to - g.offset()[a];
  }
  if (shift == Vec3i::Zero()) return false;
  moveWindow(shift);
  return true;
}

void OccupancyMap::moveWindow(const Vec3i& shift) {
  const VoxelGrid before = occupancy_.grid();
  for (int a = 0; a < 3; ++a) {
    const int to = before.offset()[a] + shift[a];
    if (shift[a] % OccupiedBricks::kEdge != 0 || to < 0 || to > max_offset_[a])
      throw std::logic_error("OccupancyMap::moveWindow: a shift of whole bricks within the box");
  }
  if (shift == Vec3i::Zero()) return;
  const auto t0 = std::chrono::steady_clock::now();
  // What leaves is forgotten, and the layers recompute only the voxels within their reach of
  // the two faces that moved (shiftLayers), not the obstacles that left one by one.
  occupancy_.clearLeaving(shift);
  occupancy_.moveWindow(shift);
  bricks_.shift(occupancy_.grid(), shift);
  shiftLayers(before, shift);
  ++window_moves_;
  last_move_ms_ += millisecondsSince(t0);
}

void OccupancyMap::insertFrame(const SensorFrame& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  last_move_ms_ = 0.0;
  if (rolling()) recentre(frame.T_W_S.translation());
  occupancy_.insertFrame(frame, &changes_);
  const auto t1 = std::chrono::steady_clock::now();
  last_changed_voxels_ = changes_.occupied.size() + changes_.freed.size();
  commitChanges();
  last_occupancy_ms_ =
      std::chrono::duration<double, std::milli>(t1 - t0).count() - last_move_ms_;
  last_distance_ms_ = millisecondsSince(t1);
  last_update_ms_ = millisecondsSince(t0);
}

void OccupancyMap::insertObstacles(const PointList& points_W) {
  const auto t0 = std::chrono::steady_clock::now();
  last_move_ms_ = 0.0;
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
  s.last_move_ms = last_move_ms_;
  s.window_moves = window_moves_;
  return s;
}

}  // namespace poiplan::map_common
