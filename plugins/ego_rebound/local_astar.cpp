#include "local_astar.hpp"

#include <algorithm>

#include "poiplan/search_common/grid_astar.hpp"

namespace poiplan::optim {

PointList localAstar(const MapQueries& map, const Vec3& from, const Vec3& to,
                     const LocalAstarConfig& config) {
  // The box's cells are the map's voxels (their centres coincide), the endpoints' box grown by
  // the margin.
  const double res = map.resolution();
  const Vec3 origin = map.voxelCenter(from.cwiseMin(to) - Vec3::Constant(config.margin));
  const Vec3 top = to.cwiseMax(from) + Vec3::Constant(config.margin);
  const Vec3i size = (((top - origin) / res).array().ceil().cast<int>() + 1).matrix();
  const auto cell = [&](const Vec3& p) {
    return Vec3i(((p - origin) / res).array().round().cast<int>().matrix());
  };
  const auto centre = [&](const Vec3i& c) { return Vec3(origin + c.cast<double>() * res); };

  search::GridAstar astar;
  astar.reset(size);
  const Vec3i start = cell(from), goal = cell(to);
  if (!astar.cells.inside(start) || !astar.cells.inside(goal)) return {};
  struct Problem {
    const MapQueries& map;
    decltype(centre)& centre_of;
    Vec3i goal;
    std::uint8_t evaluate(const Vec3i& c) const {
      const Vec3 p = centre_of(c);
      return map.occupancy(p) == Occupancy::kOutOfBounds || map.isInflatedOccupied(p)
                 ? search::GridCells::kBlocked
                 : 0;
    }
    std::int64_t heuristic(const Vec3i& c) const { return search::grid_cost::octile(c, goal); }
    void expanded(const search::GridNode&) {}
    bool expired() const { return false; }
  } problem{map, centre, goal};
  if (problem.evaluate(goal) != 0) return {};
  // The start may lie in the inflated occupancy (a colliding trajectory): it is expanded anyway.
  search::GridAstarOptions options;
  options.max_expansions = static_cast<std::int64_t>(config.max_expansions);
  options.max_nodes = std::numeric_limits<std::int32_t>::max();
  options.goal_may_be_blocked = false;
  const search::GridAstarOutcome out = astar.run(problem, start, goal, options);
  if (out.stop != search::GridAstarStop::kReached) return {};
  PointList path;
  for (std::int32_t i = out.reached; i >= 0; i = astar.nodes[static_cast<std::size_t>(i)].parent)
    path.push_back(centre(astar.nodes[static_cast<std::size_t>(i)].cell));
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace poiplan::optim
