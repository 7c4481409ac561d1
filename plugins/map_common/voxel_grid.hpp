// Geometry of a dense voxel grid: world <-> voxel coordinates <-> linear index.
//
// Voxel (x, y, z) covers [origin + (x, y, z) * r, origin + (x + 1, y + 1, z + 1) * r)
// and has its centre at origin + (x + 0.5, y + 0.5, z + 0.5) * r. The linear index
// runs x fastest, then y, then z. Indices are 32-bit: the voxel count is capped at
// kMaxVoxels so that every index, and kNoVoxel, fits.
//
// A grid can be a window that moves over a fixed lattice (a rolling map): shifted()
// moves the origin by whole voxels, and the index is the linear position plus a ring
// offset, modulo the voxel count N. The index is then a linear function of the voxel's
// coordinates on the fixed lattice, modulo N, so that
//   - a voxel that stays in the window keeps its index (and its storage): moving costs
//     clearing what leaves, not copying the grid;
//   - two voxels of one window never share an index (their linear positions differ by
//     less than N);
//   - a step to a neighbour is the same stride as in a fixed grid, taken modulo N
//     (step()); a row of x is contiguous in storage except across the one seam where the
//     index wraps from N - 1 to 0 (next()).
// A grid that never moved has ring offset 0 and is exactly the fixed grid.
//
// Thread safety: immutable after construction.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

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
    const std::size_t i =
        std::size_t(x + dims_.x() * (std::ptrdiff_t(y) + std::ptrdiff_t(dims_.y()) * z)) + ring_;
    return std::uint32_t(i >= size_ ? i - size_ : i);
  }
  std::uint32_t index(const Vec3i& c) const { return index(c.x(), c.y(), c.z()); }
  Vec3i coord(std::uint32_t index) const;
  Vec3 centre(const Vec3i& c) const {
    return origin_ + (c.cast<double>() + Vec3::Constant(0.5)) * resolution_;
  }
  Vec3 centre(std::uint32_t index) const { return centre(coord(index)); }

  /// The index `delta` linear positions from `index` (a neighbour: delta = dx + dy * strideY()
  /// + dz * strideZ()), modulo the voxel count. |delta| must be below size().
  std::uint32_t step(std::uint32_t index, std::ptrdiff_t delta) const {
    std::ptrdiff_t i = std::ptrdiff_t(index) + delta;
    const std::ptrdiff_t n = std::ptrdiff_t(size_);
    i += i < 0 ? n : 0;
    i -= i >= n ? n : 0;
    return std::uint32_t(i);
  }
  /// The index of voxel (x + 1, y, z) given that of (x, y, z).
  std::uint32_t next(std::uint32_t index) const {
    return index + 1 == size_ ? 0u : index + 1;
  }
  /// Whether indices can wrap (the window has moved): then index arithmetic must use
  /// step() and next(); otherwise plain strides stay in range.
  bool wraps() const { return ring_ != 0; }
  /// Ring offset: the index of voxel (0, 0, 0).
  std::size_t ring() const { return ring_; }
  /// Voxels the window has moved since construction.
  const Vec3i& offset() const { return offset_; }

  /// The same lattice and dims with the window moved by `shift` voxels: the origin moves by
  /// shift * resolution and every voxel in both windows keeps its index.
  VoxelGrid shifted(const Vec3i& shift) const;
  /// Calls f(y, z, x0, x1) for each run x0..x1 (inclusive) of row (y, z) of this grid whose
  /// voxels lie outside the same window moved by `offset` voxels, i.e. c + offset falls outside
  /// [0, dims) on some axis. With offset = -shift on the old grid: the voxels that leave; with
  /// offset = +shift on the new grid: the voxels that enter.
  template <class F>
  void forEachRowOutside(const Vec3i& offset, F&& f) const {
    const auto in = [&](int c, int a) { return c + offset[a] >= 0 && c + offset[a] < dims_[a]; };
    const int nx = dims_.x();
    // The x range that stays inside along x: [keep_lo, keep_hi].
    const int keep_lo = std::max(0, -offset.x()), keep_hi = std::min(nx - 1, nx - 1 - offset.x());
    for (int z = 0; z < dims_.z(); ++z)
      for (int y = 0; y < dims_.y(); ++y) {
        if (!in(y, 1) || !in(z, 2) || keep_lo > keep_hi) {
          f(y, z, 0, nx - 1);
          continue;
        }
        if (keep_lo > 0) f(y, z, 0, keep_lo - 1);
        if (keep_hi < nx - 1) f(y, z, keep_hi + 1, nx - 1);
      }
  }
  /// The block of points first_W + step * (i, j, k), 0 <= i < size.x() (fastest), j <
  /// size.y(), k < size.z() (MapQueries::inflatedOccupancyBlock's order): out[n] = f(index of
  /// the voxel holding point n), and 0 for a point outside the grid or not finite. Each point is
  /// computed, and its voxel found, with the very operations of indexOf(first_W + step *
  /// Vec3(i, j, k)), so the voxels are exactly indexOf's, first_W on a voxel centre or not;
  /// but the coordinate along an axis depends on one of i, j, k only, so it is computed once
  /// per axis position, and a row costs a table read and an add per point. Nothing is written
  /// when a size is not positive.
  template <class F>
  void forEachBlockVoxel(const Vec3& first_W, double step, const Vec3i& size, std::uint8_t* out,
                         F&& f) const {
    if (size.x() <= 0 || size.y() <= 0 || size.z() <= 0) return;
    std::vector<int> axes[3];  // per axis position: the voxel coordinate, -1 outside
    for (int a = 0; a < 3; ++a) {
      axes[a].resize(static_cast<std::size_t>(size[a]));
      for (int t = 0; t < size[a]; ++t) {
        const double u = (first_W[a] + step * double(t) - origin_[a]) * inv_resolution_;
        axes[a][static_cast<std::size_t>(t)] = u >= 0.0 && u < dims_[a] ? int(u) : -1;
      }
    }
    const int* xs = axes[0].data();
    const std::size_t nx = static_cast<std::size_t>(size.x());
    for (int k = 0; k < size.z(); ++k) {
      const int z = axes[2][static_cast<std::size_t>(k)];
      for (int j = 0; j < size.y(); ++j, out += nx) {
        const int y = axes[1][static_cast<std::size_t>(j)];
        if (z < 0 || y < 0) {
          std::fill(out, out + nx, std::uint8_t(0));
          continue;
        }
        // index(x, y, z) = row + x, less size_ once it reaches size_ (the seam).
        const std::size_t row =
            std::size_t(dims_.x()) * (std::size_t(y) + std::size_t(dims_.y()) * std::size_t(z)) +
            ring_;
        if (ring_ == 0) {
          for (std::size_t i = 0; i < nx; ++i)
            out[i] = xs[i] < 0 ? 0 : f(std::uint32_t(row + std::size_t(xs[i])));
        } else {
          for (std::size_t i = 0; i < nx; ++i) {
            if (xs[i] < 0) {
              out[i] = 0;
              continue;
            }
            const std::size_t v = row + std::size_t(xs[i]);
            out[i] = f(std::uint32_t(v >= size_ ? v - size_ : v));
          }
        }
      }
    }
  }
  /// Calls f(first, count) for the one or two runs of consecutive indices that hold voxels x0
  /// to x1 of row (y, z) (two when the row crosses the seam).
  template <class F>
  void forEachSpanInRow(int y, int z, int x0, int x1, F&& f) const {
    if (x1 < x0) return;
    const std::size_t first = index(x0, y, z), count = std::size_t(x1 - x0 + 1);
    if (first + count <= size_) {
      f(first, count);
    } else {
      f(first, size_ - first);
      f(std::size_t(0), first + count - size_);
    }
  }

 private:
  Vec3 origin_{Vec3::Zero()};
  Vec3i dims_{Vec3i::Zero()};
  double resolution_ = 1.0;
  double inv_resolution_ = 1.0;
  std::size_t size_ = 0;
  std::size_t ring_ = 0;  ///< index of voxel (0, 0, 0), in [0, size_)
  Vec3 anchor_{Vec3::Zero()};    ///< the origin before any shift: the lattice
  Vec3i offset_{Vec3i::Zero()};  ///< shifts so far [voxels]: origin = anchor + offset * r
};

}  // namespace poiplan::map_common
