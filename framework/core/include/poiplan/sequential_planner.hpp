// The sequential POI-refinement planner (paper Algorithm 1, DESIGN.md
// "The pipeline"), for any Map, Searcher and Optimizer.
//
//   search (POIs -> map) -> fit B-spline -> loop { optimize; closest obstacles
//   along the result -> map.pois()->addPois; stop when none is new or at max_loops }
//   -> safety validation against the inflated long-term occupancy (retry with a
//   larger obstacle weight, then fall back to the search trajectory) -> result.
//
// A map that keeps no POIs (Map::pois() is nullptr) learns none, so the loop ends after one
// pass: that is how the ESDF and point-map baselines run through it.
// Thread safety: one plan at a time per instance (it mutates the map's POIs).
#pragma once

#include <memory>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "poiplan/deadline.hpp"
#include "poiplan/map.hpp"
#include "poiplan/optimizer.hpp"
#include "poiplan/params.hpp"
#include "poiplan/safety.hpp"
#include "poiplan/searcher.hpp"

namespace poiplan {

/// Which obstacles become points of interest, and when the refinement loop runs again
/// (paper §3.2 and §3.1; the extension beyond the band is measured in docs/results-poi.md).
struct PoiPolicy {
  /// How far from a trajectory sample its closest obstacle is sought.
  enum class Reach {
    kBand,             ///< the paper's rule: only where the map's band knows it (within d_map)
    kClearanceTarget,  ///< out to the optimizer's clearance target (Optimizer::clearanceTarget());
                       ///< the band's rule for an optimizer that declares none
    kRadius,           ///< out to `radius`
  };
  Reach reach = Reach::kClearanceTarget;
  double radius = 0.0;  ///< [m], with kRadius; at least the band's width is searched
  /// Loop rule [m]. 0: the paper's: loop again while any new POI appears. > 0: loop again only
  /// while some trajectory sample's closest obstacle is nearer, by more than this, than the
  /// map's distance there (a POI that tells the optimizer something new); POIs that only
  /// repeat what the map knows (neighbouring voxels of known obstacles) are still added.
  double tolerance = 0.1;
  /// Beyond the band: points this far [m] to the four sides of every third trajectory sample
  /// contribute their closest obstacles too, so that an optimisation already knows the
  /// obstacles it moves the trajectory toward (fewer loops). 0: only the samples themselves.
  double corridor = 0.5;
  /// Beyond the band: the search trajectory's samples (and corridor) contribute POIs before the
  /// first optimisation, beside the searcher's own. false: only the optimised trajectories'
  /// samples do (for the ablation).
  bool search_samples = true;

  /// The radius [m] the planner searches with an optimizer whose clearance target is
  /// `clearance_target` (0: it declares none); 0 stands for the band's rule.
  double radiusFor(double clearance_target) const;
  /// As `planner.poi_radius` is written: "band", "d_opt" or metres ("1.5").
  std::string text() const;
  /// Reads `planner.poi_radius`. @throw ConfigError "is not allowed: ..." naming the choices.
  void parse(const std::string& text);
};

struct PlannerOptions {
  int max_loops = 8;  ///< most optimisations in the refinement loop
  /// The loop also stops when an optimisation moves no control point farther than this
  /// [m] (the paper's "until no new POIs are detected or the trajectory converges"):
  /// POIs a nearly unchanged trajectory exposes are the neighbouring surface voxels of
  /// obstacles it already sees. 0: stop only when no new POI appears.
  double converge_tolerance = 0.05;
  double time_budget_ms = 2000.0;  ///< for search plus every loop; 0: no limit
  /// Target spacing of B-spline control points along the path [m]; sets the knot
  /// interval. Much finer spacing makes the acceleration control points (q
  /// differences over dt^2) stiff and slows L-BFGS down (measured in
  /// plugins/nlopt_lbfgs/tests); 0.5 m is Fast-Planner's choice too.
  double control_point_spacing = 0.5;
  int safety_retries = 2;               ///< re-optimisations when the safety check fails
  double obstacle_weight_growth = 4.0;  ///< factor on lambda_o per safety retry
  /// Ask the optimizer to keep every control point inside workspaceBox(): the
  /// generated scenes have neither ground nor ceiling, so without it the
  /// obstacle term can push a trajectory out of the map.
  bool workspace_bounds = true;
  double z_min = -1000.0;  ///< lowest altitude of the control points [m] (world z)
  double z_max = 1000.0;   ///< highest altitude of the control points [m] (world z)
  /// Altitude [m] the optimizer is pulled toward (OptimizeRequest::preferred_z); NaN: none.
  double preferred_z = std::numeric_limits<double>::quiet_NaN();
  double height_weight = 0.05;  ///< [1/m^2] weight of that pull
  SafetyOptions safety;
  PoiPolicy poi;

  /// The `planner` section's declarations, each default the member's above.
  static ParamSchema schema();
  /// What is wrong with `value` for the planner key `key` beyond its schema type (a
  /// poi_radius or preferred_z that is no allowed word or number), or nothing.
  static std::optional<std::string> problemWith(const std::string& key, const ParamValue& value);
  /// From the configuration's `planner` section (schema()).
  /// @throw ConfigError naming the key, the value and the allowed range.
  static PlannerOptions fromParams(const ParamSet& params);
  /// Every option inside the range schema() declares, and z_min below z_max.
  /// @throw ConfigError "planner: KEY = VALUE ..." (options built in C++ take this path).
  void validate() const;
};

enum class PlanStatus {
  kSuccess,       ///< a validated trajectory (possibly the search fallback)
  kSearchFailed,  ///< the searcher found no initial trajectory
  kUnsafe,        ///< neither the optimised nor the search trajectory passed validation
  /// A plugin broke its contract (plugin_contracts.hpp): it threw, returned a trajectory that
  /// is empty, not finite or ends elsewhere, moved fixed control points, or overran its
  /// deadline. The message names the plugin and the rule.
  kPluginContract,
};
const char* toString(PlanStatus status);

/// One pass of the refinement loop.
struct LoopRecord {
  int index = 0;  ///< 1-based
  OptimizeStatus status = OptimizeStatus::kFailed;
  int iterations = 0;
  CostTerms cost;
  std::size_t new_pois = 0;       ///< POIs the optimised trajectory exposed
  std::size_t new_pois_band = 0;    ///< of these, closer to their sample than the band width
  std::size_t new_pois_beyond = 0;  ///< and farther (only with poi_radius > 0)
  std::size_t informative = 0;      ///< samples that learnt a nearer obstacle (poi_tolerance)
  double max_displacement = 0.0;  ///< [m] largest control point move of this optimisation
  bool converged = false;         ///< max_displacement < converge_tolerance: the loop stopped here
  double optimize_ms = 0.0;
  double poi_ms = 0.0;  ///< collecting closest obstacles and rebuilding the POI map
};

/// Where a plan's time went, by stage: wall clock, and the planning thread's CPU time (which
/// a busy machine does not inflate).
struct PlanTiming {
  double search_ms = 0.0;
  double fit_ms = 0.0;
  double optimize_ms = 0.0;  ///< all loops and safety retries
  double poi_ms = 0.0;
  double safety_ms = 0.0;
  double total_ms = 0.0;
  double search_cpu_ms = 0.0, fit_cpu_ms = 0.0, optimize_cpu_ms = 0.0, poi_cpu_ms = 0.0,
         safety_cpu_ms = 0.0, total_cpu_ms = 0.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kSearchFailed;
  std::string message;  ///< why, when not kSuccess; notes (fallback) otherwise
  SearchResult search;
  std::shared_ptr<const BSplineTrajectory> initial;  ///< the fitted search trajectory
  std::shared_ptr<const Trajectory> trajectory;      ///< the returned one
  bool used_search_fallback = false;
  std::vector<LoopRecord> loops;
  int safety_retries = 0;
  bool time_rescaled = false;
  std::size_t pois_from_search = 0;        ///< new POIs the search contributed (its own and,
                                           ///< with poi_radius > 0, its samples' beyond the band)
  std::size_t pois_from_search_beyond = 0;  ///< of these, from samples beyond the band
  std::size_t pois_from_optimization = 0;  ///< new POIs the loops contributed
  PointList pois;                          ///< every POI offered to the map (voxel centres, unique)
  SafetyReport safety;
  PlanTiming timing;
  bool ok() const { return status == PlanStatus::kSuccess; }
};

/// The plugins' names, for messages that blame the right one.
struct ComponentNames {
  std::string map = "map";
  std::string searcher = "searcher";
  std::string optimizer = "optimizer";
};

class SequentialPlanner {
 public:
  /// The components must outlive the planner.
  SequentialPlanner(Map& map, Searcher& searcher, Optimizer& optimizer, const Vehicle& vehicle,
                    PlannerOptions options = {}, ComponentNames names = {});
  /// Search, then the POI refinement loop, then the safety check. The work stops at the
  /// earlier of `host` (a caller's cancel condition, or a test's deterministic deadline) and
  /// `time_budget_ms` from now.
  PlanResult plan(const State& start, const State& goal, const Deadline& host = Deadline());

  /// The radius the POI collection uses [m] (PoiPolicy::radiusFor the optimizer's clearance
  /// target); 0: the band's rule.
  double poiRadius() const { return poi_radius_; }

  /// Closest obstacles of a trajectory's samples, split by where they come from.
  struct Exposed {
    PointList band;    ///< closer to their sample than the map's band width
    PointList beyond;  ///< farther (only with a radius beyond the band)
    /// Samples whose closest obstacle is nearer than the map's current distance there by more
    /// than the tolerance: what the optimizer does not know yet.
    std::size_t informative = 0;
    /// The first answer of the map that broke its contract (plugin_contracts.hpp), or "".
    std::string broken;
  };
  /// Every `spacing` along `traj`: the closest occupied voxel within `radius` (0: the band's,
  /// closestObstacle; else closestObstacleWithin, at least out to the band), judged against
  /// the map's distance before the POIs are added; with a radius, also those of the points
  /// `corridor` to the sides (PoiPolicy::corridor; not counted as informative).
  static Exposed exposeObstacles(const MapQueries& map, const Trajectory& traj, double spacing,
                                 double radius, double tolerance, double corridor = 0.0);

  /// The box the optimizer keeps control points in: `map_bounds` shrunk by the
  /// body radius on every side, its z range clipped to [z_min, z_max]. An axis
  /// left empty (a map thinner than the body, limits outside the map) collapses
  /// to the middle of what remains, so the box is never empty.
  static Box3 workspaceBox(const Box3& map_bounds, const Vehicle& vehicle,
                           const PlannerOptions& options);

 private:
  class Run;  // one plan's state and its stages (sequential_planner.cpp)

  Map& map_;
  Searcher& searcher_;
  Optimizer& optimizer_;
  Vehicle vehicle_;
  PlannerOptions options_;
  ComponentNames names_;
  double poi_radius_;  ///< options_.poi.radiusFor(optimizer's clearance target)
  PoiMemory* poi_memory_ = nullptr;  ///< map_.pois(): nullptr when the map keeps none
};

}  // namespace poiplan
