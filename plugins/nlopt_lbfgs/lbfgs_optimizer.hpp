// `nlopt_lbfgs`: Eq. (13) minimised with NLopt's L-BFGS (LD_LBFGS), the
// solver the paper uses (§3.3.3). The obstacle term reads the map's fused
// distance d_hat and its gradient at every free control point.
#pragma once

#include "optimizer_params.hpp"
#include "poiplan/optimizer.hpp"
#include "spline_objective.hpp"

namespace poiplan::optim {

struct LbfgsConfig {
  ObjectiveWeights weights;
  int max_iterations = 200;   ///< NLopt counts evaluations (maxeval); L-BFGS needs ~1.1 per step
  double ftol_rel = 1e-5;     ///< relative change of F that counts as converged
  double xtol_rel = 1e-6;     ///< relative change of x that counts as converged
  int memory = 8;             ///< L-BFGS history length (NLopt's vector storage)
};

/// Minimises `objective` from its initial variables with NLopt L-BFGS under
/// `deadline`; fills the status, iterations, costs and trajectory of a result.
OptimizeResult minimiseWithLbfgs(const SplineObjective& objective, const LbfgsConfig& config,
                                 const Deadline& deadline);

class LbfgsOptimizer final : public Optimizer {
 public:
  LbfgsOptimizer(const ParamSet& params, const PluginContext& context);
  static ParamSchema schema();
  OptimizeResult optimize(const Map& map, const BSplineTrajectory& initial,
                          const OptimizeRequest& request) override;

 private:
  LbfgsConfig config_;
  Vehicle vehicle_;
};

}  // namespace poiplan::optim
