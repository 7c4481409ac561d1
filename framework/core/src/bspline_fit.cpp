#include "poiplan/bspline_fit.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace poiplan {

void boundaryControlPoints(const State& s, double dt, Vec3* q0, Vec3* q1, Vec3* q2) {
  // From p = (q0 + 4 q1 + q2) / 6, v = (q2 - q0) / (2 dt), a = (q0 - 2 q1 + q2) / dt^2.
  *q1 = s.p - s.a * dt * dt / 6.0;
  *q0 = *q1 + 0.5 * s.a * dt * dt - s.v * dt;
  *q2 = *q1 + 0.5 * s.a * dt * dt + s.v * dt;
}

BSplineTrajectory fitBSpline(const Trajectory& trajectory, double max_knot_interval) {
  const double T = trajectory.duration();
  if (!(T > 0.0)) throw std::invalid_argument("fitBSpline: the trajectory is empty");
  if (!(max_knot_interval > 0.0)) throw std::invalid_argument("fitBSpline: knot interval <= 0");
  const int segments = std::max(4, static_cast<int>(std::ceil(T / max_knot_interval - 1e-9)));
  const double dt = T / segments;
  const int n = segments + 3;  // control points
  PointList q(static_cast<std::size_t>(n), Vec3::Zero());

  const State s0 = trajectory.sample(0.0).state();
  const State s1 = trajectory.sample(T).state();
  boundaryControlPoints(s0, dt, &q[0], &q[1], &q[2]);
  // At the end the curve runs backwards in time: mirror the velocity.
  Vec3 e0, e1, e2;
  boundaryControlPoints(State{s1.p, -s1.v, s1.a}, dt, &e0, &e1, &e2);
  q[n - 1] = e0;
  q[n - 2] = e1;
  q[n - 3] = e2;

  const int first_free = 3, free = n - 6;
  if (free > 0) {
    // Normal equations of the interior points; each sample touches four consecutive points.
    Eigen::MatrixXd AtA = Eigen::MatrixXd::Zero(free, free);
    Eigen::MatrixXd Atb = Eigen::MatrixXd::Zero(free, 3);
    const int per_interval = 4;
    for (int seg = 0; seg < segments; ++seg) {
      for (int k = 0; k < per_interval; ++k) {
        const double u = (k + 0.5) / per_interval;
        const double basis[4] = {(1 - u) * (1 - u) * (1 - u) / 6.0,
                                 (3 * u * u * u - 6 * u * u + 4) / 6.0,
                                 (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6.0, u * u * u / 6.0};
        Vec3 target = trajectory.sample((seg + u) * dt).p;
        for (int j = 0; j < 4; ++j) {
          const int idx = seg + j;
          if (idx < first_free || idx >= first_free + free) target -= basis[j] * q[idx];
        }
        for (int j = 0; j < 4; ++j) {
          const int a = seg + j - first_free;
          if (a < 0 || a >= free) continue;
          Atb.row(a) += basis[j] * target.transpose();
          for (int l = 0; l < 4; ++l) {
            const int b = seg + l - first_free;
            if (b >= 0 && b < free) AtA(a, b) += basis[j] * basis[l];
          }
        }
      }
    }
    const Eigen::MatrixXd x = AtA.ldlt().solve(Atb);
    for (int i = 0; i < free; ++i) q[first_free + i] = x.row(i).transpose();
  }
  return BSplineTrajectory(std::move(q), dt);
}

}  // namespace poiplan
