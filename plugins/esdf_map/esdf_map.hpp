// The ESDF baseline (Fast-Planner style): the shared log-odds occupancy grid
// plus an exact Euclidean distance field from the Felzenszwalb-Huttenlocher
// transform (edt.hpp), truncated at d_map (untruncated when d_map <= 0).
//
// What is recomputed per insert: nothing when no voxel flipped; otherwise,
// truncated, the box around the flipped voxels grown by d_map (the only voxels
// whose truncated distance can change), transformed over that box grown by
// d_map once more (every obstacle within d_map of it); untruncated, the whole map.
//
// The field stores one distance per voxel centre, to the nearest occupied voxel
// centre. distance(p) interpolates it trilinearly with the analytic gradient of
// the interpolant (not unit length); it is valid everywhere in the grid: beyond the
// truncation it reads d_map with zero gradient, a lower bound of the truth, as a
// truncated ESDF does. Untruncated with no obstacle at all: invalid. Out of the
// grid: invalid.
//
// closestObstacle(p) searches the occupancy grid around p within the field's
// distance; it is known inside the truncation (untruncated: within
// kMaxClosestSearch voxels).
//
// Memory: 3 bytes of occupancy + 4 bytes of distance per voxel, plus the
// transform's scratch box while it runs.
//
// Thread safety: const queries may run concurrently with each other, never with
// a mutating call.
#pragma once

#include <optional>

#include "edt.hpp"
#include "map_params.hpp"
#include "occupancy_grid.hpp"
#include "occupancy_map.hpp"
#include "storage.hpp"
#include "poiplan/map.hpp"
#include "poiplan/params.hpp"

namespace poiplan::esdf_map {

struct EsdfMapConfig {
  map_common::OccupancyConfig occupancy;
  double d_map = 1.0;      ///< [m] truncation; Fast-Planner sets it to the optimizer's d_opt (1.0)
  double inflation = 0.1;  ///< [m] collision-check inflation, one voxel

  bool truncated() const { return d_map > 0.0; }
  /// @throw ConfigError naming the values that do not fit together and the fix.
  void validate() const;
};

ParamSchema esdfMapSchema();
EsdfMapConfig esdfMapConfig(const ParamSet& params);

class EsdfMap final : public map_common::OccupancyMap {
 public:
  /// Half-size of the search cube of closestObstacle() in an untruncated field [voxels].
  static constexpr int kMaxClosestSearch = 20;

  EsdfMap(const ParamSet& params, const PluginContext& context);
  explicit EsdfMap(const EsdfMapConfig& config);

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

  /// Distance stored for a voxel centre [m].
  float voxelDistance(std::uint32_t index) const { return distance_[index]; }
  /// Voxels transformed by the last insert (0 when nothing flipped).
  std::size_t lastRecomputedVoxels() const { return last_recomputed_; }

 private:
  /// isInflatedOccupied of voxel `index`: occupied, or its distance within the inflation.
  bool inflatedAt(std::uint32_t index) const {
    if (inflationSq() == 0) return occupancyGrid().isOccupied(index);
    const double d = distance_[index] / config_.occupancy.resolution;
    return d * d <= inflationSq() + 1e-3;
  }
  void applyChanges(const map_common::OccupancyChanges& changes) override;
  void shiftLayers(const map_common::VoxelGrid& before, const Vec3i& shift) override;
  /// Recomputes the field over voxels [lo, hi] (inclusive), reading obstacles in [in_lo, in_hi].
  void recompute(const Vec3i& lo, const Vec3i& hi, const Vec3i& in_lo, const Vec3i& in_hi);

  EsdfMapConfig config_;
  map_common::VoxelVector<float> distance_;  ///< [m] per voxel
  std::vector<float> box_;       ///< scratch: squared distances over the transformed box
  EdtScratch scratch_;
  std::size_t last_recomputed_ = 0;
};

}  // namespace poiplan::esdf_map
