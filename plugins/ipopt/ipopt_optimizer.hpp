// `ipopt`: the problem of Eq. (6)/(13) with the dynamic limits as true
// inequality constraints, |v_i|^2 <= v_max^2 and |a_i|^2 <= a_max^2 on the
// control points of the velocity and acceleration splines (which bound the
// curve by the convex hull property), solved by Ipopt's interior-point method
// with exact gradients, constraint Jacobians and an exact Hessian of the
// Lagrangian (Gauss-Newton for the obstacle term).
// `lambda_f` adds the same violation penalty as nlopt_lbfgs on top (0 turns it
// off); it is kept so that one `--set optimizer.params.lambda_f=...` means
// the same for every optimizer. The request's workspace box becomes true bounds
// on the free control points (x_L, x_U); the lambda_b penalty on top is then
// zero at every iterate (Ipopt keeps them inside, up to bound_relax_factor).
#pragma once

#include "optimizer_params.hpp"
#include "poiplan/optimizer.hpp"
#include "spline_objective.hpp"

namespace poiplan::optim {

struct IpoptConfig {
  ObjectiveWeights weights;
  int max_iterations = kDefaultMaxIterations;
  double tol = 1e-3;           ///< Ipopt's `tol` (scaled NLP error)
  double acceptable_tol = 1e-2;
};

/// Index sets of the constraints that involve at least one free control point.
struct ConstraintLayout {
  std::vector<std::size_t> velocity;      ///< i: constraint on (q_{i+1} - q_i) / dt
  std::vector<std::size_t> acceleration;  ///< i: constraint on (q_{i+2} - 2 q_{i+1} + q_i) / dt^2
  static ConstraintLayout of(std::size_t control_points);
  std::size_t size() const { return velocity.size() + acceleration.size(); }
};

/// Constraint values g (|v_i|^2 then |a_i|^2) at control points q.
std::vector<double> constraintValues(const PointList& q, double dt, const ConstraintLayout& layout);

/// Sparsity of dg/dx: (row, column) of every non-zero, x being the free points' coordinates.
void constraintJacobianStructure(const ConstraintLayout& layout, std::size_t control_points,
                                 std::vector<int>* rows, std::vector<int>* cols);
/// Values of dg/dx in the order of constraintJacobianStructure.
std::vector<double> constraintJacobianValues(const PointList& q, double dt,
                                             const ConstraintLayout& layout);

/// Lower-triangular sparsity of the Lagrangian's Hessian: full 3x3 blocks for
/// free control points at most 3 apart (the reach of the jerk term).
void hessianStructure(std::size_t control_points, std::vector<int>* rows, std::vector<int>* cols);

/// Values of sigma * Hess(F) + sum_j lambda_j Hess(g_j) in the order of
/// hessianStructure. Exact for the smoothness and feasibility terms and the
/// constraints; Gauss-Newton for the obstacle term (2 lambda_o grad d grad d^T,
/// recovered from phi and dphi as dphi dphi^T / (2 phi)), which drops the
/// distance field's own curvature and stays positive semi-definite.
std::vector<double> lagrangianHessian(const SplineObjective& objective, const double* x,
                                      double sigma, const double* lambda,
                                      const ConstraintLayout& layout, bool with_feasibility);

class IpoptOptimizer final : public Optimizer {
 public:
  IpoptOptimizer(const ParamSet& params, const PluginContext& context);
  static ParamSchema schema();
  OptimizeResult optimize(const MapQueries& map, const BSplineTrajectory& initial,
                          const OptimizeRequest& request) override;
  double clearanceTarget() const override { return config_.weights.d_opt; }
  /// The same on any obstacle term (used by tests with analytic obstacles).
  /// `workspace` becomes the variables' bounds (x_L, x_U), widened to contain
  /// the fixed boundary control points.
  OptimizeResult optimizeWith(const BSplineTrajectory& initial, const ObjectiveWeights& weights,
                              ObstacleTerm obstacle, const Deadline& deadline,
                              const std::optional<Box3>& workspace = std::nullopt);

 private:
  IpoptConfig config_;
  Vehicle vehicle_;
};

}  // namespace poiplan::optim
