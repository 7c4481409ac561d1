// The improved hybrid A* of the paper (§3.3.1, Algorithm 2): a kinodynamic
// search over constant-jerk motion primitives that records POIs.
//
// State s = (p, v, a); input jerk u, constant over a primitive (u, tau).
// Expand: for every duration tau in {tau_max k / n : k = 1..n} and every jerk
//   u in {-m..m}^3 * j_tau / m (per axis, m = jerk_levels), with
//   j_tau = min(max_jerk, max_acc / tau) so that one primitive can change an
//   acceleration component by at most max_acc; end states by Eq. (7).
// Prune: one node per position voxel (cell size prune_resolution, default the
//   map's resolution): a primitive ending in a voxel that is closed, or open
//   with a cost that is not lower, is dropped; a cheaper one replaces the open
//   node. Primitives ending in their parent's voxel are dropped.
// Cost: g = sum over primitives of (|u|^2 + rho) tau, i.e. Eq. (8)'s control
//   energy without the division by the duration, plus the time term rho T
//   (docs/searchers.md says why). Heuristic: h = min_T E(T) + rho T, the cost
//   of the best unconstrained connection (pontryagin_heuristic.hpp); priority
//   f = g + heuristic_weight * h. With obstacle_heuristic, the free-path field
//   (free_path_field.hpp) gives B, a lower bound of the free walk's length on the map's
//   voxel grid, and O, the same walk's length without obstacles (octile), and:
//    - obstacle_bound = stretch (default): h = Pontryagin to a goal moved to |p - goal| B / O
//      from p (the detour ratio B / O applied to the straight distance; B = O in free space,
//      where h is unchanged), in the direction of the point obstacle_lookahead down the
//      field's cell walk (toward the window; the straight line with lookahead 0). Inflated,
//      not admissible: docs/searchers.md says what it costs in path quality;
//    - obstacle_bound = duration: the path is at least L = max(|p - goal|,
//      B / kWalkRatio - sqrt3 r) long, so it lasts at least L / max_vel: h is the minimum
//      restricted to T >= L / max_vel (>= max(Pontryagin, rho L / max_vel)), admissible as
//      far as L is (docs/searchers.md).
//   Either way positions whose cell cannot reach the goal's are not generated.
// CheckFeasible: |a| <= max_acc (ends of the primitive; a is linear),
//   |v| <= max_vel (exact maximum), and every sample, spaced half a voxel in
//   travel, free by search::ClearanceChecker (d_sear in the long-term map).
// POIs: every checked sample inside the band records c_oc (deduplicated).
// One-shot: every one_shot_interval expansions, the minimum-jerk connection to
//   the goal with the heuristic's optimal duration (lengthened by steps of 10 %,
//   up to 3x, until it keeps the limits) is checked like a primitive; the
//   search ends when one is feasible.
// Thread safety: one search at a time per object (buffers are reused).
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "poiplan/search_common/free_path_field.hpp"
#include "poiplan/search_common/searcher_config.hpp"
#include "poiplan/searcher.hpp"
#include "pontryagin_heuristic.hpp"

namespace poiplan::hybrid_astar {

struct HybridAStarConfig {
  search::CommonSearchConfig common;   ///< d_sear, time_budget_ms
  double max_jerk = 20.0;              ///< [m/s^3] cap of the jerk magnitude per axis
  int jerk_levels = 1;                 ///< jerk values per axis and sign
  double max_duration = 0.8;           ///< [s] longest primitive
  int duration_steps = 2;              ///< primitive durations max_duration * k / steps
  double time_weight = 10.0;           ///< rho: cost per second, in g and in h
  double heuristic_weight = 5.0;       ///< epsilon in f = g + epsilon h (1: admissible A*)
  int one_shot_interval = 1;           ///< expansions between one-shot attempts
  std::int64_t max_nodes = 100000;     ///< node pool size
  double prune_resolution = 0.0;       ///< [m] pruning voxel; 0 = the map's resolution
  /// How the free-path field raises h (above; docs/searchers.md "A field that sees walls").
  enum class ObstacleBound { kStretch, kDuration };
  /// Raise h by the free-path field's distance to the goal (free_path_field.hpp).
  bool obstacle_heuristic = false;
  ObstacleBound obstacle_bound = ObstacleBound::kStretch;
  /// Build the field only after this many expansions without success (0: at the start).
  std::int64_t obstacle_after_expansions = 0;
  double obstacle_lookahead = 1.5;  ///< [m] stretch: aim this far down the field's walk (0: straight)
  /// POIs along the returned path (default), or of every examined sample (docs/searchers.md).
  search::PoiSource poi_source = search::PoiSource::kPath;
  search::FreePathFieldConfig obstacle_field;  ///< its cell size (voxels) and region margin

  static HybridAStarConfig fromParams(const ParamSet& params);
  void validate(const std::string& owner) const;
};

ParamSchema hybridAStarSchema();

/// The search itself, independent of the plugin machinery (unit tests link it directly).
class HybridAStar {
 public:
  HybridAStar(HybridAStarConfig config, const Vehicle& vehicle);
  SearchResult search(const MapQueries& map, const State& start, const State& goal,
                      const Deadline& deadline);
  const HybridAStarConfig& config() const { return config_; }
  /// The cost the search assigns a trajectory: integral of |jerk|^2 plus rho * duration.
  double trajectoryCost(const PolyTrajectory& trajectory) const;
  /// The field of the last search (empty when obstacle_heuristic is off), for tests.
  const search::FreePathField& obstacleField() const { return field_; }
  /// The heuristic h of the last search's goal at `s` (without the weight), for tests.
  double heuristic(const State& s, const State& goal) const;

 private:
  struct Node {
    State state;
    double g = 0.0;
    double f = 0.0;
    double one_shot_T = 0.0;  ///< the heuristic's optimal duration to the goal
    Vec3 jerk{Vec3::Zero()};  ///< primitive from the parent
    double tau = 0.0;
    std::int32_t parent = -1;
    bool closed = false;
  };
  struct Primitive {
    Vec3 jerk;
    double tau;
  };

  std::uint64_t voxelKey(const Vec3& p) const;
  HeuristicValue heuristicAt(const State& s, const State& goal) const;
  SearchResult finish(std::int32_t node, const PolySegment& last, SearchResult r) const;

  HybridAStarConfig config_;
  search::DynamicLimits limits_;
  std::vector<Primitive> primitives_;
  // Reused between searches.
  std::vector<Node> nodes_;
  std::unordered_map<std::uint64_t, std::int32_t> index_;
  std::vector<std::pair<double, std::int32_t>> open_;
  Vec3 origin_{Vec3::Zero()};
  double inv_prune_ = 10.0;
  search::FreePathField field_;
  double field_slack_ = 0.0;  ///< sqrt3 r for the duration bound
};

}  // namespace poiplan::hybrid_astar
