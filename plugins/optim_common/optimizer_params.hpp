// Parameters every optimizer shares, declared once so that one
// `--set optimizer.params.d_opt=...` means the same for each of them.
#pragma once

#include "poiplan/params.hpp"
#include "spline_objective.hpp"

namespace poiplan::optim {

/// Every optimizer's default max_iterations (LbfgsConfig, IpoptConfig and the schema).
inline constexpr int kDefaultMaxIterations = 200;

/// Adds d_opt, lambda_s, lambda_o, lambda_f, lambda_b and max_iterations to `schema`.
ParamSchema& addCommonParams(ParamSchema& schema);
/// Reads them back.
ObjectiveWeights weightsFrom(const ParamSet& params);

}  // namespace poiplan::optim
