#include "grid_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "jps_rules.hpp"
#include "poiplan/error.hpp"
#include "poiplan/search_common/poi_recorder.hpp"
#include "poiplan/search_common/search_run.hpp"

namespace poiplan::grid_search {
namespace {

constexpr std::size_t kDeadlineCheckEvery = 64;

}  // namespace

const char* toString(Algorithm a) { return a == Algorithm::kAStar ? "astar" : "jps"; }

namespace {
/// astar and jps: each parameter stated once (param_table.hpp).
const ParamTable<GridSearchConfig>& table() {
  static const ParamTable<GridSearchConfig> built = [] {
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
  return built;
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

std::int64_t GridSearch::heuristic(const Vec3i& c) const {
  // The 3-D octile distance in the shared grid A*'s fixed-point costs (exact for its moves).
  const std::int64_t oct = search::grid_cost::octile(c, goal_cell_);
  if (!use_field_ || c == goal_cell_) return oct;
  const double L = field_.lowerBound(grid_.centre(c));
  if (std::isinf(L)) return search::grid_cost::kUnreachable;  // cannot reach the goal's coarse cell
  return std::max(oct, search::grid_cost::floorOf(L / grid_.resolution()));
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
  // The POIs of poi_source path are recorded by search(), along the parameterised path.
  search::SearchRun run(map, host_deadline, config_.common, clearance(map));
  if (auto bad = run.screen(start, goal, limits_)) return *bad;
  const Deadline& deadline = run.deadline();
  const search::ClearanceChecker& checker = run.checker();
  search::PoiRecorder& recorder = run.recorder();

  grid_.reset(checker, astar_.cells);
  astar_.nodes.clear();
  astar_.open.clear();
  jump_steps_ = 0;
  const Directions& dirs = Directions::get();
  const Vec3i start_cell = grid_.cellOf(start.p);
  goal_cell_ = grid_.cellOf(goal.p);
  use_field_ = config_.obstacle_heuristic;
  field_ = search::CoarseDistanceField();
  if (use_field_) field_.build(map, start.p, goal.p, config_.obstacle_field);
  std::vector<search::GridNode>& nodes = astar_.nodes;

  // Node positions: cell centres, but the start and goal nodes sit at the exact endpoints.
  auto position = [&](const search::GridNode& n) {
    if (n.cell == start_cell && n.parent < 0) return start.p;
    if (n.cell == goal_cell_) return goal.p;
    return grid_.centre(n.cell);
  };
  // The start and goal cells may be expanded although their centres are blocked: their band
  // membership is read in full (POIs), unlike other blocked cells'.
  grid_.evaluateFully(start_cell);
  grid_.evaluateFully(goal_cell_);
  goal_lin_ = grid_.linear(goal_cell_);
  const bool record = config_.poi_source == search::PoiSource::kSearch;
  auto expandedNear = [&](const search::GridNode& n) {
    // Expanded nodes near obstacles contribute their closest occupied voxel.
    if (record && (grid_.inBand(n.cell) || n.parent < 0)) recorder.recordNear(position(n));
  };

  SearchResult result;
  std::int32_t reached = -1;
  if (algorithm_ == Algorithm::kAStar) {
    struct Problem {
      GridSearch& self;
      const Deadline& deadline;
      decltype(expandedNear)& expanded_near;
      std::uint8_t evaluate(const Vec3i& c) const { return self.grid_.evaluate(c); }
      std::int64_t heuristic(const Vec3i& c) const {
        return self.use_field_ ? self.heuristic(c) : search::grid_cost::octile(c, self.goal_cell_);
      }
      void expanded(const search::GridNode& n) { expanded_near(n); }
      bool expired() const { return deadline.expired(); }
    } problem{*this, deadline, expandedNear};
    search::GridAstarOptions options;
    options.weight = config_.heuristic_weight;
    options.max_nodes = config_.max_nodes;
    options.goal_may_be_blocked = true;
    options.poll_every = static_cast<std::int64_t>(kDeadlineCheckEvery);
    const search::GridAstarOutcome out = astar_.run(problem, start_cell, goal_cell_, options);
    result.expanded_nodes = static_cast<std::size_t>(out.expanded);
    result.generated_nodes = static_cast<std::size_t>(out.generated);
    switch (out.stop) {
      case search::GridAstarStop::kReached:
        reached = out.reached;
        break;
      case search::GridAstarStop::kExpired:
        result.status = SearchStatus::kBudgetExceeded;
        result.message = "time budget exceeded after " + std::to_string(out.expanded) +
                         " expansions";
        return run.finish(result);
      case search::GridAstarStop::kNodeBudget:
      case search::GridAstarStop::kExpansionBudget:
        result.status = SearchStatus::kBudgetExceeded;
        result.message = "node budget of " + std::to_string(config_.max_nodes) + " exhausted";
        return run.finish(result);
      case search::GridAstarStop::kExhausted:
        break;
    }
  } else {
    const double w = config_.heuristic_weight;
    search::GridCells& cells = astar_.cells;
    // Returns false at the node budget.
    auto push = [&](const Vec3i& cell, std::int64_t g, std::int32_t parent, int dir) -> bool {
      const std::int64_t lin = grid_.linear(cell);
      std::int32_t slot;
      if ((grid_.stateOf(lin, cell) & search::GridCells::kHasNode) != 0) {
        slot = cells.slotOf(lin);
      } else {
        slot = astar_.makeNode(lin, cell, heuristic(cell), config_.max_nodes);
        if (slot < 0) return false;
      }
      search::GridNode& n = nodes[static_cast<std::size_t>(slot)];
      if ((cells.rawState(lin) & search::GridCells::kClosed) != 0 || g >= n.g ||
          n.h >= search::grid_cost::kUnreachable)
        return true;
      n.g = g;
      n.parent = parent;
      n.dir = static_cast<std::int8_t>(dir);
      astar_.open.push(search::gridOpenKey(g, n.h, w), slot);
      return true;
    };
    if (!push(start_cell, 0, -1, -1)) {
      result.status = SearchStatus::kBudgetExceeded;
      result.message = "node budget of " + std::to_string(config_.max_nodes) + " exhausted";
      return run.finish(result);
    }
    while (!astar_.open.empty()) {
      const std::int32_t idx = astar_.open.pop().node;
      const search::GridNode cur = nodes[static_cast<std::size_t>(idx)];
      const std::int64_t here = grid_.linear(cur.cell);
      if ((cells.rawState(here) & search::GridCells::kClosed) != 0) continue;
      cells.close(here);
      ++result.expanded_nodes;
      expandedNear(cur);
      if (here == goal_lin_) {
        reached = idx;
        break;
      }
      if (result.expanded_nodes % kDeadlineCheckEvery == 0 && deadline.expired()) {
        result.status = SearchStatus::kBudgetExceeded;
        result.message = "time budget exceeded after " + std::to_string(result.expanded_nodes) +
                         " expansions";
        return run.finish(result);
      }
      bool budget = false;
      auto tryDirection = [&](int d) {
        const Vec3i n = cur.cell + dirs.offset[d];
        if (n != goal_cell_ && grid_.blocked(n)) return true;
        if (!grid_.inside(n)) return true;
        Vec3i found;
        const JumpStop s = jump(cur.cell, d, &found, deadline);
        if (s == JumpStop::kBudget) return false;
        if (s == JumpStop::kFound) {
          // A jump is a multiple of one of the 26 offsets: steps times that move's cost.
          const Vec3i delta = found - cur.cell;
          const std::int64_t steps = delta.cwiseAbs().maxCoeff();
          if (!push(found, cur.g + steps * search::grid_cost::kStep[dirs.nonzero[d]], idx, d))
            budget = true;
          ++result.generated_nodes;
        }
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
          for (const auto& cells_of : f.blockers)
            if (!(grid_.blocked(cur.cell + dirs.offset[cells_of[0]]) ||
                  (cells_of[1] >= 0 && grid_.blocked(cur.cell + dirs.offset[cells_of[1]])))) {
              all_blocked = false;
              break;
            }
          if (all_blocked) in_time = tryDirection(f.direction);
        }
      }
      if (!in_time) {
        result.status = SearchStatus::kBudgetExceeded;
        result.message = "time budget exceeded while jumping";
        return run.finish(result);
      }
      if (budget) {
        result.status = SearchStatus::kBudgetExceeded;
        result.message = "node budget of " + std::to_string(config_.max_nodes) + " exhausted";
        return run.finish(result);
      }
    }
  }
  if (reached < 0) {
    result.status = SearchStatus::kNoPath;
    result.message = "open set exhausted after " + std::to_string(result.expanded_nodes) +
                     " expansions: the goal is not reachable on the grid";
    return run.finish(result);
  }
  PointList path;
  for (std::int32_t i = reached; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent)
    path.push_back(position(nodes[static_cast<std::size_t>(i)]));
  std::reverse(path.begin(), path.end());
  if (path.size() == 1) path.push_back(goal.p);  // start and goal in one cell
  path.front() = start.p;
  path.back() = goal.p;
  result.cost = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) result.cost += (path[i + 1] - path[i]).norm();
  result.waypoints = std::move(path);
  result.status = SearchStatus::kSuccess;
  return run.finish(result);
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
