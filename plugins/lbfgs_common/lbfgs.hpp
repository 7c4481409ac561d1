// A limited-memory BFGS minimiser of our own (Nocedal & Wright, Numerical Optimization, 2nd
// ed.: the two-loop recursion of Algorithm 7.4 and the strong-Wolfe line search of Algorithms
// 3.5 and 3.6 with cubic interpolation). It replaces NLopt's Luksan L-BFGS on the planner's
// hot path: the history lives in storage allocated once per size (a ring of `memory` pairs),
// and a solve allocates nothing once the solver has seen a problem of that size.
//
// The stopping rules are those of Luksan's PLIS, which NLopt's LD_LBFGS runs: the relative
// change of f (NLopt's relstop: |f_k - f_{k-1}| < ftol_rel * (|f_k| + |f_{k-1}|) / 2) or of
// every x_i (|x_k,i - x_{k-1},i| < xtol_rel * |x_k,i|, NLopt's stop_dx), each only once it has
// held for two steps in a row (PLIS's MTESF = MTESX = 2); `max_evaluations` function
// evaluations; and a gradient test, |g|_inf <= gtol * max(1, |f|) (PLIS: |g|_inf <= 1e-8).
// The deadline is polled before every evaluation but the first, and no more once it has expired.
//
// Thread safety: one solve at a time per LbfgsSolver.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "poiplan/deadline.hpp"

namespace poiplan::optim {

/// What the native solver minimises: f(x) and, into g (n entries), its gradient.
class LbfgsFunction {
 public:
  virtual ~LbfgsFunction() = default;
  virtual double evaluate(const double* x, double* g) = 0;
};

struct LbfgsOptions {
  int memory = 8;                ///< pairs (s, y) kept
  int max_evaluations = 200;     ///< function evaluations, line searches included (NLopt's maxeval)
  double ftol_rel = 1e-5;
  double xtol_rel = 1e-6;
  double gtol = 1e-8;            ///< |g|_inf <= gtol * max(1, |f|): a stationary point
  double c1 = 1e-4;              ///< sufficient decrease (Armijo)
  double c2 = 0.9;               ///< curvature: |phi'(a)| <= c2 |phi'(0)| (strong Wolfe)
  int max_line_search = 20;      ///< evaluations per line search
};

enum class LbfgsStop {
  kFtol,           ///< ftol_rel reached
  kXtol,           ///< xtol_rel reached
  kGradient,       ///< the gradient test passed
  kMaxEvaluations,
  kDeadline,       ///< the deadline expired
  kRoundoff,       ///< the line search found no decrease: progress stops at machine precision
  kNotFinite,      ///< f or its gradient is not finite at the start point
};
const char* toString(LbfgsStop stop);
/// Whether the stop counts as converged (ftol, xtol, gradient, roundoff).
bool converged(LbfgsStop stop);

struct LbfgsOutcome {
  LbfgsStop stop = LbfgsStop::kNotFinite;
  double f = 0.0;       ///< at the returned x: the lowest value evaluated
  double f0 = 0.0;      ///< at the start point
  int iterations = 0;   ///< accepted steps
  int evaluations = 0;  ///< calls of LbfgsFunction::evaluate
};

class LbfgsSolver {
 public:
  /// Minimises `f` from x (n entries), leaving in x the point of the lowest value evaluated
  /// (a caller that wants more of that point than f keeps it from its own evaluate()).
  LbfgsOutcome minimise(LbfgsFunction& f, double* x, std::size_t n, const LbfgsOptions& options,
                        const Deadline& deadline);

 private:
  /// Sizes the storage (kept when the size and memory are unchanged) and forgets the pairs.
  void reserve(std::size_t n, int memory);
  /// d = -H g by the two-loop recursion over the `stored_` newest pairs.
  void direction();

  std::size_t n_ = 0;
  int m_ = 0;
  int stored_ = 0, newest_ = -1;  ///< pairs held; ring index of the newest
  std::vector<double> s_, y_, rho_, alpha_;  ///< m_ x n_ rings and their scalars
  std::vector<double> g_, d_, x_trial_, g_trial_, x_best_, x_prev_, g_prev_;
};

}  // namespace poiplan::optim
