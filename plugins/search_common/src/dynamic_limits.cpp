#include "poiplan/search_common/dynamic_limits.hpp"

#include <algorithm>
#include <cmath>

#include "poiplan/search_common/polynomial.hpp"

namespace poiplan::search {
namespace {

// Coefficients (per axis) of the k-th derivative of the segment polynomial.
std::array<Vec3, 6> derivativeCoeffs(const PolySegment& s, int k) {
  std::array<Vec3, 6> d{};
  for (auto& v : d) v.setZero();
  for (int i = k; i < 6; ++i) {
    double f = 1.0;
    for (int m = 0; m < k; ++m) f *= static_cast<double>(i - m);
    d[static_cast<std::size_t>(i - k)] = f * s.coeffs[static_cast<std::size_t>(i)];
  }
  return d;
}

Polynomial dot(const std::array<Vec3, 6>& a, const std::array<Vec3, 6>& b) {
  Polynomial p;
  p.degree = kMaxPolyDegree;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6 && i + j <= kMaxPolyDegree; ++j)
      p.c[static_cast<std::size_t>(i + j)] +=
          a[static_cast<std::size_t>(i)].dot(b[static_cast<std::size_t>(j)]);
  p.trim();
  return p;
}

Vec3 evalVec(const std::array<Vec3, 6>& c, double t) {
  Vec3 v = c[5];
  for (int k = 4; k >= 0; --k) v = v * t + c[static_cast<std::size_t>(k)];
  return v;
}

// max |v(t)| of a segment of degree <= 3 in position (a constant-jerk primitive): v is
// quadratic and v.a a cubic, written out directly instead of through the general products.
double maxSpeedCubic(const PolySegment& s) {
  const Vec3 f0 = s.coeffs[1], f1 = 2.0 * s.coeffs[2], f2 = 3.0 * s.coeffs[3];  // v
  const Vec3 g0 = f1, g1 = 6.0 * s.coeffs[3];                                      // a = v'
  const double T = std::max(0.0, s.duration);
  auto speedSq = [&](double t) { return (f0 + t * (f1 + t * f2)).squaredNorm(); };
  double best = std::max(speedSq(0.0), speedSq(T));
  Polynomial fg;
  fg.degree = 3;
  fg.c[0] = f0.dot(g0);
  fg.c[1] = f0.dot(g1) + f1.dot(g0);
  fg.c[2] = f1.dot(g1) + f2.dot(g0);
  fg.c[3] = f2.dot(g1);
  fg.trim();
  for (double r : realRoots(fg, 0.0, T)) best = std::max(best, speedSq(r));
  return std::sqrt(best);
}

// max |f(t)| where f' = g: the ends and the roots of f.g.
double maxNorm(const PolySegment& s, int k) {
  if (k == 1 && s.coeffs[4].isZero() && s.coeffs[5].isZero()) return maxSpeedCubic(s);
  const auto f = derivativeCoeffs(s, k);
  const auto g = derivativeCoeffs(s, k + 1);
  const double T = std::max(0.0, s.duration);
  double best = std::max(evalVec(f, 0.0).squaredNorm(), evalVec(f, T).squaredNorm());
  const Polynomial fg = dot(f, g);
  for (double r : realRoots(fg, 0.0, T)) best = std::max(best, evalVec(f, r).squaredNorm());
  return std::sqrt(best);
}

}  // namespace

double maxSpeed(const PolySegment& segment) { return maxNorm(segment, 1); }
double maxAcceleration(const PolySegment& segment) { return maxNorm(segment, 2); }

double sampledMaxNorm(const PolySegment& segment, int derivative, int samples) {
  const double T = std::max(0.0, segment.duration);
  const int n = std::max(1, samples);
  double best = 0.0;
  for (int i = 0; i <= n; ++i) {
    const TrajectorySample x = segment.sample(T * static_cast<double>(i) / n);
    best = std::max(best, (derivative == 1 ? x.v : x.a).squaredNorm());
  }
  return std::sqrt(best);
}

bool withinLimits(const PolySegment& segment, const DynamicLimits& limits) {
  constexpr double kSlack = 1.0 + 1e-9;
  return maxAcceleration(segment) <= limits.max_acc * kSlack &&
         maxSpeed(segment) <= limits.max_vel * kSlack;
}

double durationLowerBound(const State& s0, const State& s1, const DynamicLimits& limits) {
  return std::max((s1.p - s0.p).norm() / limits.max_vel, (s1.v - s0.v).norm() / limits.max_acc);
}

std::optional<double> feasibleMinimumJerkDuration(const State& s0, const State& s1,
                                                  const DynamicLimits& limits, double t_min,
                                                  double max_factor) {
  constexpr double kStep = 1.1;
  t_min = std::max(t_min, 1e-3);
  auto ok = [&](double T) { return withinLimits(PolySegment::minimumJerk(s0, s1, T), limits); };
  double prev = 0.0;
  for (double T = t_min; T <= t_min * max_factor; T *= kStep) {
    if (ok(T)) {
      if (prev <= 0.0) return T;
      // Feasibility switched on inside (prev, T]: bisect to about 1 % of T.
      double lo = prev, hi = T;
      while (hi - lo > 0.01 * hi) {
        const double mid = 0.5 * (lo + hi);
        (ok(mid) ? hi : lo) = mid;
      }
      return hi;
    }
    prev = T;
  }
  return std::nullopt;
}

}  // namespace poiplan::search
