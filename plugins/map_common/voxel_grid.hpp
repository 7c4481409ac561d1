// Geometry of a dense voxel grid: world <-> voxel coordinates <-> linear index.
//
// Voxel (x, y, z) covers [origin + (x, y, z) * r, origin + (x + 1, y + 1, z + 1) * r)
// and has its centre at origin + (x + 0.5, y + 0.5, z + 0.5) * r. The linear index
// runs x fastest, then y, then z. Indices are 32-bit: the voxel count is capped at
// kMaxVoxels so that every index, and kNoVoxel, fits.
//
// Thread safety: immutable after construction.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "poiplan/types.hpp"

namespace poiplan::map_common {

inline constexpr std::uint32_t kNoVoxel = 0xffffffffu;

class VoxelGrid {
 public:
  /// 2^27 voxels: 0.9 GB at 7 bytes per voxel, e.g. 200 x 200 x 33 m at 0.1 m.
  static constexpr std::size_t kMaxVoxels = std::size_t(1) << 27;
  /// Voxel coordinates travel as 16-bit numbers in the distance update queues.
  static constexpr int kMaxDim = 65535;

  /// An empty grid: every point is out of bounds.
  VoxelGrid() = default;
  /// Covers `bounds_W` with voxels of `resolution`, anchored at bounds_W.min(); the
  /// grid's own bounds round the extent up to whole voxels.
  /// @throw ConfigError when the box is empty or not finite, or needs more than kMaxVoxels.
  VoxelGrid(const Box3& bounds_W, double resolution);

  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  double resolution() const { return resolution_; }
  const Vec3& origin() const { return origin_; }
  const Vec3i& dims() const { return dims_; }
  Box3 bounds() const { return Box3(origin_, origin_ + dims_.cast<double>() * resolution_); }
  std::ptrdiff_t strideY() const { return dims_.x(); }
  std::ptrdiff_t strideZ() const { return std::ptrdiff_t(dims_.x()) * dims_.y(); }

  /// Continuous voxel coordinates of p: voxel x spans [x, x + 1).
  Vec3 toVoxelUnits(const Vec3& p_W) const { return (p_W - origin_) * inv_resolution_; }
  bool contains(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < dims_.x() && y < dims_.y() && z < dims_.z();
  }
  bool contains(const Vec3i& c) const { return contains(c.x(), c.y(), c.z()); }
  /// Voxel coordinates of p (not bounds checked; NaN maps to INT_MIN).
  Vec3i coordOf(const Vec3& p_W) const;
  /// Index of the voxel containing p, or kNoVoxel when p is outside the grid or not finite.
  std::uint32_t indexOf(const Vec3& p_W) const {
    const double ux = (p_W.x() - origin_.x()) * inv_resolution_;
    const double uy = (p_W.y() - origin_.y()) * inv_resolution_;
    const double uz = (p_W.z() - origin_.z()) * inv_resolution_;
    // Written so that NaN fails; inside the grid truncation is floor.
    if (!(ux >= 0.0 && uy >= 0.0 && uz >= 0.0 && ux < dims_.x() && uy < dims_.y() &&
          uz < dims_.z()))
      return kNoVoxel;
    return index(int(ux), int(uy), int(uz));
  }
  std::uint32_t index(int x, int y, int z) const {
    return std::uint32_t(x + dims_.x() * (std::ptrdiff_t(y) + std::ptrdiff_t(dims_.y()) * z));
  }
  std::uint32_t index(const Vec3i& c) const { return index(c.x(), c.y(), c.z()); }
  Vec3i coord(std::uint32_t index) const;
  Vec3 centre(const Vec3i& c) const {
    return origin_ + (c.cast<double>() + Vec3::Constant(0.5)) * resolution_;
  }
  Vec3 centre(std::uint32_t index) const { return centre(coord(index)); }

 private:
  Vec3 origin_{Vec3::Zero()};
  Vec3i dims_{Vec3i::Zero()};
  double resolution_ = 1.0;
  double inv_resolution_ = 1.0;
  std::size_t size_ = 0;
};

}  // namespace poiplan::map_common
