#include "lbfgs_optimizer.hpp"

namespace poiplan::optim {

namespace {
/// nlopt_lbfgs: each parameter stated once (param_table.hpp).
const ParamTable<LbfgsConfig>& table() {
  static const ParamTable<LbfgsConfig> built = [] {
    ParamTable<LbfgsConfig> t;
    includeCommon(t)
        .number("ftol_rel", &LbfgsConfig::ftol_rel, 0.0, 1.0, "",
                "stop when F changes by less than this fraction")
        .number("xtol_rel", &LbfgsConfig::xtol_rel, 0.0, 1.0, "",
                "stop when x changes by less than this fraction")
        .integer("memory", &LbfgsConfig::memory, 1, 100, "", "L-BFGS history length")
        .choice("backend", &LbfgsConfig::backend,
                {{"native", LbfgsBackend::kNative}, {"nlopt", LbfgsBackend::kNlopt}},
                "the L-BFGS code: native (our own, lbfgs_common/lbfgs.hpp: two-loop recursion, "
                "strong-Wolfe line search, NLopt's stopping rules) or nlopt (NLopt's LD_LBFGS, "
                "the paper's solver)");
    return t;
  }();
  return built;
}

/// The plugin's defaults: LbfgsConfig's, with our own solver (ego_rebound keeps NLopt's).
LbfgsConfig pluginDefaults() {
  LbfgsConfig d;
  d.backend = LbfgsBackend::kNative;
  return d;
}
}  // namespace

ParamSchema LbfgsOptimizer::schema() { return table().schema(pluginDefaults()); }

LbfgsOptimizer::LbfgsOptimizer(const ParamSet& p, const PluginContext& context)
    : config_(table().read(p, pluginDefaults())), vehicle_(context.vehicle) {}

OptimizeResult LbfgsOptimizer::optimize(const MapQueries& map, const BSplineTrajectory& initial,
                                        const OptimizeRequest& request) {
  const ObjectiveWeights w = scaled(config_.weights, request);
  if (auto trivial = withoutFreeControlPoints(initial)) return *trivial;
  const SplineObjective objective(initial, w, vehicle_, distanceFieldTerm(map, w.d_opt),
                                  request.workspace);
  return minimiseWithLbfgs(objective, config_, request.deadline, &workspace_);
}

}  // namespace poiplan::optim
