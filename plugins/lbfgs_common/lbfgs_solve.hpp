// NLopt's L-BFGS (LD_LBFGS) on the discretised objective of Eq. (13): the solver the paper uses
// (§3.3.3), shared by the nlopt_lbfgs and ego_rebound plugins. NLopt is private to this library.
#pragma once

#include "optimizer_params.hpp"
#include "poiplan/deadline.hpp"
#include "poiplan/optimizer.hpp"
#include "spline_objective.hpp"

namespace poiplan::optim {

struct LbfgsConfig {
  ObjectiveWeights weights;
  int max_iterations = kDefaultMaxIterations;  ///< NLopt counts evaluations (maxeval); L-BFGS needs ~1.1 per step
  double ftol_rel = 1e-5;     ///< relative change of F that counts as converged
  double xtol_rel = 1e-6;     ///< relative change of x that counts as converged
  int memory = 8;             ///< L-BFGS history length (NLopt's vector storage)
};

/// Minimises `objective` from its initial variables with NLopt L-BFGS under
/// `deadline`; fills the status, iterations, costs and trajectory of a result.
OptimizeResult minimiseWithLbfgs(const SplineObjective& objective, const LbfgsConfig& config,
                                 const Deadline& deadline);

}  // namespace poiplan::optim
