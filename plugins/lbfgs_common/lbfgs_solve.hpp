// L-BFGS on the discretised objective of Eq. (13), shared by the nlopt_lbfgs and ego_rebound
// plugins, with two backends: NLopt's (LD_LBFGS, Luksan's code), the solver the paper uses
// (§3.3.3), and our own (lbfgs.hpp), which keeps NLopt's stopping rules and deadline polling
// without its per-solve allocation and bookkeeping (docs/performance.md, issue 23). NLopt is
// private to this library.
#pragma once

#include <string>

#include "lbfgs.hpp"
#include "optimizer_params.hpp"
#include "poiplan/deadline.hpp"
#include "poiplan/optimizer.hpp"
#include "spline_objective.hpp"

namespace poiplan::optim {

enum class LbfgsBackend {
  kNlopt,   ///< NLopt's LD_LBFGS
  kNative,  ///< lbfgs.hpp
};
const char* toString(LbfgsBackend backend);

struct LbfgsConfig {
  ObjectiveWeights weights;
  int max_iterations = kDefaultMaxIterations;  ///< NLopt counts evaluations (maxeval); L-BFGS needs ~1.1 per step
  double ftol_rel = 1e-5;     ///< relative change of F that counts as converged
  double xtol_rel = 1e-6;     ///< relative change of x that counts as converged
  int memory = 8;             ///< L-BFGS history length (NLopt's vector storage)
  /// NLopt here (ego_rebound's choice); the nlopt_lbfgs plugin's parameter `backend` picks.
  LbfgsBackend backend = LbfgsBackend::kNlopt;
};

/// The native solver's storage, kept by a caller from one optimisation to the next so that a
/// solve of a size it has seen allocates nothing.
struct LbfgsWorkspace {
  LbfgsSolver solver;
};

/// Minimises `objective` from its initial variables with the configured L-BFGS under
/// `deadline`; fills the status, iterations, costs and trajectory of a result. With NLopt,
/// iterations are the evaluations (NLopt does not count steps); natively, accepted steps.
/// `workspace` (native backend only; null: one per thread) holds the solver between calls.
OptimizeResult minimiseWithLbfgs(const SplineObjective& objective, const LbfgsConfig& config,
                                 const Deadline& deadline, LbfgsWorkspace* workspace = nullptr);

}  // namespace poiplan::optim
