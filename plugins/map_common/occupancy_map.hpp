// What the three map plugins share as a Map: the log-odds occupancy grid, inserts that hand
// the voxels whose state flipped to the map's distance layer, the occupancy queries, and the
// timing of the last insert. A map derives from it and supplies the distance layer.
//
// Rolling window (OccupancyConfig::rolling): reset(bounds) then allocates only a window of
// window_xy x window_xy x window_z metres (whole bricks of 8 voxels on the axes it rolls
// along; an axis where the box is no larger keeps the box) on the box's voxel lattice, and
// every insertFrame() first re-centres it on the sensor when the sensor is window_recentre
// or more off centre along an axis (by whole bricks, as near the centre as they allow).
// A move (moveWindow) clears every voxel that leaves, moves the grids on their rings (no
// copy, voxel_grid.hpp), and has the distance layer recompute what can have changed: the
// voxels within its reach of the face the window left (their obstacles may have gone) and of
// the face it entered by (they see the obstacles that stayed) (shiftLayers). The window stays within the box, except that it may
// reach up to 7 voxels beyond the box's upper faces so that it moves by whole bricks.
// Memory is the window's, whatever the box and the flight.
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

  /// Rolling maps: moves the window so that it is centred on `p_W` as nearly as whole bricks
  /// and the box allow, when `p_W` is window_recentre or more off centre along an axis; true
  /// when it moved.
  bool recentre(const Vec3& p_W);
  /// Rolling maps: moves the window by `shift` voxels (multiples of 8 on axes it rolls along,
  /// 0 on the others), keeping it within the allowed range. @throw std::logic_error otherwise.
  void moveWindow(const Vec3i& shift);
  bool rolling() const { return occupancy_.config().rolling; }

 protected:
  /// Hands the voxels that flipped in one insert to the distance layer.
  virtual void applyChanges(const OccupancyChanges& changes) = 0;
  /// The window has moved by `shift` voxels from `before` to occupancyGrid().grid(), and the
  /// voxels that left are unknown now: the layer clears its own storage of them (under
  /// `before`), follows the grid, and recomputes the voxels within its reach of the face
  /// the window left and of the face it entered by.
  virtual void shiftLayers(const VoxelGrid& before, const Vec3i& shift) = 0;
  /// Allocates the grid (the window when rolling); the derived reset() calls it first.
  /// @throw ConfigError.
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
  double last_move_ms_ = 0.0;
  std::size_t window_moves_ = 0;
  Vec3i max_offset_{Vec3i::Zero()};  ///< rolling: the window's largest offset on the lattice
};

}  // namespace poiplan::map_common
