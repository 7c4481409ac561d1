#include "lbfgs_solve.hpp"

#include <nlopt.hpp>

#include <limits>
#include <stdexcept>

#include "lbfgs.hpp"
#include "poiplan/deadline.hpp"

namespace poiplan::optim {

const char* toString(LbfgsBackend backend) {
  return backend == LbfgsBackend::kNative ? "native" : "nlopt";
}

namespace {
struct CallbackData {
  const SplineObjective* objective = nullptr;
  const Deadline* deadline = nullptr;
  bool deadline_stop = false;  ///< the callback stopped the solver because the deadline expired
  int evaluations = 0;
  double best_f = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
};

double callback(unsigned n, const double* x, double* grad, void* data) {
  auto* d = static_cast<CallbackData*>(data);
  // NLopt's maxtime covers the end time; a stop condition is only seen by polling.
  // Luksan's L-BFGS may report the stop as a generic failure, hence the flag.
  // Once stopped, NLopt may still evaluate a few times before it returns: no more polls.
  if (d->deadline_stop) throw nlopt::forced_stop();
  if (d->evaluations > 0 && d->deadline->expired()) {
    d->deadline_stop = true;
    throw nlopt::forced_stop();
  }
  ++d->evaluations;
  const double f = d->objective->evaluate(x, grad);
  if (f < d->best_f) {
    d->best_f = f;
    d->best_x.assign(x, x + n);
  }
  return f;
}

/// The spline objective for the native solver; keeps the cost terms of its lowest value.
class NativeObjective final : public LbfgsFunction {
 public:
  explicit NativeObjective(const SplineObjective& objective) : objective_(objective) {}
  double evaluate(const double* x, double* g) override {
    CostTerms terms;
    const double f = objective_.evaluate(x, g, &terms);
    if (first_) initial = terms;
    if (first_ || f < best_f) {
      best_f = f;
      best = terms;
    }
    first_ = false;
    return f;
  }
  CostTerms initial, best;
  double best_f = std::numeric_limits<double>::infinity();

 private:
  const SplineObjective& objective_;
  bool first_ = true;
};

OptimizeResult minimiseNatively(const SplineObjective& objective, const LbfgsConfig& config,
                                const Deadline& deadline, LbfgsWorkspace* workspace) {
  const Stopwatch sw;
  OptimizeResult result;
  thread_local LbfgsWorkspace own;
  LbfgsSolver& solver = (workspace ? *workspace : own).solver;
  std::vector<double> x = objective.initialVariables();
  LbfgsOptions options;
  options.memory = config.memory;
  options.max_evaluations = config.max_iterations;
  options.ftol_rel = config.ftol_rel;
  options.xtol_rel = config.xtol_rel;
  NativeObjective f(objective);
  const LbfgsOutcome out = solver.minimise(f, x.data(), x.size(), options, deadline);
  result.initial_cost = f.initial;
  switch (out.stop) {
    case LbfgsStop::kFtol:
    case LbfgsStop::kXtol:
    case LbfgsStop::kGradient:
    case LbfgsStop::kRoundoff:
      result.status = OptimizeStatus::kConverged;
      break;
    case LbfgsStop::kMaxEvaluations:
      result.status = OptimizeStatus::kMaxIterations;
      break;
    case LbfgsStop::kDeadline:
      result.status = OptimizeStatus::kBudgetExceeded;
      break;
    case LbfgsStop::kNotFinite:
      result.status = OptimizeStatus::kFailed;
      break;
  }
  result.stop_reason = toString(out.stop);
  result.trajectory = objective.trajectory(x.data());
  // x is the point of the lowest value, whose terms the objective kept.
  result.final_cost = out.stop == LbfgsStop::kNotFinite ? f.initial : f.best;
  result.evaluations = out.evaluations;
  result.iterations = out.iterations;
  result.time_ms = sw.elapsedMs();
  return result;
}

OptimizeResult minimiseWithNlopt(const SplineObjective& objective, const LbfgsConfig& config,
                                 const Deadline& deadline) {
  const Stopwatch sw;
  OptimizeResult result;
  std::vector<double> x = objective.initialVariables();
  objective.evaluate(x.data(), nullptr, &result.initial_cost);

  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(x.size()));
  CallbackData data;
  data.objective = &objective;
  data.deadline = &deadline;
  data.best_x = x;
  opt.set_min_objective(&callback, &data);
  opt.set_ftol_rel(config.ftol_rel);
  opt.set_xtol_rel(config.xtol_rel);
  opt.set_maxeval(config.max_iterations);
  opt.set_vector_storage(static_cast<unsigned>(config.memory));
  if (deadline.hasEndTime()) opt.set_maxtime(std::max(1e-4, deadline.remainingMs() / 1000.0));

  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(x, f);
    switch (r) {
      case nlopt::FTOL_REACHED: result.status = OptimizeStatus::kConverged; result.stop_reason = "ftol_rel reached"; break;
      case nlopt::XTOL_REACHED: result.status = OptimizeStatus::kConverged; result.stop_reason = "xtol_rel reached"; break;
      case nlopt::SUCCESS: result.status = OptimizeStatus::kConverged; result.stop_reason = "success"; break;
      case nlopt::STOPVAL_REACHED: result.status = OptimizeStatus::kConverged; result.stop_reason = "stopval reached"; break;
      case nlopt::MAXEVAL_REACHED: result.status = OptimizeStatus::kMaxIterations; result.stop_reason = "maxeval reached"; break;
      case nlopt::MAXTIME_REACHED: result.status = OptimizeStatus::kBudgetExceeded; result.stop_reason = "time budget reached"; break;
      default: result.status = OptimizeStatus::kFailed; result.stop_reason = "nlopt result " + std::to_string(int(r)); break;
    }
  } catch (const nlopt::roundoff_limited&) {
    // L-BFGS cannot make progress at machine precision: converged for our purpose.
    result.status = OptimizeStatus::kConverged;
    result.stop_reason = "roundoff limited";
  } catch (const std::exception& e) {
    result.status = OptimizeStatus::kFailed;
    result.stop_reason = std::string("nlopt: ") + e.what();
  }
  if (data.deadline_stop) {
    result.status = OptimizeStatus::kBudgetExceeded;
    result.stop_reason = "deadline expired";
  }
  // NLopt returns its best point; keep ours if an exception left x elsewhere.
  if (!data.best_x.empty() && data.best_f < objective.evaluate(x.data(), nullptr)) x = data.best_x;
  result.trajectory = objective.trajectory(x.data());
  objective.evaluate(x.data(), nullptr, &result.final_cost);
  result.evaluations = data.evaluations;
  result.iterations = data.evaluations;  // NLopt does not expose L-BFGS steps separately
  result.time_ms = sw.elapsedMs();
  return result;
}
}  // namespace

OptimizeResult minimiseWithLbfgs(const SplineObjective& objective, const LbfgsConfig& config,
                                 const Deadline& deadline, LbfgsWorkspace* workspace) {
  return config.backend == LbfgsBackend::kNative
             ? minimiseNatively(objective, config, deadline, workspace)
             : minimiseWithNlopt(objective, config, deadline);
}

}  // namespace poiplan::optim
