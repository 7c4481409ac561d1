#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

#include "grid_search.hpp"
#include "poiplan/safety.hpp"
#include "reference_map.hpp"

namespace poiplan::grid_search {
namespace {

using test::ReferenceMap;

State rest(const Vec3& p) { return State{p, Vec3::Zero(), Vec3::Zero()}; }

/// The defaults without the wall-clock budget: node counts end these searches, so no verdict
/// depends on how fast the machine is. Deadlines are tested with Deadline::afterChecks.
GridSearchConfig untimed() {
  GridSearchConfig c;
  c.common.time_budget_ms = 0.0;
  return c;
}

// Independent reference: Dijkstra over the free cell centres of the map (26-connected).
double dijkstra(const ReferenceMap& map, const Vec3& a, const Vec3& b) {
  const double r = map.resolution();
  const Vec3 o = map.bounds().min();
  const Vec3i dims = (map.bounds().sizes() / r).array().round().cast<int>();
  auto cell = [&](const Vec3& p) { return Vec3i(((p - o) / r).array().floor().cast<int>()); };
  auto id = [&](const Vec3i& c) { return (c.z() * dims.y() + c.y()) * dims.x() + c.x(); };
  std::vector<double> dist(static_cast<std::size_t>(dims.prod()), 1e18);
  using Item = std::pair<double, Vec3i>;
  auto cmp = [](const Item& x, const Item& y) { return x.first > y.first; };
  std::priority_queue<Item, std::vector<Item>, decltype(cmp)> q(cmp);
  const Vec3i s = cell(a), g = cell(b);
  dist[static_cast<std::size_t>(id(s))] = 0;
  q.push({0.0, s});
  while (!q.empty()) {
    auto [d, c] = q.top();
    q.pop();
    if (d > dist[static_cast<std::size_t>(id(c))]) continue;
    if (c == g) return d;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Vec3i n = c + Vec3i(dx, dy, dz);
          if (n == c || (n.array() < 0).any() || (n.array() >= dims.array()).any()) continue;
          const Vec3 centre = o + (n.cast<double>() + Vec3::Constant(0.5)) * r;
          if (n != g && map.isInflatedOccupied(centre)) continue;
          const double nd = d + r * Vec3(dx, dy, dz).norm();
          if (nd < dist[static_cast<std::size_t>(id(n))] - 1e-12) {
            dist[static_cast<std::size_t>(id(n))] = nd;
            q.push({nd, n});
          }
        }
  }
  return -1.0;
}

double gridLength(const PointList& path, const ReferenceMap& map) {
  // Length between cell centres (the endpoints of the result are the exact positions).
  double L = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec3 a = i == 0 ? map.voxelCentre(path[i]) : path[i];
    const Vec3 b = i + 2 == path.size() ? map.voxelCentre(path[i + 1]) : path[i + 1];
    L += (b - a).norm();
  }
  return L;
}

TEST(GridSearch, AStarAndJpsFindShortestGridPathsOnRandomGrids) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GridSearchConfig config = untimed();
  config.common.d_sear = 0.0;
  const Vehicle point{3.0, 2.0, 0.0};  // no body: the plain grid that Dijkstra searches
  GridSearch astar(Algorithm::kAStar, config, point);
  GridSearch jps(Algorithm::kJps, config, point);
  int solved = 0, unsolved = 0;
  std::size_t expanded_astar = 0, expanded_jps = 0;
  for (int trial = 0; trial < 120; ++trial) {
    ReferenceMap map({0.1, 0.3, 0.0});
    map.reset(Box3(Vec3(0, 0, 0), Vec3(1.6, 1.6, 0.8)));
    const double density = 0.1 + 0.8 * u(rng);
    PointList pts;
    for (double z = 0.05; z < 0.8; z += 0.1)
      for (double y = 0.05; y < 1.6; y += 0.1)
        for (double x = 0.05; x < 1.6; x += 0.1)
          if (u(rng) < density) pts.emplace_back(x, y, z);
    map.insertObstacles(pts);
    auto randomFree = [&] {
      for (;;) {
        const Vec3 p(0.05 + 0.1 * std::floor(16 * u(rng)), 0.05 + 0.1 * std::floor(16 * u(rng)),
                     0.05 + 0.1 * std::floor(8 * u(rng)));
        if (!map.isInflatedOccupied(p)) return p;
      }
    };
    const Vec3 a = randomFree(), b = randomFree();
    const double ref = dijkstra(map, a, b);
    const SearchResult ra = astar.searchGridPath(map, rest(a), rest(b), Deadline());
    const SearchResult rj = jps.searchGridPath(map, rest(a), rest(b), Deadline());
    if (ref < 0) {
      EXPECT_EQ(ra.status, SearchStatus::kNoPath) << trial;
      EXPECT_EQ(rj.status, SearchStatus::kNoPath) << trial;
      ++unsolved;
      continue;
    }
    ++solved;
    ASSERT_TRUE(ra.ok()) << trial << ra.message;
    ASSERT_TRUE(rj.ok()) << trial << rj.message;
    EXPECT_NEAR(gridLength(ra.waypoints, map), ref, 1e-6) << trial;
    EXPECT_NEAR(gridLength(rj.waypoints, map), ref, 1e-6) << trial;
    expanded_astar += ra.expanded_nodes;
    expanded_jps += rj.expanded_nodes;
  }
  // Jump points only: JPS expands fewer nodes overall (not on every small grid).
  EXPECT_LT(expanded_jps, expanded_astar);
  EXPECT_GT(solved, 60);
  EXPECT_GT(unsolved, 3);
}

class GridSearchScenes : public ::testing::TestWithParam<Algorithm> {};

TEST_P(GridSearchScenes, DoorInAWallWithClearanceLimitsAndPois) {
  ReferenceMap map({0.1, 0.5, 0.0});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(6, 4, 2)));
  PointList wall;
  for (const auto& p : map.boxPoints(Box3(Vec3(2.95, 0, 0), Vec3(3.05, 4, 2))))
    if (!(std::abs(p.y() - 2.0) < 0.4 && std::abs(p.z() - 1.0) < 0.4)) wall.push_back(p);
  map.insertObstacles(wall);
  GridSearch search(GetParam(), untimed(), Vehicle{});
  const State start = rest(Vec3(1, 1, 0.5)), goal = rest(Vec3(5, 3.2, 1.5));
  const SearchResult r = search.search(map, start, goal, Deadline());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT((r.trajectory.sample(0).p - start.p).norm(), 1e-9);
  EXPECT_LT((r.trajectory.sample(r.trajectory.duration()).p - goal.p).norm(), 1e-6);
  double clearance = 1e9;
  for (const auto& s : r.trajectory.sampleEvery(0.01)) {
    EXPECT_LE(s.v.norm(), 3.0 + 1e-6);
    EXPECT_LE(s.a.norm(), 2.0 + 1e-6);
    for (const auto& o : wall) clearance = std::min(clearance, (s.p - o).norm());
  }
  EXPECT_GE(clearance, 0.2 - 0.5 * std::sqrt(3.0) * 0.1 - 0.025);
  ASSERT_FALSE(r.pois.empty());
  for (const auto& p : r.pois) {
    EXPECT_EQ(map.occupancy(p), Occupancy::kOccupied);
    EXPECT_TRUE(map.isVoxelCentre(p));
  }
  // Every expanded waypoint inside the band has its closest obstacle among the POIs.
  for (const auto& w : r.waypoints) {
    const auto d = map.distance(w);
    const auto c = map.closestObstacle(w);
    if (!c || !(d.distance < map.bandWidth())) continue;  // inside the band only
    EXPECT_NE(std::find_if(r.pois.begin(), r.pois.end(), [&](const Vec3& p) { return (p - *c).norm() < 1e-9; }),
              r.pois.end());
  }
}

TEST_P(GridSearchScenes, StatusesForBadEndpointsAndUnreachableGoals) {
  ReferenceMap map({0.1, 0.5, 0.0});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(4, 2, 1)));
  map.insertBox(Box3(Vec3(1.95, 0, 0), Vec3(2.05, 2, 1)));  // a full wall
  GridSearch search(GetParam(), untimed(), Vehicle{});
  EXPECT_EQ(search.search(map, rest(Vec3(2.0, 1, 0.5)), rest(Vec3(3.5, 1, 0.5)), Deadline()).status,
            SearchStatus::kStartInfeasible);
  EXPECT_EQ(search.search(map, rest(Vec3(0.5, 1, 0.5)), rest(Vec3(2.1, 1, 0.5)), Deadline()).status,
            SearchStatus::kGoalInfeasible);
  EXPECT_EQ(search.search(map, rest(Vec3(0.5, 1, 0.5)), rest(Vec3(9, 1, 0.5)), Deadline()).status,
            SearchStatus::kGoalInfeasible);
  const SearchResult r = search.search(map, rest(Vec3(0.5, 1, 0.5)), rest(Vec3(3.5, 1, 0.5)), Deadline());
  EXPECT_EQ(r.status, SearchStatus::kNoPath) << r.message;
  EXPECT_EQ(search.search(map, rest(Vec3(0.5, 1, 0.5)), rest(Vec3(3.5, 1, 0.5)),
                          Deadline::expiredNow())
                .status,
            SearchStatus::kBudgetExceeded);
  // A deadline that expires after a few polls ends the search (a count, not the clock).
  const SearchResult late = search.search(map, rest(Vec3(0.5, 1, 0.5)), rest(Vec3(3.5, 1, 0.5)),
                                          Deadline::afterChecks(3));
  EXPECT_EQ(late.status, SearchStatus::kBudgetExceeded) << late.message;
  if (GetParam() == Algorithm::kAStar) {
    GridSearchConfig tiny = untimed();
    tiny.max_nodes = 16;
    EXPECT_EQ(GridSearch(GetParam(), tiny, Vehicle{})
                  .search(map, rest(Vec3(0.5, 1, 0.5)), rest(Vec3(3.5, 1, 0.5)), Deadline())
                  .status,
              SearchStatus::kBudgetExceeded);
  }
}

INSTANTIATE_TEST_SUITE_P(Both, GridSearchScenes, ::testing::Values(Algorithm::kAStar, Algorithm::kJps),
                         [](const ::testing::TestParamInfo<Algorithm>& p) { return std::string(toString(p.param)); });

// Issue 17, fault 3: a grid path hugs its clearance, so with d_sear alone (0.2 m, less than
// the body radius plus half a voxel diagonal) its trajectory touched the occupied voxels in
// the safety check's body sweep. The searcher keeps the body's clearance itself.
TEST(GridSearch, TrajectoriesPassTheBodyCheckAmongPillars) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(1.0, 7.0), uy(-1.5, 1.5);
  GridSearchConfig config = untimed();
  config.common.d_sear = 0.2;
  const Vehicle vehicle{2.0, 2.0, 0.15};
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    ReferenceMap map({0.1, 0.5, 0.0});
    map.reset(Box3(Vec3(-0.5, -2.5, 0), Vec3(8.5, 2.5, 2.0)));
    PointList pts;
    for (int k = 0; k < 10; ++k) {
      const double cx = ux(rng), cy = uy(rng);
      for (double x = cx - 0.2; x <= cx + 0.2; x += 0.1)
        for (double y = cy - 0.2; y <= cy + 0.2; y += 0.1)
          for (double z = 0.05; z < 2.0; z += 0.1)
            pts.push_back(map.voxelCenter(Vec3(x, y, z)));
    }
    map.insertObstacles(pts);
    for (const Algorithm a : {Algorithm::kAStar, Algorithm::kJps}) {
      GridSearch search(a, config, vehicle);
      const SearchResult r = search.search(map, rest(Vec3(0.05, 0.05, 1.05)),
                                           rest(Vec3(8.05, 0.05, 1.05)), Deadline());
      if (!r.ok()) continue;
      ++checked;
      const SafetyReport safety = checkSafety(r.trajectory, map, vehicle);
      EXPECT_TRUE(safety.collision_free) << toString(a) << " trial " << trial << ": "
                                         << safety.reason;
    }
  }
  EXPECT_GE(checked, 16);
}

}  // namespace
}  // namespace poiplan::grid_search
