// The long-term map's bounded distance band (paper §3.2.1): for every voxel
// within d_map of an obstacle voxel, the offset to its closest obstacle voxel.
//
// Updated incrementally in the manner of Lau, Sprunk and Burgard, "Efficient
// grid-based spatial representations for robots: an update algorithm of
// Euclidean distance maps and Voronoi diagrams" (RAS 2013), in 3-D and
// truncated: a voxel that turns occupied starts a lower wave that hands its
// index to the neighbours it is closer to; a voxel that turns free starts a
// raise wave that clears every voxel whose closest obstacle it was, and the
// valid voxels at the rim of the cleared region lower back into it. Both waves
// run in one priority queue of buckets keyed by squared voxel distance and stop
// at the band edge, so the work is proportional to the part of the band that
// changes. Propagation is over the 26-neighbourhood.
//
// A batch of changes that is dense in its bounding box (a known scene inserted
// at once) is instead applied by recomputing that box grown by the radius with
// a separable, truncated transform (three 1-D passes of windowed minima, the
// z pass over a ring of planes): the same exact distances in streaming memory
// order, where the wavefronts touch the band voxel by voxel in queue order, a
// cache miss each on a large map. update() estimates both costs and takes the
// smaller (kWavefrontCostRatio); setMethod() forces one.
//
// Storage: 4 bytes per voxel (three signed 8-bit offsets and a flag byte), so
// the band radius is at most kMaxRadius voxels, plus one bit per voxel marking the
// obstacles, which the rebuild scans instead of the cells.
//
// Thread safety: const methods may run concurrently; the rest need exclusive access.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage.hpp"
#include "voxel_grid.hpp"

namespace poiplan::heuristic_map {

using map_common::VoxelGrid;

class DistanceBand {
 public:
  /// Offsets are 8-bit; one value is the "no obstacle" marker.
  static constexpr int kMaxRadius = 126;
  struct Cell {
    std::int8_t dx = kNone, dy = 0, dz = 0;  ///< closest obstacle voxel minus this voxel
    std::uint8_t flags = 0;
    static constexpr std::int8_t kNone = -128;
    bool known() const { return dx != kNone; }
    int sqDistance() const { return dx * dx + dy * dy + dz * dz; }
  };
  static constexpr std::size_t kBytesPerVoxel = sizeof(Cell);

  /// Why a band of `d_map` [m] cannot be stored at `resolution`, or nothing when it can.
  static std::optional<std::string> checkRadius(double d_map, double resolution);
  /// Allocates the band over `grid` with radius `d_map` [m]: voxels whose centre lies
  /// within d_map of an obstacle voxel's centre are in the band.
  /// @throw ConfigError when d_map / resolution exceeds kMaxRadius.
  void reset(const VoxelGrid& grid, double d_map);

  /// Queue a voxel turning occupied or free; update() applies the queued changes.
  void setObstacle(std::uint32_t index);
  void removeObstacle(std::uint32_t index);
  /// Applies the queued changes; returns the voxels processed (popped, or recomputed).
  std::size_t update();
  /// Follows a rolling window to `moved` (the grid shifted by `shift` voxels), with no change
  /// pending: the voxels that left are forgotten, and the layers within the radius of the two
  /// faces that moved are rebuilt (the rest of the band cannot have changed).
  void shift(const VoxelGrid& moved, const Vec3i& shift);

  enum class Method { kAuto, kWavefront, kRebuild };
  /// Cost of a voxel the wavefronts process over a voxel the rebuild recomputes, measured
  /// on depth frames, LiDAR scans and wall patches in the forest (docs/maps.md). kAuto
  /// rebuilds when box volume < ratio * min(changes * ball volume, box volume).
  static constexpr double kWavefrontCostRatio = 6.0;
  /// kAuto by default; the others force one way (tests, benchmarks).
  void setMethod(Method method) { method_ = method; }
  /// Whether the last update() rebuilt a box instead of running the wavefronts.
  bool lastUpdateRebuilt() const { return last_rebuilt_; }

  const VoxelGrid& grid() const { return grid_; }
  /// Largest squared distance in the band [voxels^2].
  int bandSq() const { return band_sq_; }
  const Cell& cell(std::uint32_t index) const { return cells_[index]; }
  bool isObstacle(std::uint32_t index) const { return (cells_[index].flags & kObstacle) != 0; }
  std::size_t memoryBytes() const;

 private:
  enum Flag : std::uint8_t { kObstacle = 1, kRaise = 2 };
  struct Entry {
    std::uint16_t x, y, z;
  };
  void push(const Entry& e, int key);
  void push(std::uint32_t index, int key);
  void notePending(const Vec3i& c);
  /// Frees queue and scratch storage beyond a small share of the grid, so that one large
  /// update does not leave the band holding it.
  void trimScratch();
  /// Recomputes every cell in [lo, hi] from the obstacles within the radius of the box.
  void rebuild(const Vec3i& lo, const Vec3i& hi);
  /// The same for a box a few voxels thick along x (a layer of a window move along x), with
  /// the same result cell for cell: its scratch rows run along y, so that the y and z passes
  /// work on rows of the box's length instead of rows a few voxels long.
  void rebuildThinX(const Vec3i& lo, const Vec3i& hi);
  void lower(const Entry& e, std::uint32_t index);
  void raise(const Entry& e, std::uint32_t index);
  bool closestIsObstacle(std::uint32_t index, const Cell& c) const {
    const std::uint32_t o =
        grid_.step(index, c.dx + c.dy * grid_.strideY() + c.dz * grid_.strideZ());
    return (cells_[o].flags & kObstacle) != 0;
  }

  VoxelGrid grid_;
  int band_sq_ = 0;
  map_common::VoxelVector<Cell> cells_;
  map_common::VoxelVector<std::uint64_t>
      obstacle_bits_;                        ///< bit i: voxel i is an obstacle (rebuild's x pass)
  std::vector<std::vector<Entry>> buckets_;  ///< bucket k: voxels queued at squared distance k
  std::size_t queued_ = 0;
  int next_bucket_ = 0;  ///< no non-empty bucket below this one
  int radius_ = 0;       ///< floor(sqrt(band_sq_)) [voxels]
  double ball_ = 0.0;    ///< voxels within the band radius of one voxel (approximately)
  Method method_ = Method::kAuto;
  std::size_t pending_ = 0;  ///< changes queued since the last update()
  Vec3i pending_lo_{Vec3i::Zero()}, pending_hi_{Vec3i::Zero()};
  bool last_rebuilt_ = false;
  // Scratch of rebuild(): one plane of the x pass, a ring of 2 r + 1 planes of the y pass.
  map_common::VoxelVector<std::int16_t> sq_x_, sq_y_;
  map_common::VoxelVector<std::int8_t> dx_x_, dx_y_, dy_y_;
  std::vector<std::uint8_t> live_x_, live_y_;  ///< per chunk of 32 voxels: anything within r
  std::vector<Cell> seam_row_;  ///< rebuild(): a row of a moved window that crosses the seam
};

}  // namespace poiplan::heuristic_map
