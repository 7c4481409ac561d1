// The Optimizer interface (paper §3.3.3): improves a B-spline trajectory
// against a map's distance field.
#pragma once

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

class Optimizer : public Component {
 public:
  ~Optimizer() override;
  virtual OptimizeResult optimize(const Map& map, const BSplineTrajectory& initial,
                                  const Deadline& deadline) = 0;
};

}  // namespace poiplan
