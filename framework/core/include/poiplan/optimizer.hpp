// The Optimizer interface (paper §3.3.3): improves a B-spline trajectory
// against a map's distance field.
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "poiplan/component.hpp"
#include "poiplan/deadline.hpp"
#include "poiplan/map.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan {

enum class OptimizeStatus {
  kConverged,       ///< a stopping tolerance was met
  kMaxIterations,
  kBudgetExceeded,
  kFailed,          ///< the solver gave up; trajectory is the best seen
};
const char* toString(OptimizeStatus status);

/// The terms of Eq. (13) at the returned trajectory (already weighted).
struct CostTerms {
  double smoothness = 0.0;
  double obstacle = 0.0;
  double feasibility = 0.0;
  double total() const { return smoothness + obstacle + feasibility; }
};

struct OptimizeResult {
  OptimizeStatus status = OptimizeStatus::kFailed;
  std::string stop_reason;    ///< the solver's own words
  BSplineTrajectory trajectory;
  int iterations = 0;
  int evaluations = 0;
  CostTerms initial_cost;
  CostTerms final_cost;
  double time_ms = 0.0;
};

/// What the caller asks of one optimisation besides the trajectory.
///
/// The scales multiply the plugin's configured weights for this call only:
/// the sequential planner raises `obstacle_weight_scale` when a result fails
/// the safety check and `feasibility_weight_scale` when it breaks the limits.
///
/// `workspace` is the box (world frame) every free control point must stay in;
/// by the convex hull property of the B-spline the curve then stays in it too.
/// The sequential planner sets it to the map's bounds shrunk by the body radius
/// and clipped by `planner.z_min`/`z_max`. Optimizers widen it to contain the
/// fixed boundary control points, so a start or goal near the edge never makes
/// the problem infeasible. Unset: no bound. (Appended last, so that a plugin
/// built against the earlier three fields still reads them where they were.)
///
/// `preferred_z` (planner.preferred_z) is the altitude the caller would rather fly at, and
/// `height_weight` (planner.height_weight, 1/m^2) the weight of the soft cost
/// height_weight * sum (q_z - preferred_z)^2 over the free control points that pulls the
/// trajectory toward it; NaN or a weight of 0: no preference. An optimizer may ignore it.
struct OptimizeRequest {
  Deadline deadline;
  double obstacle_weight_scale = 1.0;
  double feasibility_weight_scale = 1.0;
  std::optional<Box3> workspace = std::nullopt;
  double preferred_z = std::numeric_limits<double>::quiet_NaN();
  double height_weight = 0.0;
};

/// Improves a trajectory. The first three and last three control points are
/// kept fixed, so the start and end states (position, velocity, acceleration)
/// of the input are those of the output.
class Optimizer : public Component {
 public:
  ~Optimizer() override;
  virtual OptimizeResult optimize(const MapQueries& map, const BSplineTrajectory& initial,
                                  const OptimizeRequest& request) = 0;
  /// The clearance [m] the optimizer's obstacle term aims for (the paper's d_opt): the planner
  /// collects POIs out to it (`planner.poi_radius: d_opt`, PoiPolicy). 0: it declares none, and
  /// that rule falls back to the band's.
  virtual double clearanceTarget() const { return 0.0; }
};

}  // namespace poiplan
