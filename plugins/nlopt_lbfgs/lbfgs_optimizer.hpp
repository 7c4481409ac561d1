// `nlopt_lbfgs`: Eq. (13) minimised with L-BFGS: NLopt's (LD_LBFGS), the solver the paper
// uses (§3.3.3), or our own with NLopt's stopping rules (parameter `backend`, lbfgs_solve.hpp).
// The obstacle term reads the map's fused distance d_hat and its gradient at every free
// control point.
#pragma once

#include "lbfgs_solve.hpp"
#include "poiplan/optimizer.hpp"

namespace poiplan::optim {

class LbfgsOptimizer final : public Optimizer {
 public:
  LbfgsOptimizer(const ParamSet& params, const PluginContext& context);
  static ParamSchema schema();
  OptimizeResult optimize(const MapQueries& map, const BSplineTrajectory& initial,
                          const OptimizeRequest& request) override;
  double clearanceTarget() const override { return config_.weights.d_opt; }

 private:
  LbfgsConfig config_;
  Vehicle vehicle_;
  LbfgsWorkspace workspace_;  ///< the native solver's storage between optimisations
};

}  // namespace poiplan::optim
