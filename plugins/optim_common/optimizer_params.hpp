// Parameters every optimizer shares, declared once so that one
// `--set optimizer.params.d_opt=...` means the same for each of them.
#pragma once

#include "poiplan/param_table.hpp"
#include "poiplan/params.hpp"
#include "spline_objective.hpp"

namespace poiplan::optim {

/// Every optimizer's default max_iterations (LbfgsConfig, IpoptConfig and the schema).
inline constexpr int kDefaultMaxIterations = 200;

/// d_opt, lambda_s, lambda_o, lambda_f and lambda_b, each stated once (param_table.hpp); the
/// defaults are the paper's §4.1.3 settings, ObjectiveWeights' own.
const ParamTable<ObjectiveWeights>& weightsTable();

/// Every optimizer's shared parameters: weightsTable() bound to `Config::weights`, then
/// `max_iterations` bound to `Config::max_iterations`.
template <class Config>
ParamTable<Config>& includeCommon(ParamTable<Config>& table) {
  table.include(&Config::weights, weightsTable());
  return table.integer("max_iterations", &Config::max_iterations, 1, 100000, "",
                       "most solver iterations per optimisation");
}

}  // namespace poiplan::optim
