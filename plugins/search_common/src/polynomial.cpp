#include "poiplan/search_common/polynomial.hpp"

#include <algorithm>
#include <cmath>

namespace poiplan::search {

Polynomial Polynomial::derivative() const {
  Polynomial d;
  d.degree = std::max(0, degree - 1);
  for (int k = 1; k <= degree; ++k)
    d.c[static_cast<std::size_t>(k - 1)] = static_cast<double>(k) * c[static_cast<std::size_t>(k)];
  if (degree == 0) d.c[0] = 0.0;
  return d;
}

void Polynomial::trim() {
  double scale = 0.0;
  for (int k = 0; k <= degree; ++k) scale = std::max(scale, std::abs(c[static_cast<std::size_t>(k)]));
  while (degree > 0 && std::abs(c[static_cast<std::size_t>(degree)]) <= 1e-14 * scale) --degree;
}

namespace {

// One root in [a, b] where p(a) and p(b) have opposite signs and p is monotone.
double bracketedRoot(const Polynomial& p, const Polynomial& dp, double a, double b, double fa) {
  double lo = a, hi = b;
  const bool rising = fa < 0.0;
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    const double f = p(x);
    if (f == 0.0) return x;
    if ((f < 0.0) == rising) lo = x; else hi = x;
    const double d = dp(x);
    double next = d != 0.0 ? x - f / d : 0.5 * (lo + hi);
    // Newton only while it stays inside the bracket; bisection otherwise.
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-15 * std::max(1.0, std::abs(x)) || hi - lo <= 1e-15 * std::max(1.0, std::abs(x)))
      return next;
    x = next;
  }
  return x;
}

RootList rootsImpl(Polynomial p, double lo, double hi) {
  RootList out;
  p.trim();
  if (p.degree == 0 || !(hi >= lo)) return out;
  if (p.degree == 1) {
    const double r = -p.c[0] / p.c[1];
    if (r >= lo && r <= hi) out.push(r);
    return out;
  }
  if (p.degree == 2) {
    // Closed form, in the cancellation-free arrangement.
    const double a = p.c[2], b = p.c[1], c = p.c[0];
    const double disc = b * b - 4.0 * a * c;
    if (disc < 0.0) return out;
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    double r1 = q / a, r2 = q != 0.0 ? c / q : r1;
    if (r1 > r2) std::swap(r1, r2);
    if (r1 >= lo && r1 <= hi) out.push(r1);
    if (r2 >= lo && r2 <= hi && r2 != r1) out.push(r2);
    return out;
  }
  const Polynomial dp = p.derivative();
  const RootList crit = rootsImpl(dp, lo, hi);
  // Knots: lo, the critical points, hi.
  std::array<double, kMaxPolyDegree + 2> knots{};
  int n = 0;
  knots[static_cast<std::size_t>(n++)] = lo;
  for (double r : crit)
    if (r > lo && r < hi) knots[static_cast<std::size_t>(n++)] = r;
  knots[static_cast<std::size_t>(n++)] = hi;

  double scale = 0.0;
  for (int k = 0; k <= p.degree; ++k) scale = std::max(scale, std::abs(p.c[static_cast<std::size_t>(k)]));
  const double zero_tol = 1e-12 * scale;
  auto pushUnique = [&out](double r) {
    if (out.count == 0 || std::abs(out.values[static_cast<std::size_t>(out.count - 1)] - r) >
                              1e-12 * std::max(1.0, std::abs(r)))
      out.push(r);
  };
  double fa = p(knots[0]);
  for (int i = 0; i + 1 < n; ++i) {
    const double a = knots[static_cast<std::size_t>(i)];
    const double b = knots[static_cast<std::size_t>(i + 1)];
    const double fb = p(b);
    if (std::abs(fa) <= zero_tol) {
      pushUnique(a);
    } else if ((fa < 0.0) != (fb < 0.0) && std::abs(fb) > zero_tol) {
      pushUnique(bracketedRoot(p, dp, a, b, fa));
    }
    fa = fb;
  }
  if (std::abs(fa) <= zero_tol) pushUnique(knots[static_cast<std::size_t>(n - 1)]);
  return out;
}

}  // namespace

RootList realRoots(const Polynomial& p, double lo, double hi) { return rootsImpl(p, lo, hi); }

}  // namespace poiplan::search
