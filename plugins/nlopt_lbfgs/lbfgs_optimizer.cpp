#include "lbfgs_optimizer.hpp"

namespace poiplan::optim {

ParamSchema LbfgsOptimizer::schema() {
  const LbfgsConfig d;  // the defaults, declared once
  ParamSchema s;
  addCommonParams(s)
      .addDouble("ftol_rel", d.ftol_rel, 0.0, 1.0, "",
                 "stop when F changes by less than this fraction")
      .addDouble("xtol_rel", d.xtol_rel, 0.0, 1.0, "",
                 "stop when x changes by less than this fraction")
      .addInt("memory", d.memory, 1, 100, "", "L-BFGS history length")
      .addString("backend", "native", {"native", "nlopt"},
                 "the L-BFGS code: native (our own, lbfgs_common/lbfgs.hpp: two-loop recursion, "
                 "strong-Wolfe line search, NLopt's stopping rules) or nlopt (NLopt's LD_LBFGS, "
                 "the paper's solver)");
  return s;
}

LbfgsOptimizer::LbfgsOptimizer(const ParamSet& p, const PluginContext& context)
    : vehicle_(context.vehicle) {
  config_.weights = weightsFrom(p);
  config_.max_iterations = static_cast<int>(p.getInt("max_iterations"));
  config_.ftol_rel = p.getDouble("ftol_rel");
  config_.xtol_rel = p.getDouble("xtol_rel");
  config_.memory = static_cast<int>(p.getInt("memory"));
  config_.backend = parseLbfgsBackend(p.getString("backend"));
}

OptimizeResult LbfgsOptimizer::optimize(const Map& map, const BSplineTrajectory& initial,
                                        const OptimizeRequest& request) {
  const ObjectiveWeights w = scaled(config_.weights, request);
  if (initial.controlPoints().size() < 7) {
    OptimizeResult r;
    r.trajectory = initial;
    r.status = OptimizeStatus::kConverged;
    r.stop_reason = "no free control point (trajectory too short)";
    return r;
  }
  const SplineObjective objective(initial, w, vehicle_, distanceFieldTerm(map, w.d_opt),
                                  request.workspace);
  return minimiseWithLbfgs(objective, config_, request.deadline, &workspace_);
}

}  // namespace poiplan::optim
