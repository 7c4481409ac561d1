// 3-D voxel traversal of a segment (Amanatides and Woo, "A fast voxel traversal
// algorithm for ray tracing", Eurographics 1987).
//
// The segment is first clipped to the grid (clipSegment); then walkSegment
// visits every voxel it passes through once, in order from `from` to `to`. The
// step count per axis is fixed up front (the difference of the end voxels'
// coordinates), so the walk ends exactly in the end voxel whatever the
// floating-point rounding of the crossing parameters.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <type_traits>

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

/// A segment clipped to a grid, ready to walk.
struct ClippedSegment {
  Vec3 a{Vec3::Zero()}, b{Vec3::Zero()};            ///< ends in voxel units, inside the grid
  Vec3i first{Vec3i::Zero()}, last{Vec3i::Zero()};  ///< their voxels
  /// The segment's own end lies in the grid (it was not cut short by the grid's faces).
  bool ends_inside = false;
};

/// Clips from_W -> to_W to the grid; false when the segment misses it or is not finite.
inline bool clipSegment(const VoxelGrid& grid, const Vec3& from_W, const Vec3& to_W,
                        ClippedSegment* s) {
  if (grid.empty()) return false;
  s->a = grid.toVoxelUnits(from_W);
  s->b = grid.toVoxelUnits(to_W);
  if (!s->a.allFinite() || !s->b.allFinite()) return false;
  const Vec3i& n = grid.dims();
  const auto inside = [&](const Vec3& u) {
    return (u.array() >= 0.0).all() && (u.array() < n.cast<double>().array()).all();
  };
  s->ends_inside = inside(s->b);
  if (s->ends_inside) {
    // Most rays start and end in the grid: no clipping (and its divisions) for them. A ray
    // walked from beyond the grid to a sensor inside it (insertFrame) is clipped at its start
    // only: the segment leaves no face after entering, so only the faces the start lies
    // beyond can cut it, one division each.
    double t0 = 0.0;
    const Vec3 d = s->b - s->a;
    for (int k = 0; k < 3; ++k) {
      const double face = s->a[k] < 0.0 ? 0.0 : double(n[k]);
      if (s->a[k] < 0.0 || s->a[k] >= n[k]) t0 = std::max(t0, (face - s->a[k]) / d[k]);
    }
    if (t0 > 0.0) s->a += t0 * d;
  } else if (!clipSegmentToGrid(n, s->a, s->b)) {
    return false;
  }
  // Clipped, both ends lie in [0, n] up to rounding, where truncation is floor (or both clamp
  // to 0): no floor() needed.
  for (int k = 0; k < 3; ++k) {
    s->first[k] = std::clamp(int(s->a[k]), 0, n[k] - 1);
    s->last[k] = std::clamp(int(s->b[k]), 0, n[k] - 1);
  }
  return true;
}

namespace detail {
/// The state of one Amanatides-Woo walk over a clipped segment, from its first voxel: the
/// voxel index, and per axis the steps left, the index step and the ray parameter of the next
/// boundary (scalars rather than arrays, so that the loop's critical path stays in registers).
/// kWraps: the grid's indices wrap (a moved window), so each step is taken modulo the voxel
/// count (VoxelGrid::step()). walkSegment and OccupancyGrid's free-space pass both use it.
template <bool kWraps>
struct DdaWalk {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  std::ptrdiff_t idx, n;
  std::ptrdiff_t step[3];
  double t_delta[3];
  double tx, ty, tz;
  int rx, ry, rz;
  int total;  ///< steps from the first voxel to the last

  DdaWalk(const VoxelGrid& grid, const ClippedSegment& s) {
    const Vec3 d = s.b - s.a;
    const std::ptrdiff_t stride[3] = {1, grid.strideY(), grid.strideZ()};
    int remaining[3];
    double t_max[3];
    for (int k = 0; k < 3; ++k) {
      remaining[k] = std::abs(s.last[k] - s.first[k]);
      if (remaining[k] == 0 || d[k] == 0.0) {
        remaining[k] = 0;
        step[k] = 0;
        t_max[k] = t_delta[k] = kInf;
        continue;
      }
      const bool up = s.last[k] > s.first[k];
      step[k] = up ? stride[k] : -stride[k];
      t_delta[k] = 1.0 / std::abs(d[k]);
      t_max[k] = (up ? (s.first[k] + 1.0 - s.a[k]) : (s.a[k] - s.first[k])) * t_delta[k];
    }
    tx = t_max[0];
    ty = t_max[1];
    tz = t_max[2];
    rx = remaining[0];
    ry = remaining[1];
    rz = remaining[2];
    idx = std::ptrdiff_t(grid.index(s.first));
    n = std::ptrdiff_t(grid.size());
    total = rx + ry + rz;
  }

  /// One step to the next voxel. An axis whose steps are used up gets t = inf, so it is never
  /// chosen again. The choice of axis is data dependent and mispredicts as a branch: select
  /// without one.
  void advance() {
    const bool x = tx <= ty && tx <= tz;
    const bool y = !x && ty <= tz;
    const bool z = !x && !y;
    idx += (x ? step[0] : 0) + (y ? step[1] : 0) + (z ? step[2] : 0);
    if constexpr (kWraps) {
      idx += idx < 0 ? n : 0;
      idx -= idx >= n ? n : 0;
    }
    rx -= x;
    ry -= y;
    rz -= z;
    tx = x ? (rx > 0 ? tx + t_delta[0] : kInf) : tx;
    ty = y ? (ry > 0 ? ty + t_delta[1] : kInf) : ty;
    tz = z ? (rz > 0 ? tz + t_delta[2] : kInf) : tz;
  }
};

/// walkSegment's loop.
template <bool kWraps, class Visit>
int walkSegmentImpl(const VoxelGrid& grid, const ClippedSegment& s, bool include_last,
                    Visit&& visit) {
  DdaWalk<kWraps> w(grid, s);
  constexpr bool kCanStop = std::is_same_v<decltype(visit(std::uint32_t{})), bool>;
  for (int i = 0; i < w.total; ++i) {
    if constexpr (kCanStop) {
      if (!visit(std::uint32_t(w.idx))) return i + 1;
    } else {
      visit(std::uint32_t(w.idx));
    }
    w.advance();
  }
  if (include_last || !s.ends_inside) {
    visit(std::uint32_t(w.idx));
    return w.total + 1;
  }
  return w.total;
}
}  // namespace detail

/// Visits the voxels of a clipped segment with visit(index), from first to last. The last
/// voxel is visited only when `include_last` or when the grid cut the segment short (then
/// it is a border voxel the ray passes through). A visitor that returns bool ends the walk by
/// returning false (after that voxel). Returns the number of voxels visited.
template <class Visit>
int walkSegment(const VoxelGrid& grid, const ClippedSegment& s, bool include_last, Visit&& visit) {
  return grid.wraps() ? detail::walkSegmentImpl<true>(grid, s, include_last, visit)
                      : detail::walkSegmentImpl<false>(grid, s, include_last, visit);
}

/// clipSegment() and walkSegment() in one: the voxels along from_W -> to_W in the grid.
template <class Visit>
int traverseSegment(const VoxelGrid& grid, const Vec3& from_W, const Vec3& to_W, bool include_last,
                    Visit&& visit) {
  ClippedSegment s;
  if (!clipSegment(grid, from_W, to_W, &s)) return 0;
  return walkSegment(grid, s, include_last, visit);
}

}  // namespace poiplan::map_common
