#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include <cmath>
#include <limits>
#include <random>

#include "hybrid_astar.hpp"
#include "pontryagin_heuristic.hpp"
#include "reference_map.hpp"

namespace poiplan::hybrid_astar {
namespace {

using test::ReferenceMap;

constexpr double kRes = 0.1;

std::unique_ptr<ReferenceMap> makeMap(const Box3& bounds) {
  auto map = std::make_unique<ReferenceMap>(ReferenceMap::Config{kRes, 0.5, 0.0});
  map->reset(bounds);
  return map;
}

State rest(const Vec3& p) { return State{p, Vec3::Zero(), Vec3::Zero()}; }

/// The defaults without the wall-clock budget: node counts end these searches, so no verdict
/// depends on how fast the machine is. Deadlines are tested with Deadline::afterChecks.
HybridAStarConfig untimed() {
  HybridAStarConfig c;
  c.common.time_budget_ms = 0.0;
  return c;
}

double minClearance(const PolyTrajectory& traj, const PointList& obstacles) {
  double d = 1e9;
  for (const auto& s : traj.sampleEvery(0.01))
    for (const auto& o : obstacles) d = std::min(d, (s.p - o).norm());
  return d;
}

void expectValid(const SearchResult& r, const State& start, const State& goal, const Vehicle& v) {
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  EXPECT_LT((r.trajectory.sample(0).p - start.p).norm(), 1e-9);
  EXPECT_LT((r.trajectory.sample(0).v - start.v).norm(), 1e-9);
  EXPECT_LT((r.trajectory.sample(0).a - start.a).norm(), 1e-9);
  const auto end = r.trajectory.sample(r.trajectory.duration());
  EXPECT_LT((end.p - goal.p).norm(), 1e-6);
  EXPECT_LT((end.v - goal.v).norm(), 1e-6);
  EXPECT_LT((end.a - goal.a).norm(), 1e-6);
  for (const auto& s : r.trajectory.sampleEvery(0.01)) {
    EXPECT_LE(s.v.norm(), v.max_vel + 1e-6);
    EXPECT_LE(s.a.norm(), v.max_acc + 1e-6);
  }
}

TEST(HybridAStar, EmptyMapConnectsInOneShot) {
  auto map = makeMap(Box3(Vec3(0, 0, 0), Vec3(10, 4, 3)));
  HybridAStar search(untimed(), Vehicle{});
  const State start = rest(Vec3(1, 2, 1.5)), goal = rest(Vec3(9, 2, 1.5));
  const SearchResult r = search.search(*map, start, goal, Deadline());
  expectValid(r, start, goal, Vehicle{});
  EXPECT_EQ(r.expanded_nodes, 1u);
  for (const auto& s : r.trajectory.sampleEvery(0.05)) EXPECT_NEAR(s.p.y(), 2.0, 1e-9);
  EXPECT_TRUE(r.pois.empty());
}

TEST(HybridAStar, GoesAroundAWallWithClearanceAndRecordsItsPois) {
  auto map = makeMap(Box3(Vec3(0, 0, 0), Vec3(8, 6, 2)));
  const PointList wall = map->boxPoints(Box3(Vec3(3.95, 1.5, 0.0), Vec3(4.05, 4.5, 2.0)));
  map->insertObstacles(wall);
  HybridAStar search(untimed(), Vehicle{});
  const State start = rest(Vec3(2, 3, 1)), goal = rest(Vec3(6, 3, 1));
  const SearchResult r = search.search(*map, start, goal, Deadline());
  expectValid(r, start, goal, Vehicle{});
  EXPECT_GE(minClearance(r.trajectory, wall), 0.2 - 0.5 * std::sqrt(3.0) * kRes - 0.25 * kRes);
  EXPECT_GT(r.expanded_nodes, 1u);
  for (const auto& p : r.pois) EXPECT_EQ(map->occupancy(p), Occupancy::kOccupied);
  // The reported cost is the cost of the returned trajectory, and no less than the heuristic.
  EXPECT_NEAR(r.cost, search.trajectoryCost(r.trajectory), 1e-9 * r.cost);
  EXPECT_GE(r.cost, pontryaginHeuristic(start, goal, search.config().time_weight).cost);

}

TEST(HybridAStar, PoisAreTheClosestVoxelsAlongThePathOrOfEverySampleExamined) {
  // A wall across the whole map with a 0.8 m door: the path passes inside the band.
  auto map = makeMap(Box3(Vec3(0, 0, 0), Vec3(8, 6, 2)));
  PointList wall;
  for (const Vec3& p : map->boxPoints(Box3(Vec3(3.95, 0.0, 0.0), Vec3(4.05, 6.0, 2.0))))
    if (!(std::abs(p.y() - 3.0) < 0.4 && std::abs(p.z() - 1.0) < 0.4)) wall.push_back(p);
  map->insertObstacles(wall);
  HybridAStar search(untimed(), Vehicle{});
  const State start = rest(Vec3(2, 1, 1)), goal = rest(Vec3(6, 1.2, 1.2));
  const SearchResult r = search.search(*map, start, goal, Deadline());
  expectValid(r, start, goal, Vehicle{});
  // poi_source: path (the default): exactly the closest voxels of the waypoints and of the
  // trajectory's positions half a voxel apart, by brute force; none of the other samples the
  // search examined. poi_source: search records those too: a superset, and more.
  std::set<std::tuple<long, long, long>> want, got;
  const auto key = [](const Vec3& c) {
    return std::make_tuple(std::lround(c.x() / kRes * 2), std::lround(c.y() / kRes * 2),
                           std::lround(c.z() / kRes * 2));
  };
  PointList along = r.waypoints;
  for (const Vec3& p : r.trajectory.samplePositionsByArcLength(0.5 * kRes)) along.push_back(p);
  for (const Vec3& p : along)
    if (const auto c = map->closestObstacle(p)) want.insert(key(*c));
  for (const auto& p : r.pois) got.insert(key(p));
  EXPECT_EQ(got, want);
  EXPECT_FALSE(want.empty()) << "the path keeps beyond the band: the comparison proves nothing";
  EXPECT_EQ(got.size(), r.pois.size());
  HybridAStarConfig examined = untimed();
  examined.poi_source = search::PoiSource::kSearch;
  HybridAStar all(examined, Vehicle{});
  const SearchResult e = all.search(*map, start, goal, Deadline());
  ASSERT_TRUE(e.ok());
  ASSERT_FALSE(e.pois.empty());
  for (const auto& p : e.pois) EXPECT_EQ(map->occupancy(p), Occupancy::kOccupied);
  EXPECT_GT(e.pois.size(), r.pois.size());
}

TEST(HybridAStar, StartsFromAMovingState) {
  auto map = makeMap(Box3(Vec3(0, 0, 0), Vec3(8, 6, 2)));
  map->insertBox(Box3(Vec3(3.95, 1.5, 0.0), Vec3(4.05, 4.5, 2.0)));
  HybridAStar search(untimed(), Vehicle{});
  const State start{Vec3(2, 3, 1), Vec3(1.5, -0.5, 0.2), Vec3(0.5, 0.3, 0.0)};
  const State goal = rest(Vec3(6, 3, 1));
  expectValid(search.search(*map, start, goal, Deadline()), start, goal, Vehicle{});
}

TEST(HybridAStar, ReportsInfeasibleEndpointsAndAnEnclosedGoal) {
  auto map = makeMap(Box3(Vec3(0, 0, 0), Vec3(3, 3, 1.5)));
  // A closed box shell around the goal.
  PointList shell;
  const Box3 outer(Vec3(1.95, 1.95, 0.35), Vec3(2.65, 2.65, 1.05));
  for (const auto& p : map->boxPoints(outer))
    if ((p - outer.center()).cwiseAbs().maxCoeff() > 0.25) shell.push_back(p);
  map->insertObstacles(shell);
  HybridAStarConfig config = untimed();
  config.prune_resolution = 0.25;  // a small state space that the search exhausts quickly
  HybridAStar search(config, Vehicle{});
  const State free = rest(Vec3(0.5, 0.5, 0.7));
  EXPECT_EQ(search.search(*map, rest(Vec3(2.0, 2.0, 0.4)), free, Deadline()).status,
            SearchStatus::kStartInfeasible);
  EXPECT_EQ(search.search(*map, free, rest(Vec3(5, 1, 1)), Deadline()).status,
            SearchStatus::kGoalInfeasible);
  const SearchResult r = search.search(*map, free, rest(outer.center()), Deadline());
  EXPECT_EQ(r.status, SearchStatus::kNoPath) << r.message;
  EXPECT_GT(r.expanded_nodes, 10u);
  const State too_fast{free.p, Vec3(5, 0, 0), Vec3::Zero()};
  EXPECT_EQ(search.search(*map, too_fast, rest(Vec3(2.5, 0.5, 0.7)), Deadline()).status,
            SearchStatus::kStartInfeasible);
}

TEST(HybridAStar, BudgetsEndTheSearch) {
  auto map = makeMap(Box3(Vec3(0, 0, 0), Vec3(8, 6, 2)));
  map->insertBox(Box3(Vec3(3.95, 0.0, 0.0), Vec3(4.05, 5.5, 2.0)));
  HybridAStarConfig small = untimed();
  small.max_nodes = 16;
  const State start = rest(Vec3(2, 3, 1)), goal = rest(Vec3(6, 3, 1));
  EXPECT_EQ(HybridAStar(small, Vehicle{}).search(*map, start, goal, Deadline()).status,
            SearchStatus::kBudgetExceeded);
  HybridAStar search(untimed(), Vehicle{});
  EXPECT_EQ(search.search(*map, start, goal, Deadline::expiredNow()).status,
            SearchStatus::kBudgetExceeded);
  // The deadline is polled once per expansion: it ends the search at the expansion after the
  // one where it expires, whatever the machine's speed.
  const SearchResult r = search.search(*map, start, goal, Deadline::afterChecks(40));
  EXPECT_EQ(r.status, SearchStatus::kBudgetExceeded) << r.message;
  EXPECT_EQ(r.expanded_nodes, 41u);
}

// Its cost is the jerk energy plus rho times the duration, and never below the cost of the
// best unconstrained connection, found here by brute force over durations. (Moved from the
// universal searcher contract suite, which holds no plugin's own rules: issue 25.)
TEST(HybridAStar, CostIsTheJerkEnergyPlusTimeAndBoundedBelowByTheOptimalConnection) {
  auto energy = [](const PolySegment& s) {  // Gauss-Legendre, exact for |j|^2 of a quintic
    constexpr double kX[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
    constexpr double kW[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    double e = 0;
    for (int i = 0; i < 3; ++i) e += kW[i] * s.sample(0.5 * s.duration * (kX[i] + 1)).j.squaredNorm();
    return 0.5 * s.duration * e;
  };
  auto map = makeMap(Box3(Vec3(0, 0, 0), Vec3(6, 4, 2)));
  PointList wall;  // two voxels thick at x = 3, y 1..3, the full height, on voxel centres
  for (int iz = 0; iz < 20; ++iz)
    for (int iy = 10; iy < 30; ++iy)
      for (const double x : {2.95, 3.05}) wall.push_back(Vec3(x, (iy + 0.5) * kRes, (iz + 0.5) * kRes));
  map->insertObstacles(wall);
  HybridAStarConfig config = untimed();
  config.common.d_sear = 0.2;
  const double rho = config.time_weight;
  HybridAStar searcher(config, Vehicle{});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.5, 2.5), uy(0.5, 3.5), uz(0.5, 1.5), uv(-1, 1);
  int checked = 0;
  for (int k = 0; k < 8; ++k) {
    const State start{Vec3(ux(rng), uy(rng), uz(rng)), Vec3(uv(rng), uv(rng), 0), Vec3::Zero()};
    const State goal = rest(Vec3(ux(rng) + 3.0, uy(rng), uz(rng)));
    const SearchResult r = searcher.search(*map, start, goal, Deadline());
    if (!r.ok()) continue;
    ++checked;
    double traj_cost = rho * r.trajectory.duration();
    for (const auto& s : r.trajectory.segments()) traj_cost += energy(s);
    EXPECT_NEAR(r.cost, traj_cost, 1e-6 * traj_cost);
    double best = std::numeric_limits<double>::infinity();
    for (double T = 0.1; T < 60; T *= 1.01)
      best = std::min(best, energy(PolySegment::minimumJerk(start, goal, T)) + rho * T);
    EXPECT_GE(r.cost, best * (1 - 1e-6)) << "query " << k;
  }
  EXPECT_GE(checked, 6);
}

TEST(HybridAStar, RejectsBadConfiguration) {
  HybridAStarConfig c;
  c.time_weight = 0.0;
  EXPECT_THROW(HybridAStar(c, Vehicle{}), ConfigError);
  Vehicle v;
  v.max_vel = 0.0;
  EXPECT_THROW(HybridAStar(HybridAStarConfig{}, v), ConfigError);
  try {
    HybridAStarConfig h;
    h.heuristic_weight = 0.5;
    HybridAStar bad(h, Vehicle{});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("heuristic_weight = 0.5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace poiplan::hybrid_astar

namespace poiplan::hybrid_astar {
namespace {

// The restricted minimum against a scan of E(T) + rho T over T >= t_min.
TEST(PontryaginHeuristicAfter, IsTheScannedMinimumOverLongerDurations) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    const State a{Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)) / 2, Vec3(u(rng), 0, 0) / 3};
    const State b{Vec3(u(rng), u(rng), u(rng)) * 3, Vec3(u(rng), 0, u(rng)) / 2, Vec3::Zero()};
    const double rho = 10.0, t_min = 0.2 + 0.05 * k;
    const ConnectionEnergy e = ConnectionEnergy::between(a, b);
    double scan = std::numeric_limits<double>::infinity();
    for (double T = t_min; T < 200.0; T *= 1.0005) scan = std::min(scan, e(T) + rho * T);
    const HeuristicValue h = pontryaginHeuristicAfter(a, b, rho, t_min);
    EXPECT_LE(h.cost, scan * (1 + 1e-9)) << k;          // never above: admissible
    EXPECT_GE(h.cost, scan * (1 - 1e-4)) << k;          // and the minimum, not less
    EXPECT_GE(h.cost, pontryaginHeuristic(a, b, rho).cost * (1 - 1e-12));
    EXPECT_GE(h.duration, t_min * (1 - 1e-12));
  }
}

// A wall with a window between start and goal: the obstacle-aware heuristic at the start
// never exceeds the cost of a trajectory the search finds (an upper bound of the optimum),
// for A* with weight 1 and the default weight, and it is above the plain Pontryagin cost
// where the wall forces a detour. A large time weight makes the Pontryagin optimum fast
// enough that the detour's minimum time at max_vel binds (at the default rho = 10 it
// rarely does: docs/searchers.md).
TEST(HybridAStar, ObstacleHeuristicIsBelowFoundCosts) {
  // Window y in [4.0, 5.2], z in [2.6, 3.6]: the wall is the four boxes around it.
  auto carved = makeMap(Box3(Vec3(0, 0, 0), Vec3(14, 6, 4)));
  carved->insertBox(Box3(Vec3(7.0, 0, 0), Vec3(7.3, 4.0, 4)));
  carved->insertBox(Box3(Vec3(7.0, 5.2, 0), Vec3(7.3, 6, 4)));
  carved->insertBox(Box3(Vec3(7.0, 4.0, 0), Vec3(7.3, 5.2, 2.6)));
  carved->insertBox(Box3(Vec3(7.0, 4.0, 3.6), Vec3(7.3, 5.2, 4)));
  int raised = 0, found = 0;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> uy(0.6, 5.4), uz(0.6, 3.4);
  for (int q = 0; q < 6; ++q) {
    const State start = rest(Vec3(3.0, uy(rng), uz(rng))), goal = rest(Vec3(11.0, uy(rng), uz(rng)));
    for (double weight : {1.0, 5.0}) {
      HybridAStarConfig on = untimed();
      on.heuristic_weight = weight;
      on.max_nodes = 60000;
      on.time_weight = 2000.0;
      on.obstacle_heuristic = true;
      on.obstacle_bound = HybridAStarConfig::ObstacleBound::kDuration;  // the admissible one
      HybridAStarConfig off = on;
      off.obstacle_heuristic = false;
      HybridAStar with(on, Vehicle{}), without(off, Vehicle{});
      const SearchResult a = with.search(*carved, start, goal, Deadline());
      const SearchResult b = without.search(*carved, start, goal, Deadline());
      const double h = with.heuristic(start, goal);
      const double plain = pontryaginHeuristic(start, goal, on.time_weight).cost;
      EXPECT_GE(h, plain * (1 - 1e-12));
      if (h > plain * 1.01) ++raised;
      for (const SearchResult* r : {&a, &b}) {
        if (!r->ok()) continue;
        ++found;
        EXPECT_LE(h, r->cost * (1 + 1e-9)) << "query " << q << " weight " << weight;
      }
    }
  }
  EXPECT_GE(found, 16);
  EXPECT_GE(raised, 4);
}

// The stretched bound (the default obstacle_bound): in free space h is the plain Pontryagin
// cost (B = O); in front of a wall with a window to one side it is raised, more the farther the
// window; the search through the window expands fewer nodes with it than without, and every
// result is valid.
TEST(HybridAStar, StretchedObstacleHeuristicGuidesThroughAWindow) {
  auto empty = makeMap(Box3(Vec3(0, 0, 0), Vec3(10, 6, 4)));
  HybridAStarConfig on = untimed();
  on.obstacle_heuristic = true;
  {
    HybridAStar search(on, Vehicle{});
    const State start = rest(Vec3(1, 1, 1)), goal = rest(Vec3(8, 5, 3));
    ASSERT_TRUE(search.search(*empty, start, goal, Deadline()).ok());
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0.2, 0.8);
    for (int i = 0; i < 200; ++i) {
      const State s{Vec3(10 * u(rng), 6 * u(rng), 4 * u(rng)), Vec3(u(rng), -u(rng), 0.3), Vec3::Zero()};
      EXPECT_NEAR(search.heuristic(s, goal), pontryaginHeuristic(s, goal, on.time_weight).cost, 1e-9);
    }
  }
  // A wall at x = 5 across the hall, a window at y in [4.8, 5.6], z in [1.5, 2.5].
  auto hall = makeMap(Box3(Vec3(0, 0, 0), Vec3(10, 6, 4)));
  hall->insertBox(Box3(Vec3(5.0, 0, 0), Vec3(5.2, 4.8, 4)));
  hall->insertBox(Box3(Vec3(5.0, 5.6, 0), Vec3(5.2, 6, 4)));
  hall->insertBox(Box3(Vec3(5.0, 4.8, 0), Vec3(5.2, 5.6, 1.5)));
  hall->insertBox(Box3(Vec3(5.0, 4.8, 2.5), Vec3(5.2, 5.6, 4)));
  const State start = rest(Vec3(2, 1, 2)), goal = rest(Vec3(8, 1, 2));
  HybridAStarConfig off = on;
  off.obstacle_heuristic = false;
  HybridAStar with(on, Vehicle{}), without(off, Vehicle{});
  const SearchResult a = with.search(*hall, start, goal, Deadline());
  const SearchResult b = without.search(*hall, start, goal, Deadline());
  expectValid(a, start, goal, Vehicle{});
  expectValid(b, start, goal, Vehicle{});
  const double plain = pontryaginHeuristic(start, goal, on.time_weight).cost;
  const double h_far = with.heuristic(rest(Vec3(4.5, 1, 2)), goal);
  const double h_near = with.heuristic(rest(Vec3(4.5, 4, 2)), goal);
  EXPECT_GT(with.heuristic(start, goal), plain * 1.05);
  // In front of the wall, farther from the window costs more although nearer the goal.
  EXPECT_GT(h_far, h_near);
  EXPECT_LT(a.expanded_nodes, b.expanded_nodes);
  std::printf("window: %zu expansions with the field, %zu without; cost %.1f / %.1f\n",
              a.expanded_nodes, b.expanded_nodes, a.cost, b.cost);

  // obstacle_after_expansions: a search that ends before the threshold never builds the field
  // (the same search as without it); one that does not builds it once and still plans.
  HybridAStarConfig late = on;
  late.obstacle_after_expansions = static_cast<std::int64_t>(b.expanded_nodes) + 10;
  HybridAStar never(late, Vehicle{});
  const SearchResult c = never.search(*hall, start, goal, Deadline());
  EXPECT_FALSE(never.obstacleField().built());
  EXPECT_EQ(c.expanded_nodes, b.expanded_nodes);
  EXPECT_EQ(c.cost, b.cost);
  late.obstacle_after_expansions = 20;
  HybridAStar midway(late, Vehicle{});
  const SearchResult d = midway.search(*hall, start, goal, Deadline());
  EXPECT_TRUE(midway.obstacleField().built());
  expectValid(d, start, goal, Vehicle{});
}

}  // namespace
}  // namespace poiplan::hybrid_astar
