#include "local_astar.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>

namespace poiplan::optim {

PointList localAstar(const MapQueries& map, const Vec3& from, const Vec3& to,
                     const LocalAstarConfig& config) {
  const double res = map.resolution();
  const Vec3 origin = map.voxelCenter(from.cwiseMin(to) - Vec3::Constant(config.margin));
  const Vec3 top = to.cwiseMax(from) + Vec3::Constant(config.margin);
  const Eigen::Vector3i size = (((top - origin) / res).array().ceil().cast<int>() + 1).matrix();
  const auto index = [&](const Eigen::Vector3i& c) {
    return (static_cast<long>(c.z()) * size.y() + c.y()) * size.x() + c.x();
  };
  const auto cell = [&](const Vec3& p) {
    return Eigen::Vector3i(((p - origin) / res).array().round().cast<int>().matrix());
  };
  const auto centre = [&](const Eigen::Vector3i& c) { return Vec3(origin + c.cast<double>() * res); };
  const auto inside = [&](const Eigen::Vector3i& c) {
    return (c.array() >= 0).all() && (c.array() < size.array()).all();
  };
  const auto blocked = [&](const Eigen::Vector3i& c) {
    const Vec3 p = centre(c);
    return map.occupancy(p) == Occupancy::kOutOfBounds || map.isInflatedOccupied(p);
  };
  const Eigen::Vector3i start = cell(from), goal = cell(to);
  if (!inside(start) || !inside(goal) || blocked(goal)) return {};

  struct Node {
    double f;
    long id;
    bool operator>(const Node& o) const { return f > o.f; }
  };
  std::priority_queue<Node, std::vector<Node>, std::greater<Node>> open;
  std::unordered_map<long, double> g;
  std::unordered_map<long, long> parent;
  std::unordered_map<long, Eigen::Vector3i> cells;
  const long sid = index(start), gid = index(goal);
  g[sid] = 0.0;
  cells[sid] = start;
  open.push({(goal - start).cast<double>().norm(), sid});
  std::size_t expansions = 0;
  while (!open.empty() && expansions < config.max_expansions) {
    const Node n = open.top();
    open.pop();
    if (n.id == gid) break;
    const Eigen::Vector3i c = cells[n.id];
    const double gc = g[n.id];
    if (n.f - (goal - c).cast<double>().norm() > gc + 1e-9) continue;  // stale entry
    ++expansions;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (!dx && !dy && !dz) continue;
          const Eigen::Vector3i nc = c + Eigen::Vector3i(dx, dy, dz);
          if (!inside(nc)) continue;
          const long id = index(nc);
          const double ng = gc + std::sqrt(double(dx * dx + dy * dy + dz * dz));
          auto it = g.find(id);
          if (it != g.end() && it->second <= ng) continue;
          // The start may lie in the inflated occupancy (a colliding trajectory); leave it.
          if (blocked(nc)) continue;
          g[id] = ng;
          parent[id] = n.id;
          cells[id] = nc;
          open.push({ng + (goal - nc).cast<double>().norm(), id});
        }
  }
  if (!parent.count(gid) && gid != sid) return {};
  PointList path;
  for (long id = gid;; id = parent[id]) {
    path.push_back(centre(cells[id]));
    if (id == sid) break;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

}  // namespace poiplan::optim
