#include "voxel_grid.hpp"

#include <climits>
#include <sstream>

#include "poiplan/error.hpp"

namespace poiplan::map_common {

namespace {
std::string boxText(const Box3& b) {
  std::ostringstream s;
  s << "[" << b.min().x() << ", " << b.min().y() << ", " << b.min().z() << "] .. [" << b.max().x()
    << ", " << b.max().y() << ", " << b.max().z() << "]";
  return s.str();
}
}  // namespace

VoxelGrid::VoxelGrid(const Box3& bounds_W, double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw ConfigError("resolution = " + std::to_string(resolution) + " m: must be positive");
  const Vec3 extent = bounds_W.max() - bounds_W.min();
  if (!bounds_W.min().allFinite() || !bounds_W.max().allFinite() || !(extent.minCoeff() > 0.0))
    throw ConfigError("map bounds " + boxText(bounds_W) +
                      " are empty or not finite: give a box with max > min on every axis");
  double count = 1.0;
  for (int a = 0; a < 3; ++a) {
    // The small tolerance keeps 4 m / 0.1 m at 40 voxels despite rounding.
    const double n = std::ceil(extent[a] / resolution - 1e-9);
    count *= n;
    if (n > kMaxDim || count > double(kMaxVoxels)) {
      std::ostringstream s;
      s << "map bounds " << boxText(bounds_W) << " at resolution " << resolution << " m need "
        << std::ceil(extent.x() / resolution) << " x " << std::ceil(extent.y() / resolution)
        << " x " << std::ceil(extent.z() / resolution) << " voxels; at most " << kMaxVoxels
        << " voxels and " << kMaxDim
        << " per axis are allowed: shrink the box or use a coarser resolution";
      throw ConfigError(s.str());
    }
    dims_[a] = int(n);
  }
  origin_ = anchor_ = bounds_W.min();
  resolution_ = resolution;
  inv_resolution_ = 1.0 / resolution;
  size_ = std::size_t(dims_.x()) * dims_.y() * dims_.z();
}

Vec3i VoxelGrid::coordOf(const Vec3& p_W) const {
  const Vec3 u = toVoxelUnits(p_W);
  Vec3i c;
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor(u[a]);
    // Keep the conversion defined for far-away or NaN points: they land out of bounds.
    c[a] = (f >= -1e9 && f <= 1e9) ? int(f) : INT_MIN;
  }
  return c;
}

Vec3i VoxelGrid::coord(std::uint32_t index) const {
  const std::uint32_t nx = std::uint32_t(dims_.x()), ny = std::uint32_t(dims_.y());
  const std::uint32_t linear =
      index >= ring_ ? std::uint32_t(index - ring_) : std::uint32_t(index + size_ - ring_);
  const std::uint32_t xy = linear % (nx * ny);
  return Vec3i(int(xy % nx), int(xy / nx), int(linear / (nx * ny)));
}

VoxelGrid VoxelGrid::shifted(const Vec3i& shift) const {
  VoxelGrid g = *this;
  if (size_ == 0) return g;
  g.offset_ = offset_ + shift;
  // From the anchor, so that many moves do not accumulate rounding.
  g.origin_ = anchor_ + g.offset_.cast<double>() * resolution_;
  const auto n = std::int64_t(size_);
  const std::int64_t linear =
      shift.x() + std::int64_t(dims_.x()) * (shift.y() + std::int64_t(dims_.y()) * shift.z());
  g.ring_ = std::size_t(((std::int64_t(ring_) + linear) % n + n) % n);
  return g;
}

}  // namespace poiplan::map_common
