// A small 26-connected grid A* over a map's inflated occupancy, inside a
// local box: what the EgoPlanner-style optimizer uses to find a collision-free
// detour around a colliding stretch of the trajectory. It is the shared grid A*
// of the grid searchers (search_common/grid_astar.hpp) over the box's voxels,
// with the octile heuristic: a shortest 26-connected voxel path.
#pragma once

#include <cstddef>

#include "poiplan/map.hpp"

namespace poiplan::optim {

struct LocalAstarConfig {
  double margin = 2.0;            ///< the search box is the endpoints' box grown by this [m]
  std::size_t max_expansions = 20000;
};

/// Voxel-centre path from `from` to `to` avoiding map.isInflatedOccupied (and the map's
/// bounds), or an empty list when there is none inside the box or the goal is not reached
/// within max_expansions expansions. The start's voxel may be occupied.
PointList localAstar(const MapQueries& map, const Vec3& from, const Vec3& to,
                     const LocalAstarConfig& config = {});

}  // namespace poiplan::optim
