#include <gtest/gtest.h>

#include <map>
#include <queue>

#include "poiplan/bspline_fit.hpp"
#include "rebound_optimizer.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::optim;

namespace {
/// A box x in [4.9, 5.1], y in [-half_width, half_width], z in [0, 3] in the brute-force test map.
PluginPtr<Map> wallMap(PluginRegistry& registry, double half_width = 1.5) {
  const auto& info = registry.find(PluginKind::kMap, "test_map");
  auto map = registry.makeMap("test_map", ParamSet::defaults(info.descriptor.schema, "m"), {});
  map->reset(Box3(Vec3(-1, -5, 0), Vec3(11, 5, 3)));
  PointList wall;
  for (double x = 4.95; x < 5.1; x += 0.1)
    for (double y = -half_width + 0.05; y < half_width; y += 0.1)
      for (double z = 0.05; z < 3.0; z += 0.1) wall.emplace_back(x, y, z);
  map->insertObstacles(wall);
  return map;
}

/// Rest to rest along y = 0.2, z = 1.5, fitted as the planner fits a search result.
BSplineTrajectory straightLine() {
  PolyTrajectory line;
  line.append(PolySegment::minimumJerk(State{Vec3(0, 0.2, 1.5)}, State{Vec3(10, 0.2, 1.5)}, 7.0));
  return fitBSpline(line, 0.12);
}
}  // namespace

namespace {
/// Brute force: Dijkstra over the voxel centres of the box [lo, hi] (26-connected, Euclidean steps,
/// a centre usable when in bounds and not inflated-occupied), from a's voxel to b's.
double dijkstraLength(const MapQueries& map, const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi) {
  const double r = map.resolution();
  using Key = std::array<int, 3>;
  auto key = [&](const Vec3& p) {
    return Key{static_cast<int>(std::lround(p.x() / r - 0.5)), static_cast<int>(std::lround(p.y() / r - 0.5)),
               static_cast<int>(std::lround(p.z() / r - 0.5))};
  };
  auto centre = [&](const Key& k) { return Vec3((k[0] + 0.5) * r, (k[1] + 0.5) * r, (k[2] + 0.5) * r); };
  std::map<Key, double> dist;
  using Item = std::pair<double, Key>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  const Key s = key(a), g = key(b);
  dist[s] = 0.0;
  q.push({0.0, s});
  while (!q.empty()) {
    const auto [d, k] = q.top();
    q.pop();
    if (d > dist[k]) continue;
    if (k == g) return d;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Key n{k[0] + dx, k[1] + dy, k[2] + dz};
          const Vec3 c = centre(n);
          if (n == k || (c.array() < lo.array()).any() || (c.array() > hi.array()).any()) continue;
          if (map.occupancy(c) == Occupancy::kOutOfBounds || map.isInflatedOccupied(c)) continue;
          const double nd = d + r * std::sqrt(double(dx * dx + dy * dy + dz * dz));
          const auto it = dist.find(n);
          if (it == dist.end() || nd < it->second - 1e-12) {
            dist[n] = nd;
            q.push({nd, n});
          }
        }
  }
  return -1.0;
}
}  // namespace

TEST(LocalAstar, ShortestVoxelPathAroundTheWallAsDijkstra) {
  auto registry = test::testRegistry();
  auto map = wallMap(*registry, 0.6);
  const Vec3 from(4.05, 0.15, 1.45), to(5.95, -0.05, 1.55);
  LocalAstarConfig config;
  config.margin = 1.0;
  const PointList path = localAstar(*map, from, to, config);
  ASSERT_GE(path.size(), 2u);
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec3 step = (path[i + 1] - path[i]) / map->resolution();
    EXPECT_LE(step.cwiseAbs().maxCoeff(), 1.0 + 1e-9) << i;  // 26-neighbours
    EXPECT_FALSE(map->isInflatedOccupied(path[i + 1])) << i;
    length += (path[i + 1] - path[i]).norm();
  }
  EXPECT_NEAR(path.front().x(), from.x(), 1e-9);
  EXPECT_NEAR(path.back().y(), to.y(), 1e-9);
  // The box searched: the endpoints' box grown by the margin, in voxel centres.
  const Vec3 lo = from.cwiseMin(to) - Vec3::Constant(config.margin + 0.051);
  const Vec3 hi = from.cwiseMax(to) + Vec3::Constant(config.margin + 0.051);
  const double ref = dijkstraLength(*map, from, to, lo, hi);
  ASSERT_GT(ref, 0.0);
  EXPECT_NEAR(length, ref, 1e-6);
  // No way round inside a box too small to leave the wall: an empty path.
  config.margin = 0.2;
  EXPECT_TRUE(localAstar(*map, from, to, config).empty());
}

TEST(ReboundPairs, AnchorOnSurfaceAndDirectionTowardsDetour) {
  auto registry = test::testRegistry();
  auto map = wallMap(*registry);
  const auto traj = straightLine();
  const auto& q = traj.controlPoints();
  std::vector<std::vector<ReboundPair>> pairs;
  const std::size_t added = addReboundPairs(*map, traj, &pairs, LocalAstarConfig{}, 1.0);
  ASSERT_GT(added, 0u);
  std::size_t with_pairs = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (std::abs(q[i].x() - 5.0) > 0.5) {
      EXPECT_TRUE(pairs[i].empty()) << "control point " << i << " is far from the wall";
      continue;
    }
    if (pairs[i].empty()) continue;
    ++with_pairs;
    const auto& pv = pairs[i].front();
    EXPECT_NEAR(pv.v.norm(), 1.0, 1e-9);
    EXPECT_FALSE(map->isInflatedOccupied(pv.p));                  // p is outside...
    EXPECT_TRUE(map->isInflatedOccupied(pv.p - 0.05 * pv.v));     // ...right at the surface
    EXPECT_LT((q[i] - pv.p).dot(pv.v), 0.05);                     // q is at or behind it
    EXPECT_GT(std::abs(pv.v.y()) + std::abs(pv.v.z()), 0.5);     // escapes sideways or over, not along x
  }
  EXPECT_GE(with_pairs, 1u);
  // Calling again adds nothing: those points have their pairs.
  EXPECT_EQ(addReboundPairs(*map, traj, &pairs, LocalAstarConfig{}, 1.0), 0u);
}

TEST(ReboundOptimizer, PushesTheTrajectoryOutOfAPillar) {
  auto registry = test::testRegistry();
  auto map = wallMap(*registry, 0.3);  // a 0.2 x 0.6 m pillar the line cuts at y = 0.2
  PluginContext ctx;
  ReboundOptimizer opt(ParamSet::defaults(ReboundOptimizer::schema(), "ego"), ctx);
  const auto initial = straightLine();
  const auto collisions = [&](const BSplineTrajectory& t) {
    int n = 0;
    for (const auto& s : t.sampleEvery(0.01)) n += map->isInflatedOccupied(s.p) ? 1 : 0;
    return n;
  };
  ASSERT_GT(collisions(initial), 0);
  const auto r = opt.optimize(*map, initial, OptimizeRequest{Deadline(), 1.0, 1.0});
  EXPECT_EQ(collisions(r.trajectory), 0) << r.stop_reason << " it " << r.iterations << " cost " << r.initial_cost.total() << " -> " << r.final_cost.total() << " obst " << r.final_cost.obstacle;
  EXPECT_LT((r.trajectory.endState().p - initial.endState().p).norm(), 1e-9);
  EXPECT_LT(r.final_cost.obstacle, r.initial_cost.obstacle + 1e-12);
}

TEST(ReboundOptimizer, LeavesAFreeTrajectoryWithoutObstacleTerms) {
  auto registry = test::testRegistry();
  auto map = wallMap(*registry);
  PluginContext ctx;
  ReboundOptimizer opt(ParamSet::defaults(ReboundOptimizer::schema(), "ego"), ctx);
  PointList q;  // passes the wall at y = 2.0: 0.45 m from its end, never colliding
  for (int i = 0; i < 3; ++i) q.emplace_back(0, 2.0, 1.5);
  for (int i = 1; i < 20; ++i) q.emplace_back(10.0 * i / 20, 2.0, 1.5);
  for (int i = 0; i < 3; ++i) q.emplace_back(10, 2.0, 1.5);
  const auto r = opt.optimize(*map, BSplineTrajectory(q, 0.2), OptimizeRequest{});
  EXPECT_DOUBLE_EQ(r.final_cost.obstacle, 0.0);
  // No distance information: the path is not pushed to d_opt = 1 m from the wall's end.
  double min_y = 1e9;
  for (const auto& s : r.trajectory.sampleEvery(0.01)) min_y = std::min(min_y, s.p.y());
  EXPECT_LT(min_y, 2.05);
}

// The rebound objective (pair terms + the shared smoothness, feasibility and
// workspace terms) with pairs whose escape direction points into the floor:
// the workspace term stops the control points at the box.
TEST(ReboundObjective, WorkspaceBoundResistsPairsPointingIntoTheFloor) {
  PointList q;
  for (int i = 0; i < 3; ++i) q.emplace_back(0, 0, 0.5);
  for (int i = 1; i < 20; ++i) q.emplace_back(0.5 * i, 0, 0.5);
  for (int i = 0; i < 3; ++i) q.emplace_back(10, 0, 0.5);
  const BSplineTrajectory initial(q, 0.25);
  std::vector<std::vector<ReboundPair>> pairs(q.size());
  for (std::size_t i = 8; i <= 14; ++i)
    pairs[i].push_back({Vec3(q[i].x(), 0, 0.6), Vec3(0, 0, -1)});
  LbfgsConfig config;
  config.weights.lambda_o = 10.0;
  const Box3 box(Vec3(-1, -5, 0.15), Vec3(11, 5, 2.85));
  const auto run = [&](const std::optional<Box3>& workspace) {
    const SplineObjective f(initial, config.weights, Vehicle{}, pairTerm(pairs, 1.0), workspace);
    return minimiseWithLbfgs(f, config, Deadline());
  };
  const auto bounded = run(box), unbounded = run(std::nullopt);
  double zb = 1e9, zu = 1e9;
  for (const auto& p : bounded.trajectory.controlPoints()) zb = std::min(zb, p.z());
  for (const auto& p : unbounded.trajectory.controlPoints()) zu = std::min(zu, p.z());
  EXPECT_LT(zu, 0.15 - 0.1);  // the pairs want z <= -0.4
  // The box holds up to the penalty's equilibrium excursion,
  // lambda_o (d_opt - d) / lambda_b = 10 (1 - 0.45) / 1000 = 5.5 mm.
  EXPECT_GE(zb, 0.15 - 0.0055 - 0.001);
  EXPECT_LT(zb, 0.2);
}
