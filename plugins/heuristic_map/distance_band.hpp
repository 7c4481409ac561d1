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
// Storage: 4 bytes per voxel (three signed 8-bit offsets and a flag byte), so
// the band radius is at most kMaxRadius voxels.
//
// Thread safety: const methods may run concurrently; the rest need exclusive access.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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
  /// Runs the raise and lower waves until the queue is empty; returns the voxels processed.
  std::size_t update();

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
  void lower(const Entry& e, std::uint32_t index);
  void raise(const Entry& e, std::uint32_t index);
  bool closestIsObstacle(std::uint32_t index, const Cell& c) const {
    const std::ptrdiff_t o =
        std::ptrdiff_t(index) + c.dx + c.dy * grid_.strideY() + c.dz * grid_.strideZ();
    return (cells_[std::size_t(o)].flags & kObstacle) != 0;
  }

  VoxelGrid grid_;
  int band_sq_ = 0;
  std::vector<Cell> cells_;
  std::vector<std::vector<Entry>> buckets_;  ///< bucket k: voxels queued at squared distance k
  std::size_t queued_ = 0;
  int next_bucket_ = 0;  ///< no non-empty bucket below this one
};

}  // namespace poiplan::heuristic_map
