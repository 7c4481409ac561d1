// The shared grid A* (search_common/grid_astar.hpp): its open list against a brute-force model,
// its costs against Dijkstra on empty and random grids.
#include <gtest/gtest.h>

#include <algorithm>
#include <queue>
#include <random>
#include <vector>

#include "poiplan/search_common/grid_astar.hpp"

namespace poiplan::search {
namespace {

// The open list's order, modelled by brute force: the least key (raised to the last popped one
// when pushed below it), and among equal keys the latest push. Keys mostly at or just above the
// last popped one with many ties, as A*'s f, sometimes far above or below it.
TEST(MonotoneOpenList, PopsInTheStatedTotalOrderOfABruteForceModel) {
  std::mt19937_64 rng(5);
  struct Item {
    std::uint64_t key;
    std::int32_t node;
    std::int64_t order;  // push count
  };
  for (int run = 0; run < 40; ++run) {
    MonotoneOpenList open;
    std::vector<Item> model;
    std::int32_t next = 0;
    std::uint64_t last = 0;
    // Spreads from a few units (all ties, all in the front heap) to far beyond the window.
    const std::uint64_t spread = std::uint64_t{1} << (1 + (run * 3) % 40);
    for (int step = 0; step < 4000; ++step) {
      if (model.empty() || rng() % 3 != 0) {
        std::uint64_t key = last + rng() % spread;
        if (rng() % 10 == 0) key = last - rng() % (last + 1);  // below the last popped key
        if (rng() % 4 == 0) key = last;
        open.push(key, next);
        model.push_back(Item{std::max(key, last), next, next});
        ++next;
        continue;
      }
      const MonotoneOpenList::Entry e = open.pop();
      auto first = model.begin();
      for (auto it = model.begin(); it != model.end(); ++it)
        if (it->key < first->key || (it->key == first->key && it->order > first->order)) first = it;
      ASSERT_EQ(e.key, first->key) << run << " " << step;
      ASSERT_EQ(e.node, first->node) << run << " " << step;
      model.erase(first);
      last = e.key;
      ASSERT_EQ(open.lastKey(), last);
      ASSERT_EQ(open.size(), model.size());
    }
    std::uint64_t prev = 0;
    while (!open.empty()) {
      const MonotoneOpenList::Entry e = open.pop();
      auto first = model.begin();
      for (auto it = model.begin(); it != model.end(); ++it)
        if (it->key < first->key || (it->key == first->key && it->order > first->order)) first = it;
      ASSERT_EQ(e.node, first->node) << run;
      ASSERT_GE(e.key, prev);
      prev = e.key;
      model.erase(first);
    }
    EXPECT_TRUE(model.empty());
  }
}

/// Dijkstra in the same integer costs over a box with blocked cells (26-connected), from a to b.
std::int64_t dijkstra(const Vec3i& dims, const std::vector<char>& blocked, const Vec3i& a,
                      const Vec3i& b) {
  const GridDirections& dirs = GridDirections::get();
  auto id = [&](const Vec3i& c) {
    return static_cast<std::size_t>((c.z() * dims.y() + c.y()) * dims.x() + c.x());
  };
  std::vector<std::int64_t> dist(blocked.size(), std::numeric_limits<std::int64_t>::max());
  using Item = std::pair<std::int64_t, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  std::vector<Vec3i> cell_of(blocked.size());
  for (int z = 0; z < dims.z(); ++z)
    for (int y = 0; y < dims.y(); ++y)
      for (int x = 0; x < dims.x(); ++x) cell_of[id(Vec3i(x, y, z))] = Vec3i(x, y, z);
  dist[id(a)] = 0;
  q.push({0, id(a)});
  while (!q.empty()) {
    const auto [d, i] = q.top();
    q.pop();
    if (d > dist[i]) continue;
    if (i == id(b)) return d;
    for (int k = 0; k < 26; ++k) {
      const Vec3i n = cell_of[i] + dirs.offset[k];
      if ((n.array() < 0).any() || (n.array() >= dims.array()).any() || blocked[id(n)]) continue;
      const std::int64_t nd = d + grid_cost::kStep[dirs.nonzero[k]];
      if (nd < dist[id(n)]) {
        dist[id(n)] = nd;
        q.push({nd, id(n)});
      }
    }
  }
  return -1;
}

struct BoxProblem {
  Vec3i dims;
  const std::vector<char>* blocked;
  Vec3i goal;
  std::int64_t expansions = 0;
  std::uint8_t evaluate(const Vec3i& c) const {
    return (*blocked)[static_cast<std::size_t>((c.z() * dims.y() + c.y()) * dims.x() + c.x())]
               ? GridCells::kBlocked
               : 0;
  }
  std::int64_t heuristic(const Vec3i& c) const { return grid_cost::octile(c, goal); }
  void expanded(const GridNode&) { ++expansions; }
  bool expired() const { return false; }
};

TEST(GridCost, OctileIsTheShortestMoveSequenceOnAnEmptyGrid) {
  const Vec3i dims(9, 9, 9);
  const std::vector<char> none(9 * 9 * 9, 0);
  const Vec3i a(4, 4, 4);
  for (int z = 0; z < 9; ++z)
    for (int y = 0; y < 9; ++y)
      for (int x = 0; x < 9; ++x) {
        const Vec3i b(x, y, z);
        EXPECT_EQ(grid_cost::octile(a, b), dijkstra(dims, none, a, b)) << b.transpose();
        EXPECT_EQ(grid_cost::octile(a, b), grid_cost::octile(b, a));
      }
  // The fixed-point costs round sqrt(k) to 2^-20 of a cell.
  for (int k = 1; k <= 3; ++k)
    EXPECT_NEAR(grid_cost::cells(grid_cost::kStep[k]), std::sqrt(k), 0.5 / 1048576.0);
}

TEST(GridAstar, CostEqualsDijkstraOnRandomGridsAndPathsAreValid) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GridAstar astar;  // reused: later searches run on stale tables of other sizes and generations
  const GridDirections& dirs = GridDirections::get();
  int solved = 0, unsolved = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const Vec3i dims(5 + static_cast<int>(rng() % 30), 5 + static_cast<int>(rng() % 30),
                     2 + static_cast<int>(rng() % 12));
    const double density = trial % 5 == 0 ? 0.0 : 0.9 * u(rng);  // empty grids: all ties
    std::vector<char> blocked(static_cast<std::size_t>(dims.prod()));
    for (char& b : blocked) b = u(rng) < density ? 1 : 0;
    auto randomCell = [&] {
      return Vec3i(static_cast<int>(rng() % dims.x()), static_cast<int>(rng() % dims.y()),
                   static_cast<int>(rng() % dims.z()));
    };
    BoxProblem problem{dims, &blocked, randomCell()};
    const Vec3i start = randomCell();
    auto id = [&](const Vec3i& c) {
      return static_cast<std::size_t>((c.z() * dims.y() + c.y()) * dims.x() + c.x());
    };
    blocked[id(problem.goal)] = 0;
    blocked[id(start)] = 0;
    const std::int64_t ref = dijkstra(dims, blocked, start, problem.goal);
    astar.reset(dims);
    GridAstarOptions options;
    options.goal_may_be_blocked = false;
    const GridAstarOutcome out = astar.run(problem, start, problem.goal, options);
    EXPECT_EQ(out.expanded, problem.expansions);
    if (ref < 0) {
      EXPECT_EQ(out.stop, GridAstarStop::kExhausted) << trial;
      ++unsolved;
      continue;
    }
    ++solved;
    ASSERT_EQ(out.stop, GridAstarStop::kReached) << trial;
    const GridNode& end = astar.nodes[static_cast<std::size_t>(out.reached)];
    EXPECT_EQ(end.g, ref) << trial;
    EXPECT_EQ(end.cell, problem.goal);
    // Walk the path back: neighbours, free, and costs that add up to g.
    std::int64_t sum = 0;
    std::int32_t i = out.reached;
    while (astar.nodes[static_cast<std::size_t>(i)].parent >= 0) {
      const GridNode& n = astar.nodes[static_cast<std::size_t>(i)];
      const GridNode& p = astar.nodes[static_cast<std::size_t>(n.parent)];
      const int d = GridDirections::indexOf(n.cell - p.cell);
      ASSERT_GE(d, 0) << trial;
      EXPECT_EQ(d, n.dir);
      EXPECT_FALSE(blocked[id(n.cell)]);
      sum += grid_cost::kStep[dirs.nonzero[d]];
      i = n.parent;
    }
    EXPECT_EQ(astar.nodes[static_cast<std::size_t>(i)].cell, start);
    EXPECT_EQ(sum, end.g);
    // On an empty grid the tie order dives straight to the goal: one expansion per path cell.
    if (density == 0.0) {
      std::int64_t cells = 1;
      for (std::int32_t k = out.reached; astar.nodes[static_cast<std::size_t>(k)].parent >= 0;
           k = astar.nodes[static_cast<std::size_t>(k)].parent)
        ++cells;
      EXPECT_EQ(out.expanded, cells) << trial;
    }
  }
  EXPECT_GT(solved, 100);
  EXPECT_GT(unsolved, 3);
}

TEST(GridAstar, BudgetsAndTheBlockedGoal) {
  const Vec3i dims(30, 30, 3);
  std::vector<char> blocked(static_cast<std::size_t>(dims.prod()), 0);
  // A wall at x = 15 with no gap: the goal beyond it is unreachable.
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 30; ++y) blocked[static_cast<std::size_t>((z * 30 + y) * 30 + 15)] = 1;
  BoxProblem problem{dims, &blocked, Vec3i(25, 15, 1)};
  GridAstar astar;
  astar.reset(dims);
  GridAstarOptions options;
  EXPECT_EQ(astar.run(problem, Vec3i(2, 15, 1), problem.goal, options).stop,
            GridAstarStop::kExhausted);
  options.max_expansions = 50;
  astar.reset(dims);
  GridAstarOutcome out = astar.run(problem, Vec3i(2, 15, 1), problem.goal, options);
  EXPECT_EQ(out.stop, GridAstarStop::kExpansionBudget);
  EXPECT_EQ(out.expanded, 50);
  options.max_expansions = std::numeric_limits<std::int64_t>::max();
  options.max_nodes = 40;
  astar.reset(dims);
  out = astar.run(problem, Vec3i(2, 15, 1), problem.goal, options);
  EXPECT_EQ(out.stop, GridAstarStop::kNodeBudget);
  EXPECT_EQ(astar.nodes.size(), 40u);
  // A blocked goal is entered only when the options allow it.
  options.max_nodes = 4000000;
  problem.goal = Vec3i(15, 15, 1);
  astar.reset(dims);
  EXPECT_EQ(astar.run(problem, Vec3i(2, 15, 1), problem.goal, options).stop,
            GridAstarStop::kReached);
  options.goal_may_be_blocked = false;
  astar.reset(dims);
  EXPECT_EQ(astar.run(problem, Vec3i(2, 15, 1), problem.goal, options).stop,
            GridAstarStop::kExhausted);
}

}  // namespace
}  // namespace poiplan::search
