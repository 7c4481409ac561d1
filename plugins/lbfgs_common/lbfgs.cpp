#include "lbfgs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace poiplan::optim {

const char* toString(LbfgsStop stop) {
  switch (stop) {
    case LbfgsStop::kFtol:
      return "ftol_rel reached";
    case LbfgsStop::kXtol:
      return "xtol_rel reached";
    case LbfgsStop::kGradient:
      return "gradient tolerance reached";
    case LbfgsStop::kMaxEvaluations:
      return "maxeval reached";
    case LbfgsStop::kDeadline:
      return "deadline expired";
    case LbfgsStop::kRoundoff:
      return "roundoff limited";
    case LbfgsStop::kNotFinite:
      return "the objective is not finite at the start point";
  }
  return "?";
}

bool converged(LbfgsStop stop) {
  return stop == LbfgsStop::kFtol || stop == LbfgsStop::kXtol || stop == LbfgsStop::kGradient ||
         stop == LbfgsStop::kRoundoff;
}

namespace {
/// Steps in a row a tolerance must hold for (Luksan's MTESF and MTESX).
constexpr int kTolSteps = 2;

double dot(const double* a, const double* b, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}
/// NLopt's relative test (util/stop.c relstop, without an absolute tolerance).
bool relstop(double vold, double vnew, double reltol) {
  if (std::isinf(vold)) return false;
  return std::abs(vnew - vold) < reltol * (std::abs(vnew) + std::abs(vold)) * 0.5 ||
         (reltol > 0.0 && vnew == vold);
}
/// The minimiser of the cubic through (a, fa, ga) and (b, fb, gb) (N&W eq. 3.59), kept in
/// [lo + 0.1 w, hi - 0.1 w] of the interval between a and b; the midpoint when the cubic has
/// no minimiser there or the arithmetic fails.
double cubicStep(double a, double fa, double ga, double b, double fb, double gb) {
  const double lo = std::min(a, b), hi = std::max(a, b), w = hi - lo;
  const double mid = 0.5 * (lo + hi);
  if (!(w > 0.0)) return mid;
  const double d1 = ga + gb - 3.0 * (fa - fb) / (a - b);
  const double disc = d1 * d1 - ga * gb;
  if (!(disc >= 0.0) || !std::isfinite(disc)) return mid;
  const double d2 = (b > a ? 1.0 : -1.0) * std::sqrt(disc);
  const double den = gb - ga + 2.0 * d2;
  if (den == 0.0) return mid;
  const double t = b - (b - a) * (gb + d2 - d1) / den;
  if (!std::isfinite(t)) return mid;
  return std::clamp(t, lo + 0.1 * w, hi - 0.1 * w);
}
}  // namespace

void LbfgsSolver::reserve(std::size_t n, int memory) {
  const int m = std::max(1, memory);
  if (n != n_ || m != m_) {
    n_ = n;
    m_ = m;
    const std::size_t mn = static_cast<std::size_t>(m) * n;
    s_.assign(mn, 0.0);
    y_.assign(mn, 0.0);
    rho_.assign(static_cast<std::size_t>(m), 0.0);
    alpha_.assign(static_cast<std::size_t>(m), 0.0);
    for (auto* v : {&g_, &d_, &x_trial_, &g_trial_, &x_best_, &x_prev_, &g_prev_}) v->assign(n, 0.0);
  }
  stored_ = 0;
  newest_ = -1;
}

void LbfgsSolver::direction() {
  const std::size_t n = n_;
  double* d = d_.data();
  for (std::size_t i = 0; i < n; ++i) d[i] = -g_[i];
  if (stored_ == 0) return;
  // First loop, newest to oldest: q <- q - alpha_i y_i (q held in d, negated throughout).
  int k = newest_;
  for (int j = 0; j < stored_; ++j) {
    const double* s = &s_[static_cast<std::size_t>(k) * n];
    const double* y = &y_[static_cast<std::size_t>(k) * n];
    const double a = rho_[static_cast<std::size_t>(k)] * dot(s, d, n);
    alpha_[static_cast<std::size_t>(k)] = a;
    for (std::size_t i = 0; i < n; ++i) d[i] -= a * y[i];
    k = k == 0 ? m_ - 1 : k - 1;
  }
  // H0 = gamma I with gamma = s'y / y'y of the newest pair (N&W eq. 7.20).
  {
    const double* s = &s_[static_cast<std::size_t>(newest_) * n];
    const double* y = &y_[static_cast<std::size_t>(newest_) * n];
    const double gamma = dot(s, y, n) / dot(y, y, n);
    for (std::size_t i = 0; i < n; ++i) d[i] *= gamma;
  }
  // Second loop, oldest to newest: r <- r + s_i (alpha_i - beta).
  k = (newest_ - stored_ + 1 + m_) % m_;
  for (int j = 0; j < stored_; ++j) {
    const double* s = &s_[static_cast<std::size_t>(k) * n];
    const double* y = &y_[static_cast<std::size_t>(k) * n];
    const double beta = rho_[static_cast<std::size_t>(k)] * dot(y, d, n);
    const double c = alpha_[static_cast<std::size_t>(k)] - beta;
    for (std::size_t i = 0; i < n; ++i) d[i] += c * s[i];
    k = k + 1 == m_ ? 0 : k + 1;
  }
}

LbfgsOutcome LbfgsSolver::minimise(LbfgsFunction& f, double* x, std::size_t n,
                                   const LbfgsOptions& options, const Deadline& deadline) {
  reserve(n, options.memory);
  LbfgsOutcome out;
  double best = std::numeric_limits<double>::infinity();
  bool stopped = false;  // the deadline expired or the evaluations ran out: poll no more
  // One evaluation at xp into gp; false (and out.stop set) when no more may be made.
  const auto eval = [&](const double* xp, double* gp, double* fp) {
    if (stopped) return false;
    if (out.evaluations >= options.max_evaluations) {
      out.stop = LbfgsStop::kMaxEvaluations;
      stopped = true;
      return false;
    }
    if (out.evaluations > 0 && deadline.expired()) {
      out.stop = LbfgsStop::kDeadline;
      stopped = true;
      return false;
    }
    ++out.evaluations;
    double v = f.evaluate(xp, gp);
    if (!std::isfinite(v) || !std::isfinite(dot(gp, gp, n))) v = std::numeric_limits<double>::infinity();
    if (v < best) {
      best = v;
      std::copy(xp, xp + n, x_best_.begin());
    }
    *fp = v;
    return true;
  };
  const auto finish = [&] {
    if (std::isfinite(best)) std::copy(x_best_.begin(), x_best_.end(), x);
    out.f = best;
    return out;
  };

  double fx = 0.0;
  eval(x, g_.data(), &fx);
  out.f0 = fx;
  if (!std::isfinite(fx)) {
    out.stop = LbfgsStop::kNotFinite;
    out.f = fx;
    return out;
  }
  const auto gradientSmall = [&](const double* g, double fv) {
    double gmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) gmax = std::max(gmax, std::abs(g[i]));
    return gmax <= options.gtol * std::max(1.0, std::abs(fv));
  };
  if (gradientSmall(g_.data(), fx)) {
    out.stop = LbfgsStop::kGradient;
    return finish();
  }

  int ftol_steps = 0, xtol_steps = 0;  // consecutive steps that met each tolerance
  for (;;) {
    direction();
    double dg0 = dot(d_.data(), g_.data(), n);
    if (!(dg0 < 0.0)) {
      // Not a descent direction (curvature pairs gone stale): start the memory afresh.
      stored_ = 0;
      newest_ = -1;
      direction();
      dg0 = dot(d_.data(), g_.data(), n);
      if (!(dg0 < 0.0)) {
        out.stop = LbfgsStop::kGradient;
        return finish();
      }
    }
    // Steepest descent moves the first trial point by at most a unit in x; later steps start
    // at the quasi-Newton step.
    double a = stored_ == 0 ? std::min(1.0, 1.0 / std::sqrt(-dg0)) : 1.0;

    // Strong-Wolfe line search (N&W Algorithm 3.5, zoom of Algorithm 3.6). The bracket ends
    // lo/hi are step lengths with their values and slopes; x_prev_/g_prev_ hold the point of
    // `lo` when it is not the start, x_trial_/g_trial_ the last trial.
    const double f0 = fx;
    double a_lo = 0.0, f_lo = f0, dg_lo = dg0;
    double a_hi = 0.0, f_hi = 0.0, dg_hi = 0.0;
    double a_prev = 0.0, f_prev = f0, dg_prev = dg0;
    bool lo_is_start = true, zooming = false, accepted = false;
    double f_acc = 0.0;
    for (int ls = 0; ls < options.max_line_search; ++ls) {
      for (std::size_t i = 0; i < n; ++i) x_trial_[i] = x[i] + a * d_[i];
      double ft = 0.0;
      if (!eval(x_trial_.data(), g_trial_.data(), &ft)) return finish();
      const double dgt =
          std::isfinite(ft) ? dot(g_trial_.data(), d_.data(), n) : std::numeric_limits<double>::infinity();
      const bool armijo = ft <= f0 + options.c1 * a * dg0;
      if (!zooming) {
        if (!armijo || (ls > 0 && ft >= f_prev)) {
          zooming = true;  // the minimiser lies between the previous trial and this one
          a_hi = a, f_hi = ft, dg_hi = dgt;
          // a_lo, f_lo, dg_lo are already the previous trial's (or the start's)
        } else if (std::abs(dgt) <= -options.c2 * dg0) {
          accepted = true;
          f_acc = ft;
          break;
        } else if (dgt >= 0.0) {
          zooming = true;  // past the minimiser: bracket [this, previous]
          a_hi = a_prev, f_hi = f_prev, dg_hi = dg_prev;
          a_lo = a, f_lo = ft, dg_lo = dgt;
          std::swap(x_prev_, x_trial_);
          std::swap(g_prev_, g_trial_);
          lo_is_start = false;
        } else {
          // Still descending: the new lower end, and a longer step.
          a_prev = a, f_prev = ft, dg_prev = dgt;
          a_lo = a, f_lo = ft, dg_lo = dgt;
          std::swap(x_prev_, x_trial_);
          std::swap(g_prev_, g_trial_);
          lo_is_start = false;
          a = std::min(4.0 * a, 1e10);
          continue;
        }
      } else {
        if (!armijo || ft >= f_lo) {
          a_hi = a, f_hi = ft, dg_hi = dgt;
        } else {
          if (std::abs(dgt) <= -options.c2 * dg0) {
            accepted = true;
            f_acc = ft;
            break;
          }
          if (dgt * (a_hi - a_lo) >= 0.0) a_hi = a_lo, f_hi = f_lo, dg_hi = dg_lo;
          a_lo = a, f_lo = ft, dg_lo = dgt;
          std::swap(x_prev_, x_trial_);
          std::swap(g_prev_, g_trial_);
          lo_is_start = false;
        }
      }
      if (zooming) {
        // The bracket has shrunk to rounding: no step does better than lo.
        if (std::abs(a_hi - a_lo) <= 1e-12 * std::max(1.0, std::abs(a_lo))) break;
        a = std::isfinite(f_hi) && std::isfinite(dg_hi)
                ? cubicStep(a_lo, f_lo, dg_lo, a_hi, f_hi, dg_hi)
                : a_lo + 0.5 * (a_hi - a_lo);
      }
    }
    if (!accepted) {
      // No strong-Wolfe point within the evaluations: take the lower bracket end when it
      // decreased f (its curvature pair is kept only when s'y > 0), else give up.
      if (lo_is_start || !(f_lo < f0)) {
        out.stop = LbfgsStop::kRoundoff;
        return finish();
      }
      std::swap(x_prev_, x_trial_);
      std::swap(g_prev_, g_trial_);
      f_acc = f_lo;
    }

    // The step s = x_trial - x, y = g_trial - g; x and g move on.
    const int slot = newest_ + 1 == m_ ? 0 : newest_ + 1;
    double* s = &s_[static_cast<std::size_t>(slot) * n];
    double* y = &y_[static_cast<std::size_t>(slot) * n];
    bool xtol = true;
    for (std::size_t i = 0; i < n; ++i) {
      s[i] = x_trial_[i] - x[i];
      y[i] = g_trial_[i] - g_[i];
      if (!(std::abs(s[i]) < options.xtol_rel * std::abs(x_trial_[i]))) xtol = false;
      x[i] = x_trial_[i];
    }
    std::swap(g_, g_trial_);
    const double sy = dot(s, y, n), yy = dot(y, y, n);
    if (sy > 1e-16 * yy && yy > 0.0) {
      newest_ = slot;
      rho_[static_cast<std::size_t>(slot)] = 1.0 / sy;
      stored_ = std::min(stored_ + 1, m_);
    } else if (stored_ == m_) {
      --stored_;  // the slot held the oldest pair, now overwritten: it is forgotten
    }
    const double f_old = fx;
    fx = f_acc;
    ++out.iterations;
    // As Luksan's PLIS (NLopt's LD_LBFGS) does: a tolerance stops the solve only after it has
    // held for two steps in a row, not at one short step in a flat stretch.
    ftol_steps = relstop(f_old, fx, options.ftol_rel) ? ftol_steps + 1 : 0;
    xtol_steps = xtol ? xtol_steps + 1 : 0;
    if (ftol_steps >= kTolSteps) {
      out.stop = LbfgsStop::kFtol;
      return finish();
    }
    if (xtol_steps >= kTolSteps) {
      out.stop = LbfgsStop::kXtol;
      return finish();
    }
    if (gradientSmall(g_.data(), fx)) {
      out.stop = LbfgsStop::kGradient;
      return finish();
    }
  }
}

}  // namespace poiplan::optim
