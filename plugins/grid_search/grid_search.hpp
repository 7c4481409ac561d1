// Grid A* and 3-D jump point search over the searchers' voxel grid, followed
// by the shared time parameterisation (search_common).
//
// Both search 26-connected cells of the map's resolution; a cell is blocked
// when its centre is inflated-occupied or closer than d_sear in the long-term
// map (search::ClearanceChecker). Moves may cut corners (only the target cell
// must be free); the time parameterisation re-checks every edge it uses at
// half-voxel samples. Step costs are Euclidean in fixed point (2^20 units per
// cell, search_common/grid_astar.hpp, so that equal moves tie exactly); the
// heuristic is the 3-D octile distance (consistent), weighted by
// heuristic_weight (1: optimal). Both run on the shared grid A*'s cell table,
// nodes and open list; A* is its loop (GridAstar::run). Ties in f go to the
// entry pushed last (the deepest), a total order (docs/searchers.md).
// With obstacle_heuristic, h = max(octile, L), L the coarse field's lower bound
// of the collision-free distance (coarse_distance_field.hpp): admissible as far
// as L is, but not consistent (L is constant per coarse cell), so with the
// closed set A* may return a path somewhat longer than the shortest grid path;
// cells whose coarse cell cannot reach the goal's are not generated.
// POIs: the closest occupied voxel of every expanded node inside the band
// (A*: every popped cell; JPS: every popped jump point).
// Thread safety: one search at a time per object (buffers are reused).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "poiplan/search_common/coarse_distance_field.hpp"
#include "poiplan/search_common/grid_astar.hpp"
#include "poiplan/search_common/searcher_config.hpp"
#include "poiplan/search_common/time_parameterization.hpp"
#include "poiplan/searcher.hpp"
#include "search_grid.hpp"

namespace poiplan::grid_search {

enum class Algorithm { kAStar, kJps };
const char* toString(Algorithm a);

struct GridSearchConfig {
  search::CommonSearchConfig common{search::kDefaultDSear, 1000.0};
  double heuristic_weight = 1.0;            ///< f = g + w h; 1 finds shortest grid paths
  std::int64_t max_nodes = 4000000;         ///< node budget
  search::TimeParameterizationConfig timing;
  /// h = max(octile, the coarse field's lower bound of the collision-free distance).
  bool obstacle_heuristic = false;  // off by default: docs/searchers.md (cost measured on the forest)
  /// POIs along the returned path (default), or of every examined sample (docs/searchers.md).
  search::PoiSource poi_source = search::PoiSource::kPath;
  search::CoarseFieldConfig obstacle_field;

  static GridSearchConfig fromParams(const ParamSet& params);
  void validate(const std::string& owner) const;
};

ParamSchema gridSearchSchema();

class GridSearch {
 public:
  GridSearch(Algorithm algorithm, GridSearchConfig config, const Vehicle& vehicle);
  SearchResult search(const MapQueries& map, const State& start, const State& goal,
                      const Deadline& deadline);
  const GridSearchConfig& config() const { return config_; }
  /// The grid path only (cell centres; first and last replaced by start.p and goal.p), for
  /// tests comparing A* and JPS; `cost` is its length in metres.
  SearchResult searchGridPath(const MapQueries& map, const State& start, const State& goal,
                              const Deadline& deadline);

 private:
  enum class JumpStop { kFound, kNone, kBudget };

  /// The heuristic of cell c in grid_cost units (search::grid_cost::kUnreachable: never pushed).
  std::int64_t heuristic(const Vec3i& c) const;
  JumpStop jump(const Vec3i& from, int dir, Vec3i* found, const Deadline& deadline);
  bool hasForced(const Vec3i& c, int dir);
  /// hasForced() for an interior cell c with linear index `lin`.
  bool hasForcedInterior(const Vec3i& c, std::int64_t lin, int dir);

  Algorithm algorithm_;
  GridSearchConfig config_;
  std::string owner_;
  search::DynamicLimits limits_;
  double body_radius_ = 0.0;  ///< the vehicle's
  /// The clearance a cell keeps: d_sear, and at least what keeps the body off every voxel.
  double clearance(const MapQueries& map) const;
  SearchGrid grid_;
  /// The shared grid A* (search_common/grid_astar.hpp): its cell table, nodes and open list
  /// serve JPS too.
  search::GridAstar astar_;
  Vec3i goal_cell_{Vec3i::Zero()};
  std::int64_t goal_lin_ = 0;  ///< grid_.linear(goal_cell_)
  search::CoarseDistanceField field_;
  bool use_field_ = false;
  std::size_t jump_steps_ = 0;
};

}  // namespace poiplan::grid_search
