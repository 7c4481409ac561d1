// The Pontryagin heuristic of the improved hybrid A* (paper Eq. 9-12).
//
// Per axis, the jerk that moves a triple integrator from (p0, v0, a0) to
// (p1, v1, a1) in time T with the least energy integral of j^2 is the
// quadratic of Eq. (9) with the coefficients of Eq. (10); its energy, Eq. (11)
// written out, is a rational function of T:
//   E_x(T) = c0/T^5 + c1/T^4 + c2/T^3 + c3/T^2 + c4/T,
//   c0 = 720 dp^2,  c1 = -720 dp (v0 + v1),
//   c2 = 24 (5 dp (a1 - a0) + 8 v0^2 + 14 v0 v1 + 8 v1^2),
//   c3 = 24 (3 a0 v0 + 2 a0 v1 - 2 a1 v0 - 3 a1 v1),
//   c4 = 3 (3 a0^2 - 2 a0 a1 + 3 a1^2),     dp = p1 - p0.
// The total over the axes (Eq. 12) plus the time term rho T is the cost of
// the best connection of duration T; the heuristic is its minimum over T > 0.
// dJ/dT = 0 multiplied by T^6 is the sextic
//   q(T) = rho T^6 - C4 T^4 - 2 C3 T^3 - 3 C2 T^2 - 4 C1 T - 5 C0   (C = sums over axes),
// whose positive roots lie in [T_lo, T_hi] given by Fujiwara's bound on q and
// on its reversed polynomial. q is scanned on a geometric grid over that
// range; every sign change from - to + brackets a local minimum of J and is
// refined by safeguarded Newton; the smallest J wins.
#pragma once

#include <array>

#include "poiplan/types.hpp"

namespace poiplan::hybrid_astar {

/// The energy of the optimal connection as a function of its duration, summed over axes.
struct ConnectionEnergy {
  std::array<double, 5> c{};  ///< E(T) = c[0]/T^5 + c[1]/T^4 + c[2]/T^3 + c[3]/T^2 + c[4]/T
  static ConnectionEnergy between(const State& from, const State& to);
  double operator()(double T) const;
  /// Stationarity polynomial of E(T) + rho T, times T^6 (coefficients ascending).
  std::array<double, 7> stationarity(double rho) const;
  /// Range [lo, hi] holding every positive root of the stationarity polynomial.
  std::pair<double, double> rootRange(double rho) const;
};

/// The minimum over T of E(T) + rho T and the T reaching it.
struct HeuristicValue {
  double cost = 0.0;      ///< energy + rho T at the optimum
  double duration = 0.0;  ///< [s] the optimal T (0 when the states coincide)
};

/// Fast: grid bracketing + Newton (see above). rho > 0.
HeuristicValue pontryaginHeuristic(const State& from, const State& to, double rho);
/// Reference: every positive root of the sextic by the generic root finder (slower).
HeuristicValue pontryaginHeuristicExact(const State& from, const State& to, double rho);

/// The minimum of E(T) + rho T over T >= t_min only (every stationary point beyond t_min by
/// the generic root finder, and t_min itself). Any motion between the states that lasts at
/// least t_min costs at least this much, since E(T) is the least energy of any motion of
/// duration T. Equals pontryaginHeuristic when its optimum is at or beyond t_min.
HeuristicValue pontryaginHeuristicAfter(const State& from, const State& to, double rho,
                                        double t_min);

/// The obstacle-aware heuristic of hybrid A*: a path from `from` to `to` is at least
/// `distance_lb` long (the coarse field's lower bound), so it lasts at least
/// distance_lb / max_vel; the heuristic is the Pontryagin cost restricted to those durations,
/// at least max(Pontryagin, rho distance_lb / max_vel). Infinite distance: infinite cost.
HeuristicValue obstacleAwareHeuristic(const State& from, const State& to, double rho,
                                      double max_vel, double distance_lb);

}  // namespace poiplan::hybrid_astar
