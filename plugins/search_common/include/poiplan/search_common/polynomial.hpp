// Real roots of low-degree polynomials on an interval, without allocation.
//
// Used for the exact maximum speed and acceleration of a polynomial segment
// (roots of v.a and a.j) and for the stationarity condition of the hybrid A*
// heuristic (a sextic in the duration T).
#pragma once

#include <array>
#include <cstddef>

namespace poiplan::search {

/// Highest degree the root finder accepts.
inline constexpr int kMaxPolyDegree = 10;

/// Coefficients c[0] + c[1] t + ... + c[degree] t^degree.
struct Polynomial {
  std::array<double, kMaxPolyDegree + 1> c{};
  int degree = 0;

  double operator()(double t) const {
    double v = c[static_cast<std::size_t>(degree)];
    for (int k = degree - 1; k >= 0; --k) v = v * t + c[static_cast<std::size_t>(k)];
    return v;
  }
  Polynomial derivative() const;
  /// Drops leading coefficients that are negligible against the largest one.
  void trim();
};

/// Up to kMaxPolyDegree roots, ascending.
struct RootList {
  std::array<double, kMaxPolyDegree> values{};
  int count = 0;
  void push(double r) {
    if (count < kMaxPolyDegree) values[static_cast<std::size_t>(count++)] = r;
  }
  const double* begin() const { return values.data(); }
  const double* end() const { return values.data() + count; }
};

/// Every real root of `p` in [lo, hi], ascending (a double root counts once).
///
/// Method: the roots of p' split [lo, hi] into pieces where p is monotone
/// (recursively, down to degree 1); each piece holds at most one root, found
/// by safeguarded Newton inside its sign-change bracket. No root is missed
/// except where p only touches zero without changing sign (then the touching
/// point is still found as a root of p', and reported when |p| is negligible there).
RootList realRoots(const Polynomial& p, double lo, double hi);

}  // namespace poiplan::search
