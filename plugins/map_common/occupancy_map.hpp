// What the three map plugins share as a Map: the log-odds occupancy grid, inserts that hand
// the voxels whose state flipped to the map's distance layer, the occupancy queries, and the
// timing of the last insert. A map derives from it and supplies the distance layer.
//
// Thread safety: as every Map, const queries may run concurrently with each other, never
// with a mutating call.
#pragma once

#include "occupancy_grid.hpp"
#include "occupied_bricks.hpp"
#include "poiplan/map.hpp"

namespace poiplan::map_common {

class OccupancyMap : public Map {
 public:
  /// @throw ConfigError when the occupancy configuration is invalid.
  OccupancyMap(const OccupancyConfig& config, double inflation);

  void insertFrame(const SensorFrame& frame) final;
  void insertObstacles(const PointList& points_W) final;
  Occupancy occupancy(const Vec3& p_W) const final { return occupancy_.occupancy(p_W); }
  double resolution() const final { return occupancy_.config().resolution; }
  Box3 bounds() const final { return occupancy_.grid().bounds(); }
  /// Exact at any distance, from the brick index (occupied_bricks.hpp), not from the band.
  std::optional<Vec3> closestObstacleWithin(const Vec3& p_W, double radius_m) const final;

  const OccupancyGrid& occupancyGrid() const { return occupancy_; }

 protected:
  /// Hands the voxels that flipped in one insert to the distance layer.
  virtual void applyChanges(const OccupancyChanges& changes) = 0;
  /// Allocates the grid; the derived reset() calls it first. @throw ConfigError.
  void resetOccupancy(const Box3& bounds_W);
  /// Voxel and occupied counts, the grid's memory, the last insert's duration.
  MapStats occupancyStats() const;
  /// Squared inflation radius in voxels (map_params.hpp inflationSqVoxels).
  int inflationSq() const { return inflation_sq_; }

 private:
  /// Applies the pending changes to the brick index and the distance layer, then clears them.
  void commitChanges();

  OccupancyGrid occupancy_;
  OccupiedBricks bricks_;
  OccupancyChanges changes_;
  int inflation_sq_ = 0;
  double last_update_ms_ = 0.0;
  double last_occupancy_ms_ = 0.0, last_distance_ms_ = 0.0;  ///< the two parts of it
  std::size_t last_changed_voxels_ = 0;
};

}  // namespace poiplan::map_common
