#include "spline_objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace poiplan::optim {

ObstacleTerm distanceFieldTerm(const MapQueries& map, double d_opt) {
  return [&map, d_opt](std::size_t, const Vec3& q, Vec3* grad) {
    const DistanceResult r = map.distance(q);
    if (!r.valid || r.distance >= d_opt) return 0.0;
    const double e = r.distance - d_opt;
    *grad += 2.0 * e * r.gradient;
    return e * e;
  };
}

ObjectiveWeights scaled(ObjectiveWeights w, const OptimizeRequest& request) {
  w.lambda_o *= request.obstacle_weight_scale;
  w.lambda_b *= std::max(1.0, request.obstacle_weight_scale);
  w.lambda_f *= request.feasibility_weight_scale;
  if (std::isfinite(request.preferred_z) && request.height_weight > 0.0) {
    w.lambda_h = request.height_weight;
    w.preferred_z = request.preferred_z;
  }
  return w;
}

std::optional<OptimizeResult> withoutFreeControlPoints(const BSplineTrajectory& initial) {
  if (initial.controlPoints().size() >= 7) return std::nullopt;
  OptimizeResult r;
  r.trajectory = initial;
  r.status = OptimizeStatus::kConverged;
  r.stop_reason = "no free control point (trajectory too short)";
  return r;
}

Box3 widenedToBoundary(const Box3& workspace, const PointList& q) {
  Box3 box = workspace;
  const std::size_t n = q.size();
  for (std::size_t i = 0; i < n; ++i)
    if (i < 3 || i + 3 >= n) box.extend(q[i]);
  return box;
}

SplineObjective::SplineObjective(const BSplineTrajectory& initial, const ObjectiveWeights& weights,
                                 const Vehicle& vehicle, ObstacleTerm obstacle,
                                 const std::optional<Box3>& workspace)
    : fixed_(initial.controlPoints()),
      dt_(initial.knotInterval()),
      w_(weights),
      vehicle_(vehicle),
      obstacle_(std::move(obstacle)) {
  if (fixed_.size() < 7) {
    throw std::invalid_argument("the B-spline needs at least 7 control points to have a free one");
  }
  num_free_ = fixed_.size() - 6;
  if (workspace && !workspace->isEmpty()) bounds_ = widenedToBoundary(*workspace, fixed_);
  scratch_q_ = fixed_;
  scratch_g_.assign(fixed_.size(), Vec3::Zero());
}

std::vector<double> SplineObjective::initialVariables() const {
  std::vector<double> x(numVariables());
  for (std::size_t i = 0; i < num_free_; ++i)
    for (int k = 0; k < 3; ++k) x[3 * i + static_cast<std::size_t>(k)] = fixed_[3 + i][k];
  return x;
}

void SplineObjective::obstacleTerms(const double* x, std::vector<double>* phi,
                                    PointList* dphi) const {
  const PointList q = controlPoints(x);
  phi->assign(num_free_, 0.0);
  dphi->assign(num_free_, Vec3::Zero());
  if (!obstacle_) return;
  for (std::size_t k = 0; k < num_free_; ++k) (*phi)[k] = obstacle_(k + 3, q[k + 3], &(*dphi)[k]);
}

PointList SplineObjective::controlPoints(const double* x) const {
  PointList q = fixed_;
  for (std::size_t i = 0; i < num_free_; ++i) q[3 + i] = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  return q;
}

BSplineTrajectory SplineObjective::trajectory(const double* x) const {
  return BSplineTrajectory(controlPoints(x), dt_);
}

double SplineObjective::evaluate(const double* x, double* grad, CostTerms* terms) const {
  return evaluate(x, grad, terms, true);
}

double SplineObjective::evaluate(const double* x, double* grad, CostTerms* terms,
                                 bool with_feasibility) const {
  // The scratch control points and gradient, sized once by the constructor: an evaluation
  // allocates nothing (issue 23).
  PointList& q = scratch_q_;
  for (std::size_t i = 0; i < num_free_; ++i) q[3 + i] = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  const std::size_t n = q.size();
  PointList& g = scratch_g_;  // gradient w.r.t. every control point; fixed ones dropped
  std::fill(g.begin(), g.end(), Vec3::Zero());
  CostTerms c;

  // Smoothness: third differences.
  for (std::size_t i = 0; i + 3 < n; ++i) {
    const Vec3 j = q[i + 3] - 3.0 * q[i + 2] + 3.0 * q[i + 1] - q[i];
    c.smoothness += w_.lambda_s * j.squaredNorm();
    const Vec3 dj = 2.0 * w_.lambda_s * j;
    g[i] -= dj;
    g[i + 1] += 3.0 * dj;
    g[i + 2] -= 3.0 * dj;
    g[i + 3] += dj;
  }

  // Obstacles: at the free control points (the fixed ones cannot move).
  if (w_.lambda_o > 0.0 && obstacle_) {
    for (std::size_t i = 3; i + 3 < n; ++i) {
      Vec3 dphi = Vec3::Zero();
      const double phi = obstacle_(i, q[i], &dphi);
      c.obstacle += w_.lambda_o * phi;
      g[i] += w_.lambda_o * dphi;
    }
  }

  if (with_feasibility && w_.lambda_f > 0.0) {
    const double vmax2 = vehicle_.max_vel * vehicle_.max_vel;
    const double amax2 = vehicle_.max_acc * vehicle_.max_acc;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const Vec3 v = (q[i + 1] - q[i]) / dt_;
      const double excess = v.squaredNorm() - vmax2;
      if (excess <= 0.0) continue;
      c.feasibility += w_.lambda_f * excess * excess;
      // d/dq_{i+1} of excess^2 = 2 excess * 2 v / dt.
      const Vec3 dv = w_.lambda_f * 4.0 * excess * v / dt_;
      g[i + 1] += dv;
      g[i] -= dv;
    }
    const double dt2 = dt_ * dt_;
    for (std::size_t i = 0; i + 2 < n; ++i) {
      const Vec3 a = (q[i + 2] - 2.0 * q[i + 1] + q[i]) / dt2;
      const double excess = a.squaredNorm() - amax2;
      if (excess <= 0.0) continue;
      c.feasibility += w_.lambda_f * excess * excess;
      const Vec3 da = w_.lambda_f * 4.0 * excess * a / dt2;
      g[i + 2] += da;
      g[i + 1] -= 2.0 * da;
      g[i] += da;
    }
  }

  // Workspace: squared excursions of free control points outside the box.
  if (with_feasibility && bounds_ && w_.lambda_b > 0.0) {
    const Vec3& lo = bounds_->min();
    const Vec3& hi = bounds_->max();
    for (std::size_t i = 3; i + 3 < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        const double below = lo[k] - q[i][k], above = q[i][k] - hi[k];
        if (below > 0.0) {
          c.feasibility += w_.lambda_b * below * below;
          g[i][k] -= 2.0 * w_.lambda_b * below;
        } else if (above > 0.0) {
          c.feasibility += w_.lambda_b * above * above;
          g[i][k] += 2.0 * w_.lambda_b * above;
        }
      }
    }
  }

  // Altitude preference: free control points only, reported with the smoothness (a shaping
  // term, not a limit).
  if (w_.lambda_h > 0.0) {
    for (std::size_t i = 3; i + 3 < n; ++i) {
      const double dz = q[i].z() - w_.preferred_z;
      c.smoothness += w_.lambda_h * dz * dz;
      g[i].z() += 2.0 * w_.lambda_h * dz;
    }
  }

  if (grad) {
    for (std::size_t i = 0; i < num_free_; ++i)
      for (int k = 0; k < 3; ++k) grad[3 * i + static_cast<std::size_t>(k)] = g[3 + i][k];
  }
  if (terms) *terms = c;
  return c.total();
}

}  // namespace poiplan::optim
