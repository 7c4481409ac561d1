// A distance-to-goal field that does not leak through thin walls (issue 24, third attempt):
// the length of the shortest free walk on the map's own voxel grid, bounded from below on cells
// of one or two voxels.
//
// Fine grid: the map's voxels (edge r, anchored at bounds().min()); a voxel is FREE when it is
// inside the map and not inflated-occupied (its centre's isInflatedOccupied, which holds for
// the whole voxel). The reference length G(v) of a free voxel v is the shortest 26-connected
// walk of free voxels from v to the goal's voxel, steps between centres (r, r sqrt2, r sqrt3).
// Every position a searcher accepts lies in a free voxel, and consecutive samples of a search
// (at most half a voxel apart) lie in the same or 26-adjacent voxels, so a path the search can
// return gives a walk of free voxels: G is a lower bound of the grid length of any such path.
//
// Cells: cubes of k = cell_voxels voxels (k = 1 or 2), aligned with the voxels, over the
// query's region (the start/goal box grown by `margin`, clipped to the map). Each cell keeps the
// free mask of its k^3 voxels (all read in bulk, MapQueries::inflatedOccupancyBlock, once the
// goal's voxel is known free). The edge from cell A to a 26-neighbour B is OPEN when some free
// voxel of A is 26-adjacent to some free voxel of B. With k = 2 every two voxels of a cell
// are 26-adjacent, so the cells a free walk visits form an open cell walk and,
// conversely, an open cell walk holds a free voxel walk: the cells see exactly the fine grid's
// connectivity, a cell straddling a wall cannot join its two sides unless a voxel path does
// (the first field's leak). D(c) = the shortest open cell walk from c to the goal's cell, steps
// between cell centres (h, h sqrt2, h sqrt3, h = k r), by Dijkstra.
//
// The bound B(p) for p in free voxel v (gridBound(), metres):
//   B = max(O(v), min(D(c_v) - s, X(v))),
// O = the octile distance from v to the goal voxel (G in free space), X = the exit bound (a walk
// that leaves the region through an open face, one not on the map's bounds, is at least the
// octile distance from v to the mirror image of the goal voxel in that face: the octile norm is
// symmetric in each axis), s = the slack of the cells: 0 for k = 1, where D = G exactly
// (always tight); 2 sqrt3 r for k = 2. sqrt3 r is the octile length of the offsets of v and of
// the goal voxel from their cells' centres, enough for a straight walk; every bend of a walk
// can add up to that again, and a voxel walk that zigzags across a cell face at every step (a
// tube one voxel wide) makes D exceed G by a growing amount. So for k = 2, B <= G is NOT
// proven: with slack sqrt3 r, 2.8 % of the samples of the random test maps (thin turned walls
// with windows) were above G, by up to 0.16 m; with 2 sqrt3 r, 4 of 210,000 over 7 seeds, by
// at most 5 mm. k = 1 is the proven lower bound.
// Outside the region B = O. A free cell not connected to the goal's with no open face: infinity
// (the goal is not reachable on the fine grid).
//
// Thread safety: build() mutates; the const queries may run concurrently.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "poiplan/map.hpp"

namespace poiplan::search {

struct FreePathFieldConfig {
  int cell_voxels = 2;  ///< k: cell edge in map voxels, 1 (exact) or 2
  double margin = 2.0;  ///< [m] growth of the start/goal box on each side
};

struct FreePathFieldStats {
  std::size_t cells = 0;          ///< cells in the region
  std::size_t reached = 0;        ///< cells the Dijkstra settled
  std::size_t voxel_queries = 0;  ///< voxels read (MapQueries::inflatedOccupancyBlock points)
  double build_ms = 0.0;
};

class FreePathField {
 public:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  /// Builds the field toward `goal` over the region of `start` and `goal`. The goal's voxel
  /// should be free; when it is not, every cell is unreached (only the exit bound is left).
  void build(const MapQueries& map, const Vec3& start, const Vec3& goal, const FreePathFieldConfig& config);
  bool built() const { return !dist_.empty(); }

  /// The lower bound B(p) of the fine grid's free-walk length to the goal (above) [m].
  double gridBound(const Vec3& p) const;
  /// D of the cell holding p [m]; infinity when not reached; negative outside the region.
  double cellDistance(const Vec3& p) const;
  /// The centre of the cell `lookahead` metres down the shortest cell walk from p's cell (the
  /// goal when the walk ends sooner); nothing when p's cell is outside or not reached.
  std::optional<Vec3> waypoint(const Vec3& p, double lookahead) const;
  /// The octile distance between the voxels of p and of the goal [m].
  double octileToGoal(const Vec3& p) const;

  int cellVoxels() const { return k_; }
  const Box3& region() const { return region_; }
  const FreePathFieldStats& stats() const { return stats_; }

 private:
  Vec3i voxelOf(const Vec3& p) const;
  double octile(const Vec3i& a, const Vec3i& b) const;
  double exitBound(const Vec3i& v) const;
  /// The free mask of one cell (MapQueries::inflatedOccupancyBlock over its voxels in the map).
  std::uint8_t readMask(const MapQueries& map, const Vec3i& cell);
  /// The free masks of every cell of the region, one layer of cells per block read.
  void readAllMasks(const MapQueries& map);

  double r_ = 0.1;
  int k_ = 2;
  Vec3 map_origin_{Vec3::Zero()};
  Vec3i map_voxels_{Vec3i::Zero()};
  Vec3i first_{Vec3i::Zero()};  ///< region's first cell (in cells from the map origin)
  Vec3i dims_{Vec3i::Zero()};   ///< region's cells per axis
  Box3 region_;
  Vec3i goal_voxel_{Vec3i::Zero()};
  std::vector<float> dist_;
  std::vector<std::uint8_t> parent_;  ///< per reached cell: direction() of its parent; 13 none
  Vec3 goal_{Vec3::Zero()};
  std::vector<std::uint16_t> mask_;  ///< per cell: free mask; kUnread when not read yet
  /// Open faces: axis and the face plane's coordinate in voxel units (from the map origin).
  std::vector<std::pair<int, double>> open_faces_;
  FreePathFieldStats stats_;
  std::vector<std::uint8_t> block_;  ///< readAllMasks: one layer of cells' inflated occupancy
};

}  // namespace poiplan::search
