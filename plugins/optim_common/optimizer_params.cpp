#include "optimizer_params.hpp"

namespace poiplan::optim {

const ParamTable<ObjectiveWeights>& weightsTable() {
  static const ParamTable<ObjectiveWeights> table = [] {
    using W = ObjectiveWeights;
    ParamTable<W> t;
    t.number("d_opt", &W::d_opt, 0.0, 10.0, "m",
             "clearance target: phi(d) = (d - d_opt)^2 penalises d <= d_opt")
        .number("lambda_s", &W::lambda_s, 0.0, 1e6, "", "weight of the smoothness (jerk) term")
        .number("lambda_o", &W::lambda_o, 0.0, 1e6, "", "weight of the obstacle term")
        .number("lambda_f", &W::lambda_f, 0.0, 1e6, "",
                "weight of the velocity/acceleration penalties")
        .number("lambda_b", &W::lambda_b, 0.0, 1e9, "1/m^2",
                "weight of the penalty on control points outside the workspace box "
                "(planner.workspace_bounds); 0 turns it off");
    return t;
  }();
  return table;
}

}  // namespace poiplan::optim
