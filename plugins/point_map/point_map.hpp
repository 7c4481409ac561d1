// The point-based baseline: the shared log-odds occupancy grid plus one
// nanoflann k-d tree over the centres of all occupied voxels, rebuilt after
// every insert that flips a voxel. distance(p) is the exact distance to the
// nearest occupied voxel centre with the unit gradient away from it, valid
// everywhere in the grid once anything is occupied (source kField); out of the
// grid, or with nothing occupied, invalid.
//
// Memory: 3 bytes of occupancy per voxel, plus about 32 bytes per occupied voxel
// (its centre, index and tree share).
//
// Thread safety: const queries may run concurrently with each other, never with
// a mutating call.
#pragma once

#include <optional>
#include <vector>

#include "map_params.hpp"
#include "occupancy_grid.hpp"
#include "occupancy_map.hpp"
#include "point_kdtree.hpp"
#include "poiplan/map.hpp"
#include "poiplan/params.hpp"

namespace poiplan::point_map {

struct PointMapConfig {
  map_common::OccupancyConfig occupancy;
  double inflation = 0.1;  ///< [m] collision-check inflation, one voxel
  /// @throw ConfigError naming the bad value.
  void validate() const;
};

ParamSchema pointMapSchema();
PointMapConfig pointMapConfig(const ParamSet& params);

class PointMap final : public map_common::OccupancyMap {
 public:
  PointMap(const ParamSet& params, const PluginContext& context);
  explicit PointMap(const PointMapConfig& config);

  void reset(const Box3& bounds_W) override;

  bool isInflatedOccupied(const Vec3& p_W) const override;
  /// Reads the band's rows directly (VoxelGrid::forEachBlockVoxel): the same answers as
  /// isInflatedOccupied at every point, at a few instructions a voxel.
  void inflatedOccupancyBlock(const Vec3& first_W, const Vec3i& size,
                              std::uint8_t* out) const override;
  DistanceResult distance(const Vec3& p_W) const override;
  std::optional<Vec3> closestObstacle(const Vec3& p_W) const override;

  double bandWidth() const override;
  MapStats stats() const override;

 private:
  /// isInflatedOccupied of voxel `index`: occupied, or its centre within the inflation of the
  /// nearest occupied voxel centre.
  bool inflatedAt(std::uint32_t index) const;
  void applyChanges(const map_common::OccupancyChanges& changes) override;
  void shiftLayers(const map_common::VoxelGrid& before, const Vec3i& shift) override;
  /// The nearest occupied voxel centre to p within the grid.
  std::optional<Vec3> nearest(const Vec3& p_W) const;

  PointMapConfig config_;
  std::vector<std::uint32_t> occupied_;  ///< occupied voxels, in the tree's order
  map_common::PointKdTree tree_;
};

}  // namespace poiplan::point_map
