// A small 26-connected grid A* over a map's inflated occupancy, inside a
// local box: what the EgoPlanner-style optimizer uses to find a collision-free
// detour around a colliding stretch of the trajectory.
#pragma once

#include <cstddef>

#include "poiplan/map.hpp"

namespace poiplan::optim {

struct LocalAstarConfig {
  double margin = 2.0;            ///< the search box is the endpoints' box grown by this [m]
  std::size_t max_expansions = 20000;
};

/// Voxel-centre path from `from` to `to` avoiding map.isInflatedOccupied, or
/// an empty list when there is none inside the box or the budget runs out.
PointList localAstar(const MapQueries& map, const Vec3& from, const Vec3& to,
                     const LocalAstarConfig& config = {});

}  // namespace poiplan::optim
