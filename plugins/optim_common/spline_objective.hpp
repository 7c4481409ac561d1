// The discretised objective of Eq. (13) on the control points q_0..q_n of a
// uniform cubic B-spline with knot interval dt:
//
//   F = lambda_s * sum_i |q_{i+3} - 3 q_{i+2} + 3 q_{i+1} - q_i|^2         (smoothness)
//     + lambda_o * sum_i phi(d(q_i)),  phi(d) = (d - d_opt)^2 if d < d_opt  (obstacles)
//     + lambda_f * sum_i [ max(0, |v_i|^2 - v_max^2)^2 + max(0, |a_i|^2 - a_max^2)^2 ]
//     + lambda_b * sum_i sum_k [ max(0, lo_k - q_ik)^2 + max(0, q_ik - hi_k)^2 ]  (workspace)
//     + lambda_h * sum_i (q_iz - z_pref)^2                                  (altitude, optional)
//
// with v_i = (q_{i+1} - q_i) / dt and a_i = (q_{i+2} - 2 q_{i+1} + q_i) / dt^2,
// the control points of the velocity and acceleration splines (by the convex
// hull property, limits on them bound the curve). The jerk term uses control
// point differences without the 1/dt^3 factor, so its scale does not depend on
// the knot interval (as in Fast-Planner and EGO-Planner); the feasibility terms
// are in physical units. Only violations are penalised (equations.md).
//
// The workspace term (not in the paper, whose scenes have a ground) keeps the
// free control points in the box [lo, hi] of OptimizeRequest::workspace, widened
// to contain the fixed ones; by the convex hull property the curve stays in it.
// It belongs to the feasibility family (violations only, squared) and is
// reported with it in CostTerms::feasibility.
//
// The first and last three control points fix the boundary states and are not
// variables: x holds q_3..q_{n-3} stacked as (x, y, z) triples.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "poiplan/map.hpp"
#include "poiplan/optimizer.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan::optim {

struct ObjectiveWeights {
  double lambda_s = 2.0;
  double lambda_o = 1.0;
  double lambda_f = 0.01;
  /// Workspace bound [1/m^2]; stiff, so that an excursion stays at millimetres.
  double lambda_b = 1000.0;
  double d_opt = 1.0;
  /// The request's altitude preference (OptimizeRequest::preferred_z, height_weight).
  double lambda_h = 0.0;
  double preferred_z = 0.0;
};

/// The obstacle term of one control point: cost phi and its gradient in q.
/// Returns 0 (and leaves grad untouched) where nothing is known.
using ObstacleTerm = std::function<double(std::size_t index, const Vec3& q, Vec3* grad)>;

/// phi(d(q)) from a map's fused distance field (heuristic map, ESDF, point map).
ObstacleTerm distanceFieldTerm(const MapQueries& map, double d_opt);

/// Thread safety: evaluate() writes scratch buffers of the object; one evaluation at a time
/// per object (each optimisation builds its own).
class SplineObjective {
 public:
  /// `workspace`: the box the free control points must stay in (nothing: no
  /// bound); it is widened to contain the fixed boundary control points.
  SplineObjective(const BSplineTrajectory& initial, const ObjectiveWeights& weights,
                  const Vehicle& vehicle, ObstacleTerm obstacle,
                  const std::optional<Box3>& workspace = std::nullopt);

  std::size_t numVariables() const { return 3 * num_free_; }
  std::size_t numControlPoints() const { return fixed_.size(); }
  std::size_t firstFree() const { return 3; }
  std::vector<double> initialVariables() const;

  /// F(x) and, when grad is not null, dF/dx (numVariables() entries).
  double evaluate(const double* x, double* grad, CostTerms* terms = nullptr) const;
  /// Variant used by Ipopt: `with_feasibility` false leaves the limits to constraints.
  double evaluate(const double* x, double* grad, CostTerms* terms, bool with_feasibility) const;

  /// The box the free control points are kept in (the request's workspace
  /// widened to hold the fixed control points), if any.
  const std::optional<Box3>& bounds() const { return bounds_; }

  /// The unweighted obstacle term at each free control point: phi_k and dphi_k/dq.
  void obstacleTerms(const double* x, std::vector<double>* phi, PointList* dphi) const;

  /// The full control point list for variables x.
  PointList controlPoints(const double* x) const;
  BSplineTrajectory trajectory(const double* x) const;
  double knotInterval() const { return dt_; }
  const ObjectiveWeights& weights() const { return w_; }
  const Vehicle& vehicle() const { return vehicle_; }

 private:
  PointList fixed_;  // all control points; the free ones are overwritten from x
  std::size_t num_free_;
  double dt_;
  ObjectiveWeights w_;
  Vehicle vehicle_;
  ObstacleTerm obstacle_;
  std::optional<Box3> bounds_;
  /// evaluate()'s control points (the fixed ones in place) and gradient, kept between calls.
  mutable PointList scratch_q_, scratch_g_;
};

/// The box that keeps a problem feasible: `workspace` grown to contain the first
/// and last three control points of `q` (fixed, possibly outside near an edge).
Box3 widenedToBoundary(const Box3& workspace, const PointList& q);

/// Scales the obstacle and feasibility weights of `w` as `request` asks; the
/// workspace weight grows with the obstacle weight, which it has to resist.
ObjectiveWeights scaled(ObjectiveWeights w, const OptimizeRequest& request);

/// Every optimizer's prologue: a trajectory of fewer than 7 control points has none free (the
/// first and last three fix the boundary states), so it is returned as it is, converged;
/// nothing for one that has free points.
std::optional<OptimizeResult> withoutFreeControlPoints(const BSplineTrajectory& initial);

}  // namespace poiplan::optim
