#include "optimizer_params.hpp"

namespace poiplan::optim {

ParamSchema& addCommonParams(ParamSchema& schema) {
  // Defaults are the paper's §4.1.3 settings, declared once in ObjectiveWeights.
  const ObjectiveWeights w;
  return schema
      .addDouble("d_opt", w.d_opt, 0.0, 10.0, "m",
                 "clearance target: phi(d) = (d - d_opt)^2 penalises d <= d_opt")
      .addDouble("lambda_s", w.lambda_s, 0.0, 1e6, "", "weight of the smoothness (jerk) term")
      .addDouble("lambda_o", w.lambda_o, 0.0, 1e6, "", "weight of the obstacle term")
      .addDouble("lambda_f", w.lambda_f, 0.0, 1e6, "",
                 "weight of the velocity/acceleration penalties")
      .addDouble("lambda_b", w.lambda_b, 0.0, 1e9, "1/m^2",
                 "weight of the penalty on control points outside the workspace box "
                 "(planner.workspace_bounds); 0 turns it off")
      .addInt("max_iterations", kDefaultMaxIterations, 1, 100000, "",
              "most solver iterations per optimisation");
}

ObjectiveWeights weightsFrom(const ParamSet& params) {
  ObjectiveWeights w;
  w.d_opt = params.getDouble("d_opt");
  w.lambda_s = params.getDouble("lambda_s");
  w.lambda_o = params.getDouble("lambda_o");
  w.lambda_f = params.getDouble("lambda_f");
  w.lambda_b = params.getDouble("lambda_b");
  return w;
}

}  // namespace poiplan::optim
