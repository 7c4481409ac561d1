// One 26-connected grid A* for every plugin that searches voxel cells: the `astar` and `jps`
// searchers (plugins/grid_search) and ego_rebound's local detour search. This file holds the
// parts they share:
//  - GridDirections: the 26 neighbour offsets, their lengths and linear index deltas;
//  - grid_cost: step costs and the octile heuristic as exact integers (fixed point, 2^20 units
//    per cell), so that equal-cost moves tie exactly instead of differing in the last bits of a
//    float;
//  - MonotoneOpenList: a radix heap (Ahuja, Mehlhorn, Orlin, Tarjan, JACM 1990) of 64-bit keys,
//    last in first out among equal keys;
//  - GridCells: a flat table over the grid, one state byte (generation, blocked, in band, has a
//    node, closed) and one node slot per cell, forgotten between searches by the generation;
//  - GridNode and GridAstar::run(): the A* loop itself, over a Problem that says which cells are
//    blocked and what the heuristic is.
//
// The order of expansion is a total order: smallest f = g + w h first; among equal f the entry
// pushed last first (see MonotoneOpenList). With a consistent heuristic and
// w = 1, f never decreases along an edge, so among equal f the last pushed is the deepest one
// reached: in open space A* dives along the straight line to the goal instead of flooding the
// cells of equal f. The order depends on nothing but the sequence of pushes and pops.
// Thread safety: none; one search at a time per object (buffers are reused, so a search after
// the first allocates nothing unless it reaches more cells).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "poiplan/types.hpp"

namespace poiplan::search {

/// Offsets of the 26 neighbours, indexed 0..25 (dx, dy, dz in {-1, 0, 1}, not all 0), in the
/// order z, then y, then x from -1 to 1.
struct GridDirections {
  Vec3i offset[26];
  double length[26];  ///< in cells: 1, sqrt 2 or sqrt 3
  int nonzero[26];    ///< how many components are non-zero
  /// The index of an offset, or -1 for (0, 0, 0) or out of range.
  static int indexOf(const Vec3i& d);
  static const GridDirections& get();
};

/// Costs in fixed point: a move of k non-zero unit components costs kStep[k] (round(sqrt(k) 2^20)).
namespace grid_cost {
constexpr int kShift = 20;
constexpr std::int64_t kStep[4] = {0, 1048576, 1482910, 1816187};
/// Never pushed: a heuristic this large marks a cell from which the goal cannot be reached.
constexpr std::int64_t kUnreachable = std::numeric_limits<std::int64_t>::max() / 4;
/// The cost of the cheapest 26-connected move sequence from a to b on an empty grid (the 3-D
/// octile distance with the costs above): consistent, and exact for those costs.
inline std::int64_t octile(const Vec3i& a, const Vec3i& b) {
  std::int64_t x = a.x() - b.x(), y = a.y() - b.y(), z = a.z() - b.z();
  x = x < 0 ? -x : x;
  y = y < 0 ? -y : y;
  z = z < 0 ? -z : z;
  const std::int64_t lo = x < y ? (x < z ? x : z) : (y < z ? y : z);
  const std::int64_t hi = x > y ? (x > z ? x : z) : (y > z ? y : z);
  const std::int64_t mid = x + y + z - lo - hi;
  return kStep[3] * lo + kStep[2] * (mid - lo) + kStep[1] * (hi - mid);
}
/// A cost in cells (for metres multiply by the resolution).
inline double cells(std::int64_t cost) { return static_cast<double>(cost) / 1048576.0; }
/// The largest cost not above `cells_` cells (to turn a lower bound into one in these units).
std::int64_t floorOf(double cells_);
}  // namespace grid_cost

/// A min-priority queue of (key, node) for keys that never fall below the last popped key (a
/// radix heap: Ahuja, Mehlhorn, Orlin, Tarjan, "Faster algorithms for the shortest path
/// problem", JACM 1990). Bucket 0 holds the entries whose key equals the last popped one, bucket
/// b > 0 those whose key first differs from it in bit b - 1. A push costs a few instructions; an
/// entry moves down between buckets at most 64 times in all (a few times in A*), against a large
/// binary heap's sift through log2(n) levels.
/// Order, total: the smallest key first, and among equal keys the one pushed last (a sequence
/// number, which wraps after 2^32 pushes). A key below the last popped one is raised to it (with
/// a consistent heuristic and weight 1 that never happens; otherwise the entry comes out next,
/// as its true key would already have put it first). test_grid_astar.cpp checks the order pop
/// for pop against a brute-force model.
class MonotoneOpenList {
 public:
  struct Entry {
    std::uint64_t key;
    std::int32_t node;
    std::uint32_t seq;  ///< the push count (mod 2^32)
  };

  MonotoneOpenList() { clear(); }
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  /// Forgets every entry and the last key (keeps the buckets' memory).
  void clear();
  void push(std::uint64_t key, std::int32_t node) {
    if (key < last_) key = last_;
    place(Entry{key, node, ++seq_});
    ++size_;
  }
  /// Removes and returns the first entry in the order above. Not on an empty list.
  Entry pop() {
    if (bucket_[0].empty()) refill();
    const Entry e = bucket_[0].back();
    bucket_[0].pop_back();
    --size_;
    return e;
  }
  /// The last popped key (0 before the first pop).
  std::uint64_t lastKey() const { return last_; }

 private:
  static constexpr int kBuckets = 65;
  void place(const Entry& e) {
    const std::uint64_t x = e.key ^ last_;
    if (x == 0) {
      bucket_[0].push_back(e);  // later pushes have larger sequence numbers: LIFO
      return;
    }
    const int b = 64 - __builtin_clzll(x);
    bucket_[b].push_back(e);
    if (e.key < least_[b]) least_[b] = e.key;
    used_ |= std::uint64_t{1} << (b - 1);
  }
  /// Moves the last key to the least of the first non-empty bucket, and that bucket's entries
  /// down (those of the new last key into bucket 0, by sequence number).
  void refill();

  std::vector<Entry> bucket_[kBuckets];
  std::uint64_t least_[kBuckets];  ///< the least key in each bucket b > 0 (stale when empty)
  std::uint64_t used_ = 0;         ///< bit b - 1: bucket b > 0 is not empty
  std::uint64_t last_ = 0;
  std::size_t size_ = 0;
  std::uint32_t seq_ = 0;
};

/// A flat table over a box of cells: a state byte and a node slot per cell. The state byte is
/// generation << 4 | kClosed | kHasNode | kInBand | kBlocked; a byte of another generation is
/// stale (the cell not evaluated in this search), so reset() forgets everything in O(1) (and
/// clears the bytes once every 15 searches).
class GridCells {
 public:
  static constexpr std::uint8_t kBlocked = 1, kInBand = 2, kHasNode = 4, kClosed = 8;

  /// Sizes the table to `dims` cells (keeping its memory when they are unchanged) and starts a
  /// new generation.
  void reset(const Vec3i& dims);

  const Vec3i& dims() const { return dims_; }
  bool inside(const Vec3i& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < dims_.x() && c.y() < dims_.y() &&
           c.z() < dims_.z();
  }
  /// Not on the outer layer: all 26 neighbours are inside.
  bool interior(const Vec3i& c) const {
    return c.x() > 0 && c.y() > 0 && c.z() > 0 && c.x() < dims_.x() - 1 &&
           c.y() < dims_.y() - 1 && c.z() < dims_.z() - 1;
  }
  std::int64_t linear(const Vec3i& c) const {
    return (static_cast<std::int64_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
  }
  /// linear(c + GridDirections::get().offset[d]) - linear(c).
  std::int64_t delta(int d) const { return delta_[d]; }

  /// The state byte of inside cell `lin` as stored, perhaps stale (see current()).
  std::uint8_t rawState(std::int64_t lin) const { return state_[static_cast<std::size_t>(lin)]; }
  /// The stored state is this search's.
  bool current(std::uint8_t s) const { return (s >> kGenerationShift) == generation_; }
  /// Stores `flags` (kBlocked | kInBand) as the current state of inside cell `lin`, and returns it.
  std::uint8_t store(std::int64_t lin, std::uint8_t flags) {
    return state_[static_cast<std::size_t>(lin)] =
               static_cast<std::uint8_t>(generation_ << kGenerationShift | flags);
  }
  /// The current state of inside cell c (linear index `lin`), from evaluate(c) (the flags
  /// kBlocked | kInBand) when stale.
  template <class Evaluate>
  std::uint8_t stateOf(std::int64_t lin, const Vec3i& c, Evaluate&& evaluate) {
    const std::uint8_t s = rawState(lin);
    return current(s) ? s : store(lin, evaluate(c));
  }
  /// The node slot of inside cell `lin`, whose current state has kHasNode.
  std::int32_t slotOf(std::int64_t lin) const { return node_[static_cast<std::size_t>(lin)]; }
  /// Gives inside cell `lin` (current state, no node yet) the node `slot`.
  void addNode(std::int64_t lin, std::int32_t slot) {
    state_[static_cast<std::size_t>(lin)] |= kHasNode;
    node_[static_cast<std::size_t>(lin)] = slot;
  }
  /// Marks inside cell `lin` (current state) closed.
  void close(std::int64_t lin) { state_[static_cast<std::size_t>(lin)] |= kClosed; }

 private:
  static constexpr int kGenerationShift = 4;
  static constexpr std::uint8_t kGenerations = 15;  ///< 1..15 in the top four bits

  Vec3i dims_{Vec3i::Zero()};
  std::vector<std::uint8_t> state_;
  std::vector<std::int32_t> node_;  ///< valid where the current state has kHasNode
  std::int64_t delta_[26] = {};
  std::uint8_t generation_ = 0;
};

/// A search node: a cell reached, its cost so far and how.
struct GridNode {
  std::int64_t g = 0;       ///< cost from the start (grid_cost units)
  std::int64_t h = 0;       ///< the heuristic, computed once when the node is made
  Vec3i cell{Vec3i::Zero()};
  std::int32_t parent = -1;
  std::int8_t dir = -1;     ///< the direction index of the last move (JPS: of the jump)
};

/// The key of a node in the open list: f = g + w h, rounded for w != 1.
inline std::uint64_t gridOpenKey(std::int64_t g, std::int64_t h, double w) {
  if (w == 1.0) return static_cast<std::uint64_t>(g + h);
  return static_cast<std::uint64_t>(g + static_cast<std::int64_t>(w * static_cast<double>(h) + 0.5));
}

/// How a run ended.
enum class GridAstarStop { kReached, kExhausted, kNodeBudget, kExpansionBudget, kExpired };

struct GridAstarOptions {
  double weight = 1.0;                  ///< w in f = g + w h (>= 1)
  std::int64_t max_nodes = 4000000;     ///< nodes made
  std::int64_t max_expansions = std::numeric_limits<std::int64_t>::max();
  bool goal_may_be_blocked = true;      ///< the goal cell is entered even when blocked
  std::int64_t poll_every = 64;         ///< Problem::expired() every this many expansions
};

struct GridAstarOutcome {
  GridAstarStop stop = GridAstarStop::kExhausted;
  std::int32_t reached = -1;            ///< the goal's node when kReached
  std::int64_t expanded = 0;            ///< nodes popped and expanded (the goal included)
  std::int64_t generated = 0;           ///< neighbours looked at that were not blocked
};

/// The A* loop and its buffers. `cells`, `nodes` and `open` are public so that a searcher with
/// its own loop (JPS) shares them, and so that a caller reads the path back from `nodes`.
class GridAstar {
 public:
  GridCells cells;
  std::vector<GridNode> nodes;
  MonotoneOpenList open;

  /// Sizes the cell table (a new generation) and empties the nodes and the open list.
  void reset(const Vec3i& dims) {
    cells.reset(dims);
    nodes.clear();
    open.clear();
  }
  /// A new node for inside cell `lin` (current state, no node yet), or -1 at the node budget.
  std::int32_t makeNode(std::int64_t lin, const Vec3i& c, std::int64_t h, std::int64_t max_nodes) {
    if (static_cast<std::int64_t>(nodes.size()) >= max_nodes) return -1;
    const auto slot = static_cast<std::int32_t>(nodes.size());
    cells.addNode(lin, slot);
    GridNode n;
    n.g = std::numeric_limits<std::int64_t>::max();
    n.h = h;
    n.cell = c;
    nodes.push_back(n);
    return slot;
  }

  /// A* from `start` to `goal` (inside cells; call reset() first; the start is expanded even when
  /// blocked). Problem provides:
  ///   std::uint8_t evaluate(const Vec3i& c)  the flags GridCells::kBlocked | kInBand of cell c;
  ///   std::int64_t heuristic(const Vec3i& c) a lower bound of the cost to the goal, grid_cost
  ///                                          units (kUnreachable: not generated);
  ///   void expanded(const GridNode& n)       called for every expanded node;
  ///   bool expired()                         polled every options.poll_every expansions.
  /// The path is read back from nodes[outcome.reached] by the parents.
  template <class Problem>
  GridAstarOutcome run(Problem& problem, const Vec3i& start, const Vec3i& goal,
                       const GridAstarOptions& options);
};

template <class Problem>
GridAstarOutcome GridAstar::run(Problem& problem, const Vec3i& start, const Vec3i& goal,
                                const GridAstarOptions& options) {
  const GridDirections& dirs = GridDirections::get();
  auto evaluate = [&](const Vec3i& c) { return problem.evaluate(c); };
  GridAstarOutcome out;
  const std::int64_t goal_lin = cells.linear(goal);
  const std::int64_t start_lin = cells.linear(start);
  cells.stateOf(start_lin, start, evaluate);
  {
    const std::int32_t s = makeNode(start_lin, start, problem.heuristic(start), options.max_nodes);
    if (s < 0) {
      out.stop = GridAstarStop::kNodeBudget;
      return out;
    }
    nodes[0].g = 0;
    open.push(gridOpenKey(0, nodes[0].h, options.weight), s);
  }
  std::int64_t step_cost[26];
  for (int d = 0; d < 26; ++d) step_cost[d] = grid_cost::kStep[dirs.nonzero[d]];
  const std::uint8_t skip_goal_blocked = options.goal_may_be_blocked ? 0 : GridCells::kBlocked;

  while (!open.empty()) {
    const std::int32_t idx = open.pop().node;
    const GridNode cur = nodes[static_cast<std::size_t>(idx)];
    const std::int64_t here = cells.linear(cur.cell);
    if ((cells.rawState(here) & GridCells::kClosed) != 0) continue;  // a stale entry
    if (out.expanded >= options.max_expansions) {
      out.stop = GridAstarStop::kExpansionBudget;
      return out;
    }
    cells.close(here);
    ++out.expanded;
    problem.expanded(cur);
    if (here == goal_lin) {
      out.stop = GridAstarStop::kReached;
      out.reached = idx;
      return out;
    }
    if (out.expanded % options.poll_every == 0 && problem.expired()) {
      out.stop = GridAstarStop::kExpired;
      return out;
    }
    // Away from the border every neighbour is inside: its index is an offset of ours. One
    // state byte per neighbour answers blocked and closed.
    const bool interior = cells.interior(cur.cell);
    for (int d = 0; d < 26; ++d) {
      if (!interior && !cells.inside(cur.cell + dirs.offset[d])) continue;
      const std::int64_t lin = here + cells.delta(d);
      std::uint8_t s = cells.rawState(lin);
      if (!cells.current(s)) s = cells.store(lin, problem.evaluate(cur.cell + dirs.offset[d]));
      if ((s & (GridCells::kBlocked | GridCells::kClosed)) != 0) {
        // Blocked cells are skipped (the goal's excepted when it may be), closed ones counted.
        if ((s & GridCells::kBlocked) != 0 &&
            (lin != goal_lin || (s & skip_goal_blocked) != 0))
          continue;
        ++out.generated;
        if ((s & GridCells::kClosed) != 0) continue;
      } else {
        ++out.generated;
      }
      std::int32_t slot;
      if ((s & GridCells::kHasNode) != 0) {
        slot = cells.slotOf(lin);
      } else {
        const Vec3i c = cur.cell + dirs.offset[d];
        slot = makeNode(lin, c, problem.heuristic(c), options.max_nodes);
        if (slot < 0) {
          out.stop = GridAstarStop::kNodeBudget;
          return out;
        }
      }
      GridNode& n = nodes[static_cast<std::size_t>(slot)];
      const std::int64_t g = cur.g + step_cost[d];
      if (g >= n.g || n.h >= grid_cost::kUnreachable) continue;
      n.g = g;
      n.parent = idx;
      n.dir = static_cast<std::int8_t>(d);
      open.push(gridOpenKey(g, n.h, options.weight), slot);
    }
  }
  out.stop = GridAstarStop::kExhausted;
  return out;
}

}  // namespace poiplan::search
