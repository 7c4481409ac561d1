// 3-D voxel traversal of a segment (Amanatides and Woo, "A fast voxel traversal
// algorithm for ray tracing", Eurographics 1987).
//
// The segment is first clipped to the grid; then every voxel it passes through
// is visited once, in order from `from` to `to`. The step count per axis is
// fixed up front (the difference of the end voxels' coordinates), so the walk
// ends exactly in the end voxel whatever the floating-point rounding of the
// crossing parameters.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "voxel_grid.hpp"

namespace poiplan::map_common {

/// Clips the segment a..b (voxel units) to the box [0, dims]; false when it misses the box.
inline bool clipSegmentToGrid(const Vec3i& dims, Vec3& a, Vec3& b) {
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (a[k] < 0.0 || a[k] >= dims[k]) return false;
      continue;
    }
    double ta = (0.0 - a[k]) / d[k], tb = (dims[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  const Vec3 a0 = a;
  a = a0 + t0 * d;
  b = a0 + t1 * d;
  return true;
}

/// Visits the voxels along from_W -> to_W (clipped to the grid) with visit(index).
/// The voxel containing `to_W` is visited only when `include_last`; nothing is visited
/// when the segment misses the grid. Returns the number of voxels visited.
template <class Visit>
int traverseSegment(const VoxelGrid& grid, const Vec3& from_W, const Vec3& to_W, bool include_last,
                    Visit&& visit) {
  if (grid.empty()) return 0;
  Vec3 a = grid.toVoxelUnits(from_W), b = grid.toVoxelUnits(to_W);
  if (!a.allFinite() || !b.allFinite()) return 0;
  // The end voxel is "last" only when it lies in the grid; a segment cut short by the
  // grid's faces has its last visited voxel on the border, and that one is visited.
  const bool ends_inside = (b.array() >= 0.0).all() && (b.array() < grid.dims().cast<double>().array()).all();
  if (!clipSegmentToGrid(grid.dims(), a, b)) return 0;
  const Vec3 d = b - a;
  const Vec3i& n = grid.dims();
  const std::ptrdiff_t stride[3] = {1, grid.strideY(), grid.strideZ()};
  constexpr double kInf = std::numeric_limits<double>::infinity();

  int c0[3], remaining[3];
  std::ptrdiff_t step[3];
  double t_max[3], t_delta[3];
  for (int k = 0; k < 3; ++k) {
    c0[k] = std::clamp(int(std::floor(a[k])), 0, n[k] - 1);
    const int c1 = std::clamp(int(std::floor(b[k])), 0, n[k] - 1);
    remaining[k] = std::abs(c1 - c0[k]);
    if (remaining[k] == 0 || d[k] == 0.0) {
      remaining[k] = 0;
      step[k] = 0;
      t_max[k] = kInf;
      t_delta[k] = kInf;
      continue;
    }
    const bool up = c1 > c0[k];
    step[k] = up ? stride[k] : -stride[k];
    t_delta[k] = 1.0 / std::abs(d[k]);
    t_max[k] = (up ? (c0[k] + 1.0 - a[k]) : (a[k] - c0[k])) * t_delta[k];
  }
  std::ptrdiff_t idx = std::ptrdiff_t(grid.index(c0[0], c0[1], c0[2]));
  const int total = remaining[0] + remaining[1] + remaining[2];
  for (int i = 0; i < total; ++i) {
    visit(std::uint32_t(idx));
    // An axis whose steps are used up gets t_max = inf, so it is never chosen again.
    int k = (t_max[0] <= t_max[1]) ? 0 : 1;
    if (t_max[2] < t_max[k]) k = 2;
    idx += step[k];
    t_max[k] = (--remaining[k] > 0) ? t_max[k] + t_delta[k] : kInf;
  }
  if (include_last || !ends_inside) {
    visit(std::uint32_t(idx));
    return total + 1;
  }
  return total;
}

}  // namespace poiplan::map_common
