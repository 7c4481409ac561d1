#include "grid_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "jps_rules.hpp"
#include "poiplan/error.hpp"
#include "poiplan/search_common/poi_recorder.hpp"

namespace poiplan::grid_search {
namespace {

// Heap order: smallest f, then largest g (deeper first), as one integer: the bit patterns of
// non-negative floats order like their values, so key = bits(f) << 32 | ~bits(g).
std::uint64_t openKey(float f, float g) {
  std::uint32_t fb, gb;
  std::memcpy(&fb, &f, sizeof fb);
  std::memcpy(&gb, &g, sizeof gb);
  return (static_cast<std::uint64_t>(fb) << 32) | static_cast<std::uint64_t>(~gb);
}

constexpr std::size_t kDeadlineCheckEvery = 64;

}  // namespace

const char* toString(Algorithm a) { return a == Algorithm::kAStar ? "astar" : "jps"; }

namespace {
/// astar and jps: each parameter stated once (param_table.hpp).
const ParamTable<GridSearchConfig>& table() {
  static const ParamTable<GridSearchConfig> t = [] {
    using C = GridSearchConfig;
    ParamTable<C> t;
    t.include(&C::common, search::commonSearchTable())
        .number("heuristic_weight", &C::heuristic_weight, 1.0, 100.0, "",
                "w in f = g + w h with the octile heuristic; 1 finds shortest grid paths")
        .integer("max_nodes", &C::max_nodes, 16, 1000000000, "", "node budget")
        .include(&C::timing, search::timingTable())
        .flag("obstacle_heuristic", &C::obstacle_heuristic,
              "h = max(octile, a coarse collision-free distance to the goal: Dijkstra per "
              "query); admissible, not consistent");
    search::bindPoiSource(t, &C::poi_source);
    t.include(&C::obstacle_field, search::coarseFieldTable());
    return t;
  }();
  return t;
}
}  // namespace

GridSearchConfig GridSearchConfig::fromParams(const ParamSet& p) { return table().read(p); }

void GridSearchConfig::validate(const std::string& owner) const { table().check(*this, owner); }

ParamSchema gridSearchSchema() { return table().schema(); }

GridSearch::GridSearch(Algorithm algorithm, GridSearchConfig config, const Vehicle& vehicle)
    : algorithm_(algorithm),
      config_(std::move(config)),
      owner_(std::string("searcher '") + toString(algorithm) + "'"),
      limits_(search::checkedLimits(vehicle, std::string("searcher '") + toString(algorithm) + "'")),
      body_radius_(vehicle.radius) {
  config_.validate(owner_);
}

double GridSearch::clearance(const MapQueries& map) const {
  // The safety check sweeps the body sphere against the occupied voxels as boxes; a centre
  // this far from every voxel centre keeps the sphere off every box (half a voxel diagonal),
  // so a grid path and its time parameterisation pass the body check by construction. Grid
  // paths hug their clearance, unlike hybrid A*'s, which the optimizer then moves away.
  constexpr double kSlack = 0.005;  // [m] sampling of the body check between samples
  const double body = body_radius_ > 0.0
                          ? body_radius_ + 0.5 * std::sqrt(3.0) * map.resolution() + kSlack
                          : 0.0;
  return std::max(config_.common.d_sear, body);
}

double GridSearch::heuristic(const Vec3i& c) const {
  // Octile distance in 3-D: sqrt 3 per step along the smallest offset, sqrt 2 along the middle
  // one's excess, 1 along the largest's.
  const int a = std::abs(goal_cell_.x() - c.x()), b = std::abs(goal_cell_.y() - c.y()),
            d = std::abs(goal_cell_.z() - c.z());
  const int lo = std::min(a, std::min(b, d)), hi = std::max(a, std::max(b, d));
  const int mid = a + b + d - lo - hi;
  constexpr double kS2 = 1.4142135623730951, kS3 = 1.7320508075688772;
  const double oct = grid_.resolution() * ((kS3 - kS2) * lo + (kS2 - 1.0) * mid + hi);
  if (!use_field_ || c == goal_cell_) return oct;
  return std::max(oct, field_.lowerBound(grid_.centre(c)));
}

bool GridSearch::hasForced(const Vec3i& c, int dir) {
  const Directions& dirs = Directions::get();
  for (const ForcedCandidate& f : jpsRules()[static_cast<std::size_t>(dir)].forced) {
    bool all_blocked = true;
    for (const auto& cells : f.blockers) {
      const bool blocked_path = grid_.blocked(c + dirs.offset[cells[0]]) ||
                                (cells[1] >= 0 && grid_.blocked(c + dirs.offset[cells[1]]));
      if (!blocked_path) {
        all_blocked = false;
        break;
      }
    }
    if (all_blocked && !grid_.blocked(c + dirs.offset[f.direction])) return true;
  }
  return false;
}

bool GridSearch::hasForcedInterior(const Vec3i& c, std::int64_t lin, int dir) {
  // hasForced() with the neighbours' states read by index offsets (all 26 are inside).
  for (const ForcedCandidate& f : jpsRules()[static_cast<std::size_t>(dir)].forced) {
    bool all_blocked = true;
    for (const auto& cells : f.blockers) {
      const bool blocked_path = grid_.neighbourBlocked(lin, c, cells[0]) ||
                                (cells[1] >= 0 && grid_.neighbourBlocked(lin, c, cells[1]));
      if (!blocked_path) {
        all_blocked = false;
        break;
      }
    }
    if (all_blocked && !grid_.neighbourBlocked(lin, c, f.direction)) return true;
  }
  return false;
}

GridSearch::JumpStop GridSearch::jump(const Vec3i& from, int dir, Vec3i* found,
                                      const Deadline& deadline) {
  const Directions& dirs = Directions::get();
  const Vec3i step = dirs.offset[dir];
  const bool diagonal = dirs.nonzero[dir] > 1;
  Vec3i c = from;
  for (;;) {
    c += step;
    if ((++jump_steps_ & 1023) == 0 && deadline.expired()) return JumpStop::kBudget;
    // One state read per step: blocked (outside counts), then the forced-neighbour test.
    if (!grid_.inside(c)) return JumpStop::kNone;  // the goal cell is inside
    const std::int64_t lin = grid_.linear(c);
    const bool is_goal = lin == goal_lin_;
    const std::uint8_t state = grid_.stateOf(lin, c);
    if (!is_goal && (state & SearchGrid::kBlocked) != 0) return JumpStop::kNone;
    if (is_goal ||
        (!grid_.surelyOpenState(c, state) &&
         (grid_.interior(c) ? hasForcedInterior(c, lin, dir) : hasForced(c, dir)))) {
      *found = c;
      return JumpStop::kFound;
    }
    if (diagonal) {
      for (int sub : jpsRules()[static_cast<std::size_t>(dir)].sub_directions) {
        Vec3i unused;
        const JumpStop s = jump(c, sub, &unused, deadline);
        if (s == JumpStop::kBudget) return s;
        if (s == JumpStop::kFound) {
          *found = c;
          return JumpStop::kFound;
        }
      }
    }
  }
}

SearchResult GridSearch::searchGridPath(const MapQueries& map, const State& start, const State& goal,
                                        const Deadline& host_deadline) {
  const Stopwatch watch;
  const Deadline deadline = search::searchDeadline(host_deadline, config_.common.time_budget_ms);
  const search::ClearanceChecker checker(map, clearance(map));
  search::PoiRecorder recorder(map);
  auto done = [&](SearchResult r) {
    r.pois = recorder.take();
    r.time_ms = watch.elapsedMs();
    return r;
  };
  if (auto bad = search::screenEndpoints(checker, start, goal, limits_)) return done(*bad);

  grid_.reset(checker);
  nodes_.clear();
  open_.clear();
  jump_steps_ = 0;
  const Directions& dirs = Directions::get();
  const Vec3i start_cell = grid_.cellOf(start.p);
  goal_cell_ = grid_.cellOf(goal.p);
  const double w = config_.heuristic_weight;
  const double r = grid_.resolution();
  use_field_ = config_.obstacle_heuristic;
  field_ = search::CoarseDistanceField();
  if (use_field_) field_.build(map, start.p, goal.p, config_.obstacle_field);

  // Node positions: cell centres, but the start and goal nodes sit at the exact endpoints.
  auto position = [&](const Node& n) {
    if (n.cell == start_cell && n.parent < 0) return start.p;
    if (n.cell == goal_cell_) return goal.p;
    return grid_.centre(n.cell);
  };
  auto push = [&](const Vec3i& cell, std::int64_t lin, double g, std::int32_t parent,
                  int dir) -> bool {
    bool inserted = false;
    std::int32_t& slot = grid_.nodeAt(lin, cell, &inserted);
    if (inserted) {
      if (static_cast<std::int64_t>(nodes_.size()) >= config_.max_nodes) return false;
      slot = static_cast<std::int32_t>(nodes_.size());
      nodes_.push_back(Node{cell, static_cast<float>(std::numeric_limits<float>::infinity()), -1,
                            -1, false, heuristic(cell)});
    }
    Node& n = nodes_[static_cast<std::size_t>(slot)];
    if (n.closed || !(g < n.g)) return true;
    const double h = n.h;
    if (std::isinf(h)) return true;  // its coarse cell cannot reach the goal's
    n.g = static_cast<float>(g);
    n.parent = parent;
    n.dir = static_cast<std::int8_t>(dir);
    const float f = static_cast<float>(g + w * h);
    open_.push(openKey(f, n.g), slot);
    return true;
  };

  // The start and goal cells may be expanded although their centres are blocked: their band
  // membership is read in full (POIs), unlike other blocked cells'.
  grid_.evaluateFully(start_cell);
  grid_.evaluateFully(goal_cell_);
  const std::int64_t goal_lin = grid_.linear(goal_cell_);
  goal_lin_ = goal_lin;
  // The A* loop's step costs: the same doubles as r * dirs.length[d] computed in place.
  double step_cost[26];
  for (int d = 0; d < 26; ++d) step_cost[d] = r * dirs.length[d];

  SearchResult result;
  push(start_cell, grid_.linear(start_cell), 0.0, -1, -1);
  std::int32_t reached = -1;
  while (!open_.empty()) {
    const std::int32_t idx = open_.pop().node;
    if (nodes_[static_cast<std::size_t>(idx)].closed) continue;
    nodes_[static_cast<std::size_t>(idx)].closed = true;
    const Node cur = nodes_[static_cast<std::size_t>(idx)];
    const std::int64_t here = grid_.linear(cur.cell);
    grid_.close(here);
    ++result.expanded_nodes;
    // Expanded nodes near obstacles contribute their closest occupied voxel.
    if (config_.poi_source == search::PoiSource::kSearch &&
        (grid_.inBand(cur.cell) || cur.parent < 0))
      recorder.recordNear(position(cur));
    if (cur.cell == goal_cell_) {
      reached = idx;
      break;
    }
    if (result.expanded_nodes % kDeadlineCheckEvery == 0 && deadline.expired()) {
      result.status = SearchStatus::kBudgetExceeded;
      result.message = "time budget exceeded after " + std::to_string(result.expanded_nodes) +
                       " expansions";
      return done(result);
    }
    bool budget = false;
    auto successor = [&](const Vec3i& cell, int dir) {
      // A jump's step is a multiple of one of the 26 offsets.
      const double g = cur.g + r * (cell - cur.cell).cast<double>().norm();
      if (!push(cell, grid_.linear(cell), g, idx, dir)) budget = true;
      ++result.generated_nodes;
    };
    if (algorithm_ == Algorithm::kAStar) {
      // Away from the grid's border every neighbour is inside: its index is an offset of ours.
      // One state byte per neighbour answers blocked and closed; only an open or new neighbour
      // goes on to push() (a closed one would leave it unchanged), in the same order as before.
      const bool interior = grid_.interior(cur.cell);
      const double g0 = cur.g;
      for (int d = 0; d < 26; ++d) {
        if (!interior && !grid_.inside(cur.cell + dirs.offset[d])) continue;
        const std::int64_t lin = here + grid_.delta(d);
        std::uint8_t s = grid_.rawState(lin);
        if (!grid_.current(s)) s = grid_.evaluateAt(lin, cur.cell + dirs.offset[d]);
        if ((s & (SearchGrid::kBlocked | SearchGrid::kClosed)) != 0) {
          // Blocked cells are skipped (the goal's centre excepted), closed ones counted only.
          if ((s & SearchGrid::kBlocked) != 0 && lin != goal_lin) continue;
          ++result.generated_nodes;
          if ((s & SearchGrid::kClosed) != 0) continue;
        } else {
          ++result.generated_nodes;
        }
        // push() written out for a cell known to be inside and not closed.
        std::int32_t slot;
        if ((s & SearchGrid::kHasNode) != 0) {
          slot = grid_.slotOf(lin);
        } else {
          if (static_cast<std::int64_t>(nodes_.size()) >= config_.max_nodes) {
            budget = true;
            break;
          }
          const Vec3i cell = cur.cell + dirs.offset[d];
          slot = static_cast<std::int32_t>(nodes_.size());
          grid_.addNode(lin, slot);
          nodes_.push_back(Node{cell, std::numeric_limits<float>::infinity(), -1, -1, false,
                                heuristic(cell)});
        }
        Node& n = nodes_[static_cast<std::size_t>(slot)];
        const double g = g0 + step_cost[d];
        if (!(g < n.g) || std::isinf(n.h)) continue;
        n.g = static_cast<float>(g);
        n.parent = idx;
        n.dir = static_cast<std::int8_t>(d);
        open_.push(openKey(static_cast<float>(g + w * n.h), n.g), slot);
      }
    } else {
      auto tryDirection = [&](int d) {
        const Vec3i n = cur.cell + dirs.offset[d];
        if (n != goal_cell_ && grid_.blocked(n)) return true;
        if (!grid_.inside(n)) return true;
        Vec3i found;
        const JumpStop s = jump(cur.cell, d, &found, deadline);
        if (s == JumpStop::kBudget) return false;
        if (s == JumpStop::kFound) successor(found, d);
        return true;
      };
      bool in_time = true;
      if (cur.dir < 0) {
        for (int d = 0; d < 26 && in_time && !budget; ++d) in_time = tryDirection(d);
      } else {
        const DirectionRules& rules = jpsRules()[static_cast<std::size_t>(cur.dir)];
        for (int d : rules.natural) {
          if (!in_time || budget) break;
          in_time = tryDirection(d);
        }
        const bool open = grid_.surelyOpen(cur.cell);
        for (const ForcedCandidate& f : rules.forced) {
          if (!in_time || budget || open) break;
          bool all_blocked = true;
          for (const auto& cells : f.blockers)
            if (!(grid_.blocked(cur.cell + dirs.offset[cells[0]]) ||
                  (cells[1] >= 0 && grid_.blocked(cur.cell + dirs.offset[cells[1]])))) {
              all_blocked = false;
              break;
            }
          if (all_blocked) in_time = tryDirection(f.direction);
        }
      }
      if (!in_time) {
        result.status = SearchStatus::kBudgetExceeded;
        result.message = "time budget exceeded while jumping";
        return done(result);
      }
    }
    if (budget) {
      result.status = SearchStatus::kBudgetExceeded;
      result.message = "node budget of " + std::to_string(config_.max_nodes) + " exhausted";
      return done(result);
    }
  }
  if (reached < 0) {
    result.status = SearchStatus::kNoPath;
    result.message = "open set exhausted after " + std::to_string(result.expanded_nodes) +
                     " expansions: the goal is not reachable on the grid";
    return done(result);
  }
  PointList path;
  for (std::int32_t i = reached; i >= 0; i = nodes_[static_cast<std::size_t>(i)].parent)
    path.push_back(position(nodes_[static_cast<std::size_t>(i)]));
  std::reverse(path.begin(), path.end());
  if (path.size() == 1) path.push_back(goal.p);  // start and goal in one cell
  path.front() = start.p;
  path.back() = goal.p;
  result.cost = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) result.cost += (path[i + 1] - path[i]).norm();
  result.waypoints = std::move(path);
  result.status = SearchStatus::kSuccess;
  return done(result);
}

SearchResult GridSearch::search(const MapQueries& map, const State& start, const State& goal,
                                const Deadline& host_deadline) {
  const Stopwatch watch;
  SearchResult r = searchGridPath(map, start, goal, host_deadline);
  if (!r.ok()) return r;
  const search::ClearanceChecker checker(map, clearance(map));
  // The grid path's own edges are straight moves through free cells: trusted (see
  // parameterizePath); shortcuts replacing them were checked at half-voxel samples.
  std::vector<bool> grid_edge;
  const PointList shortcut = search::shortcutPath(r.waypoints, checker, &grid_edge);
  std::string why;
  auto traj = search::parameterizePath(shortcut, start, goal, limits_, checker, config_.timing,
                                       &why, &grid_edge);
  if (!traj) {
    r.status = SearchStatus::kNoPath;
    r.message = "grid path found, but no feasible trajectory along it: " + why;
  } else {
    r.trajectory = std::move(*traj);
    if (config_.poi_source == search::PoiSource::kPath) {
      search::PoiRecorder along(map);
      along.recordAlong(r.waypoints, r.trajectory, checker.spacing());
      r.pois = along.take();
    }
  }
  r.time_ms = watch.elapsedMs();
  return r;
}

}  // namespace poiplan::grid_search
