#include "pontryagin_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "poiplan/search_common/polynomial.hpp"

namespace poiplan::hybrid_astar {

ConnectionEnergy ConnectionEnergy::between(const State& s0, const State& s1) {
  ConnectionEnergy e;
  for (int i = 0; i < 3; ++i) {
    const double dp = s1.p[i] - s0.p[i];
    const double v0 = s0.v[i], v1 = s1.v[i], a0 = s0.a[i], a1 = s1.a[i];
    e.c[0] += 720.0 * dp * dp;
    e.c[1] += -720.0 * dp * (v0 + v1);
    e.c[2] += 24.0 * (5.0 * dp * (a1 - a0) + 8.0 * v0 * v0 + 14.0 * v0 * v1 + 8.0 * v1 * v1);
    e.c[3] += 24.0 * (3.0 * a0 * v0 + 2.0 * a0 * v1 - 2.0 * a1 * v0 - 3.0 * a1 * v1);
    e.c[4] += 3.0 * (3.0 * a0 * a0 - 2.0 * a0 * a1 + 3.0 * a1 * a1);
  }
  return e;
}

double ConnectionEnergy::operator()(double T) const {
  const double x = 1.0 / T;
  return ((((c[0] * x + c[1]) * x + c[2]) * x + c[3]) * x + c[4]) * x;
}

std::array<double, 7> ConnectionEnergy::stationarity(double rho) const {
  return {-5.0 * c[0], -4.0 * c[1], -3.0 * c[2], -2.0 * c[3], -c[4], 0.0, rho};
}

std::pair<double, double> ConnectionEnergy::rootRange(double rho) const {
  const auto q = stationarity(rho);
  // Fujiwara: every root x of sum a_k x^k (degree n) has |x| <= 2 max_k |a_{n-k}/a_n|^(1/k),
  // with the constant term's ratio halved.
  double hi = 0.0;
  for (int k = 1; k <= 6; ++k) {
    double r = std::abs(q[static_cast<std::size_t>(6 - k)] / q[6]);
    if (k == 6) r *= 0.5;
    hi = std::max(hi, std::pow(r, 1.0 / k));
  }
  hi *= 2.0;
  // The same bound on the reversed polynomial bounds 1/x, when the constant term is non-zero.
  double lo = 0.0;
  if (q[0] != 0.0) {
    double inv = 0.0;
    for (int k = 1; k <= 6; ++k) {
      double r = std::abs(q[static_cast<std::size_t>(k)] / q[0]);
      if (k == 6) r *= 0.5;
      inv = std::max(inv, std::pow(r, 1.0 / k));
    }
    lo = inv > 0.0 ? 1.0 / (2.0 * inv) : hi;
  }
  if (!(lo > 0.0)) lo = 1e-6 * hi;
  return {lo, hi};
}

namespace {

double evalQ(const std::array<double, 7>& q, double T) {
  double v = q[6];
  for (int k = 5; k >= 0; --k) v = v * T + q[static_cast<std::size_t>(k)];
  return v;
}
double evalDq(const std::array<double, 7>& q, double T) {
  double v = 6.0 * q[6];
  for (int k = 5; k >= 1; --k) v = v * T + k * q[static_cast<std::size_t>(k)];
  return v;
}

// Root of q in [a, b] with q(a) < 0 < q(b): Newton kept inside a shrinking bracket.
double refine(const std::array<double, 7>& q, double a, double b) {
  double x = 0.5 * (a + b);
  for (int it = 0; it < 60; ++it) {
    const double f = evalQ(q, x);
    if (f < 0.0) a = x; else b = x;
    const double d = evalDq(q, x);
    double next = d != 0.0 ? x - f / d : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (std::abs(next - x) <= 1e-12 * x || b - a <= 1e-12 * x) return next;
    x = next;
  }
  return x;
}

bool coincide(const ConnectionEnergy& e) {
  double s = 0.0;
  for (double c : e.c) s = std::max(s, std::abs(c));
  return s < 1e-18;
}

}  // namespace

HeuristicValue pontryaginHeuristic(const State& from, const State& to, double rho) {
  const ConnectionEnergy e = ConnectionEnergy::between(from, to);
  if (coincide(e)) return {0.0, 0.0};
  const auto q = e.stationarity(rho);
  const auto [lo, hi] = e.rootRange(rho);
  constexpr int kMaxGrid = 48;
  const double ratio = std::max(1.12, std::pow(hi / lo, 1.0 / kMaxGrid));
  HeuristicValue best{std::numeric_limits<double>::infinity(), hi};
  double t_prev = lo, q_prev = evalQ(q, lo);
  for (double t = lo * ratio;; t *= ratio) {
    const bool last = t >= hi;
    if (last) t = hi;
    const double q_t = evalQ(q, t);
    if (q_prev < 0.0 && q_t >= 0.0) {
      const double T = q_t == 0.0 ? t : refine(q, t_prev, t);
      const double J = e(T) + rho * T;
      if (J < best.cost) best = {J, T};
    }
    if (last) break;
    t_prev = t;
    q_prev = q_t;
  }
  if (!std::isfinite(best.cost)) best = {e(hi) + rho * hi, hi};  // q >= 0 throughout: J rises
  return best;
}

HeuristicValue pontryaginHeuristicExact(const State& from, const State& to, double rho) {
  const ConnectionEnergy e = ConnectionEnergy::between(from, to);
  if (coincide(e)) return {0.0, 0.0};
  search::Polynomial q;
  q.degree = 6;
  const auto c = e.stationarity(rho);
  for (int k = 0; k <= 6; ++k) q.c[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k)];
  const auto [lo, hi] = e.rootRange(rho);
  HeuristicValue best{e(hi) + rho * hi, hi};
  for (double T : search::realRoots(q, 0.5 * lo, 2.0 * hi)) {
    if (!(T > 0.0)) continue;
    const double J = e(T) + rho * T;
    if (J < best.cost) best = {J, T};
  }
  return best;
}

HeuristicValue pontryaginHeuristicAfter(const State& from, const State& to, double rho,
                                        double t_min) {
  const HeuristicValue free = pontryaginHeuristic(from, to, rho);
  if (!(t_min > 0.0) || free.duration >= t_min) return free;
  const ConnectionEnergy e = ConnectionEnergy::between(from, to);
  HeuristicValue best{e(t_min) + rho * t_min, t_min};
  if (coincide(e)) return {rho * t_min, t_min};
  search::Polynomial q;
  q.degree = 6;
  const auto c = e.stationarity(rho);
  for (int k = 0; k <= 6; ++k) q.c[static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k)];
  const auto range = e.rootRange(rho);
  const double hi = 2.0 * range.second;
  if (hi > t_min) {
    for (double T : search::realRoots(q, t_min, hi)) {
      const double J = e(T) + rho * T;
      if (J < best.cost) best = {J, T};
    }
  }
  // Never below the unrestricted minimum (rounding near a root at t_min).
  if (best.cost < free.cost) best.cost = free.cost;
  return best;
}

HeuristicValue obstacleAwareHeuristic(const State& from, const State& to, double rho,
                                      double max_vel, double distance_lb) {
  if (std::isinf(distance_lb))
    return {std::numeric_limits<double>::infinity(), 0.0};
  return pontryaginHeuristicAfter(from, to, rho, std::max(0.0, distance_lb) / max_vel);
}

}  // namespace poiplan::hybrid_astar
