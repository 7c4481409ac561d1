// A coarse lower bound of the collision-free distance to the goal, for the
// searchers' heuristics ("holonomic with obstacles", after Dolgov et al.,
// IJRR 2010): a Dijkstra from the goal over coarse cells of the map.
//
// Cells: cubes of `cell_voxels` map voxels, aligned with the map's voxels,
// over the query's region (the box of start and goal grown by `margin`, clipped
// to the map's bounds). A cell is BLOCKED only when every voxel of it is
// inflated-occupied or outside the map: ClearanceChecker::isFree rejects every
// such voxel, so no position a searcher accepts lies in a blocked cell. A cell
// with any voxel free is free: partly free counts as free. Inflation only (not
// d_sear) decides, because the maps' inflation is constant per voxel while
// their distances are not. Consecutive accepted positions of a search (samples
// half a voxel apart, grid moves between adjacent voxels) lie in the same or
// 26-adjacent free cells.
//
// Field: D(c) = the length of the shortest 26-connected walk of free cells
// from c to the goal's cell, edges between cell centres (h, h sqrt 2,
// h sqrt 3; corners may be cut). Built once per query (build()).
//
// The lower bound (lowerBound(p), metres), and why:
//  * A straight segment from x to y through free space: the cells it occupies
//    where it crosses the centre planes of its major axis, with the end cells,
//    are a 26-connected walk of free cells. Each step advances the major axis
//    by one cell and each other axis by at most one, so the walk's length is at
//    most kWalkRatio times the distance between the end cells' centres (worst
//    direction (1, 0.415, 0.415), where the minor steps never coincide; the
//    test checks the constant), and that distance is at most |x - y| + sqrt(3) h.
//    Hence |x - y| >= D / kWalkRatio - sqrt(3) h.
//  * The region is bounded: a path that leaves it through one of its open
//    faces (faces not on the map's bounds, which no path crosses) is at least
//    as long as the distance from p to the mirror image of the goal in that
//    face's plane.
//  * lowerBound(p) = max(|p - goal|, min(D(c_p) / kWalkRatio - sqrt(3) h, exit bound)),
//    infinity when c_p is free but not connected to the goal's cell and no
//    face is open.
//  * Admissible for straight shortest paths (open space; the tests check it
//    exhaustively), up to the stretch of a sampled path between its samples
//    (a quarter voxel), where it may graze a blocked cell's corner. A shortest path that bends around obstacles is a chain of
//    straight pieces whose walks meet in the cell of each bend, so each piece
//    adds up to sqrt(3) h of the end-cell term: with B bends the bound may
//    exceed the true length by at most B sqrt(3) h (an inflation, not proven
//    away). The tests compare it with a fine-grid Dijkstra and with an exact
//    lower bound through windows on random maps.
// Thread safety: build() mutates; the const queries may run concurrently.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "poiplan/map.hpp"

namespace poiplan::search {

struct CoarseFieldConfig {
  int cell_voxels = 3;   ///< cell edge in map voxels (h = cell_voxels * resolution)
  double margin = 5.0;   ///< [m] growth of the start/goal box on each side
};

struct CoarseFieldStats {
  std::size_t cells = 0;        ///< cells in the region
  std::size_t blocked = 0;      ///< of them, certainly blocked
  std::size_t reached = 0;      ///< free cells connected to the goal
  std::size_t voxel_queries = 0;
  double build_ms = 0.0;
};

class CoarseDistanceField {
 public:
  /// Worst ratio of the walk along a straight segment to its cells' centre distance.
  static constexpr double kWalkRatio = 1.159;
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  /// Builds the field toward `goal` over the region of `start` and `goal`.
  void build(const MapQueries& map, const Vec3& start, const Vec3& goal, const CoarseFieldConfig& config);
  bool built() const { return !dist_.empty(); }

  /// D of the cell holding p (metres along the walk); infinity when that cell is blocked or
  /// not connected; nothing (negative) outside the region.
  double cellDistance(const Vec3& p) const;
  /// The lower bound of the free-space distance from p to the goal described above; the
  /// Euclidean distance outside the region.
  double lowerBound(const Vec3& p) const;
  /// The bound without the Euclidean floor (for tests): min(walk bound, exit bound), or
  /// nothing (negative) outside the region.
  double fieldBound(const Vec3& p) const;

  double cellSize() const { return h_; }
  const Box3& region() const { return region_; }
  bool blockedCell(const Vec3& p) const;
  const CoarseFieldStats& stats() const { return stats_; }

 private:
  bool cellOf(const Vec3& p, Vec3i* c) const;
  std::size_t linear(const Vec3i& c) const {
    return (static_cast<std::size_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
  }
  double exitBound(const Vec3& p) const;

  Vec3 origin_{Vec3::Zero()};  ///< lower corner of cell (0, 0, 0)
  Vec3i dims_{Vec3i::Zero()};
  double h_ = 0.3;
  Box3 region_;
  Vec3 goal_{Vec3::Zero()};
  std::vector<float> dist_;          ///< per cell; infinity: blocked or unreached
  std::vector<std::uint8_t> blocked_;
  /// Open faces: axis (0..2) and side (0 lower, 1 upper), as the face plane's coordinate.
  std::vector<std::pair<int, double>> open_faces_;
  CoarseFieldStats stats_;
};

}  // namespace poiplan::search
