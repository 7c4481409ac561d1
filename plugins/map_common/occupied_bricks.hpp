// A coarse index of the occupied voxels, for "the occupied voxel closest to p within r" at
// any distance, not only inside a distance band (issue 12: POIs out to d_opt).
//
// The grid is cut into bricks of 8 x 8 x 8 voxels. Each brick keeps one bit per voxel (eight
// 64-bit words, one per z layer, bit x + 8 y: one cache line, aligned). Apart from them, in a
// dense array (8 bricks to a cache line), a summary of each brick: the number of bits set and
// the bounding box of the set voxels, kept exact by set and clear. An insert hands it the
// voxels whose occupied state flipped, so keeping it costs a few bit operations per flip.
// A query visits the bricks that the sphere of radius r touches, nearest first, skips the
// empty ones, those farther than the best voxel found so far and those whose voxels' box is,
// without reading their lines, and measures only the set bits of the others: the answer is
// exact (brute force over the occupied voxel centres).
//
// Memory: 72 bytes per 512 voxels (0.14 byte per voxel).
// Thread safety: const queries may run concurrently; set/clear/reset need exclusive access.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "occupancy_grid.hpp"
#include "voxel_grid.hpp"

namespace poiplan::map_common {

class OccupiedBricks {
 public:
  static constexpr int kEdge = 8;  ///< voxels per brick edge

  /// Sizes the index for `grid`, every voxel free.
  void reset(const VoxelGrid& grid);
  void set(std::uint32_t voxel);
  void clear(std::uint32_t voxel);
  /// Applies the flips of one insert.
  void apply(const OccupancyChanges& changes);
  /// Follows the grid's window to `moved` (= grid.shifted(shift)), `shift` a multiple of
  /// kEdge on every axis: bricks are indexed on a ring as the voxels are (voxel_grid.hpp),
  /// so a brick that stays keeps its storage, and a brick that leaves is emptied and serves
  /// one that enters.
  void shift(const VoxelGrid& moved, const Vec3i& shift);

  /// The occupied voxel whose centre is closest to p among those at most `radius` [m] from
  /// it, with that distance; nothing when there is none (or p is not finite).
  struct Closest {
    std::uint32_t voxel = kNoVoxel;
    double distance = 0.0;  ///< [m] from p to the voxel centre
  };
  std::optional<Closest> closestWithin(const Vec3& p_W, double radius) const;

  std::size_t occupiedCount() const { return occupied_; }
  std::size_t memoryBytes() const {
    return bricks_.capacity() * sizeof(Brick) + summaries_.capacity() * sizeof(Summary);
  }

 private:
  /// One cache line: a query reads the line of a brick only once its count says it is not
  /// empty (issue 23: with the count inside, 72 bytes, every brick in reach cost a line).
  struct alignas(64) Brick {
    std::array<std::uint64_t, kEdge> layers{};  ///< bit x + 8 y of layer z
  };
  static_assert(sizeof(Brick) == 64);
  /// What a query reads of a brick before its line: how many bits are set and the box of
  /// their voxels, in voxels within the brick (lo <= hi where count > 0; else unused).
  struct Summary {
    std::uint16_t count = 0;  ///< at most 512
    std::array<std::uint8_t, 3> lo{}, hi{};
  };
  static_assert(sizeof(Summary) == 8);
  /// The box of the bits of `brick` (count > 0), from its words.
  static void boxOf(const Brick& brick, Summary* s);
  /// Linear index of brick (bx, by, bz), x fastest as the voxels'.
  std::size_t brickIndex(int bx, int by, int bz) const {
    const std::size_t i =
        static_cast<std::size_t>(bx) +
        static_cast<std::size_t>(brick_dims_.x()) *
            (static_cast<std::size_t>(by) +
             static_cast<std::size_t>(brick_dims_.y()) * static_cast<std::size_t>(bz)) +
        ring_;
    return i >= bricks_.size() ? i - bricks_.size() : i;
  }
  /// Brick index and bit of a voxel.
  void locate(std::uint32_t voxel, std::size_t* brick, int* layer, int* bit) const;

  VoxelGrid grid_;
  Vec3i brick_dims_{Vec3i::Zero()};
  std::vector<Brick> bricks_;
  std::vector<Summary> summaries_;  ///< of bricks_[i]
  std::size_t ring_ = 0;  ///< index of brick (0, 0, 0), as VoxelGrid's ring
  std::size_t occupied_ = 0;
};

}  // namespace poiplan::map_common
