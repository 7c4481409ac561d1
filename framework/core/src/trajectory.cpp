#include "poiplan/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace poiplan {

namespace {
/// p(t) of a polynomial segment: the expression PolySegment::sample() uses, so that a
/// position-only caller gets the same bits.
inline Vec3 polyPosition(const std::array<Vec3, 6>& c, double t) {
  return ((((c[5] * t + c[4]) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0];
}

/// p(u) of a uniform cubic B-spline segment: the expression BSplineTrajectory::sample() uses.
inline Vec3 bsplinePosition(const Vec3& q0, const Vec3& q1, const Vec3& q2, const Vec3& q3,
                            double u) {
  const double u2 = u * u, u3 = u2 * u;
  return ((1 - u) * (1 - u) * (1 - u) * q0 + (3 * u3 - 6 * u2 + 4) * q1 +
          (-3 * u3 + 3 * u2 + 3 * u + 1) * q2 + u3 * q3) / 6.0;
}

/// Positions of a piecewise polynomial at non-decreasing times, equal bit for bit to
/// PolyTrajectory::sample(t).p, without its binary search (a cursor follows t) and without
/// velocity, acceleration and jerk.
class PolyPositions {
 public:
  explicit PolyPositions(const PolyTrajectory& trajectory)
      : segments_(trajectory.segments()), duration_(trajectory.duration()) {
    // The start times as PolyTrajectory::append() sums them.
    starts_.reserve(segments_.size());
    double start = 0.0;
    for (const PolySegment& s : segments_) {
      starts_.push_back(start);
      start += std::max(0.0, s.duration);
    }
  }
  Vec3 operator()(double t) {
    t = std::clamp(t, 0.0, duration_);
    // The last segment starting at or before t (upper_bound - 1 in sample()).
    while (i_ + 1 < segments_.size() && starts_[i_ + 1] <= t) ++i_;
    std::size_t i = i_;
    while (i > 0 && segments_[i].duration <= 0.0) --i;
    return polyPosition(segments_[i].coeffs, std::min(t - starts_[i], segments_[i].duration));
  }

 private:
  const std::vector<PolySegment>& segments_;
  double duration_;
  std::vector<double> starts_;
  std::size_t i_ = 0;
};

/// Positions of a uniform cubic B-spline, equal bit for bit to BSplineTrajectory::sample(t).p.
class BSplinePositions {
 public:
  explicit BSplinePositions(const BSplineTrajectory& trajectory)
      : q_(trajectory.controlPoints()),
        dt_(trajectory.knotInterval()),
        duration_(trajectory.duration()) {}
  Vec3 operator()(double t) const {
    t = std::clamp(t, 0.0, duration_);
    const std::size_t segments = q_.size() - 3;
    const std::size_t i = std::min(static_cast<std::size_t>(t / dt_), segments - 1);
    const double u = t / dt_ - static_cast<double>(i);
    return bsplinePosition(q_[i], q_[i + 1], q_[i + 2], q_[i + 3], u);
  }

 private:
  const PointList& q_;
  double dt_, duration_;
};

/// The arc-length sampling of samplePositionsByArcLength() with the dense positions from
/// `position` (non-decreasing times).
template <class Position>
PointList arcLengthSamples(const Trajectory& trajectory, double ds, Position&& position) {
  PointList out;
  const double T = trajectory.duration();
  // Time steps that cover at most ds / 8 of path at the trajectory's top speed (from 65 coarse
  // samples), and at most T / 64; each crossing of the next multiple of ds is placed by linear
  // interpolation inside the step (its chord error is below a millimetre for any curve a
  // vehicle flies). A fixed 2 ms step cost a fifth of a replan (docs/performance.md).
  double top_speed = 0.0;
  for (int k = 0; k <= 64; ++k)
    top_speed = std::max(top_speed, trajectory.sample(T * k / 64.0).v.norm());
  double dt = T / 64.0;
  if (top_speed > 0.0) dt = std::min(dt, ds / (8.0 * top_speed));
  Vec3 last = position(0.0);
  out.push_back(last);
  double since_last_point = 0.0;
  for (double t = dt; t < T + dt; t += dt) {
    const Vec3 p = position(std::min(t, T));
    double step = (p - last).norm();
    Vec3 from = last;
    while (since_last_point + step >= ds && step > 0.0) {
      const double f = (ds - since_last_point) / step;
      from = from + f * (p - from);
      out.push_back(from);
      step = (p - from).norm();
      since_last_point = 0.0;
    }
    since_last_point += step;
    last = p;
  }
  if ((out.back() - last).norm() > 1e-6) out.push_back(last);
  return out;
}
}  // namespace

std::vector<TrajectorySample> Trajectory::sampleEvery(double dt) const {
  std::vector<TrajectorySample> out;
  const double T = duration();
  if (!(dt > 0.0) || !(T >= 0.0)) return out;
  const auto n = static_cast<std::size_t>(std::floor(T / dt + 1e-9));
  out.reserve(n + 2);
  for (std::size_t i = 0; i <= n; ++i) out.push_back(sample(static_cast<double>(i) * dt));
  if (T - static_cast<double>(n) * dt > 1e-9) out.push_back(sample(T));
  return out;
}

PointList Trajectory::samplePositionsByArcLength(double ds) const {
  if (!(ds > 0.0) || !(duration() > 0.0)) return {};
  // The two kinds the planner samples (the search's and the optimiser's trajectories) read
  // their positions directly: the same points, a quarter of the arithmetic (issue 23).
  if (const auto* poly = dynamic_cast<const PolyTrajectory*>(this))
    return arcLengthSamples(*this, ds, PolyPositions(*poly));
  if (const auto* spline = dynamic_cast<const BSplineTrajectory*>(this))
    return arcLengthSamples(*this, ds, BSplinePositions(*spline));
  return arcLengthSamples(*this, ds, [this](double t) { return sample(t).p; });
}

namespace {
template <class Position>
double chordSum(double T, int n, Position&& position) {
  double l = 0.0;
  Vec3 prev = position(0.0);
  for (int k = 1; k <= n; ++k) {
    const Vec3 q = position(T * k / n);
    l += (q - prev).norm();
    prev = q;
  }
  return l;
}
}  // namespace

double Trajectory::chordLength(double max_dt) const {
  const double T = duration();
  const int n = std::max(1, static_cast<int>(std::ceil(T / max_dt)));
  if (const auto* poly = dynamic_cast<const PolyTrajectory*>(this))
    return chordSum(T, n, PolyPositions(*poly));
  if (const auto* spline = dynamic_cast<const BSplineTrajectory*>(this))
    return chordSum(T, n, BSplinePositions(*spline));
  return chordSum(T, n, [this](double t) { return sample(t).p; });
}

PolySegment PolySegment::constantJerk(const State& s0, const Vec3& j, double duration) {
  PolySegment s;
  s.coeffs[0] = s0.p;
  s.coeffs[1] = s0.v;
  s.coeffs[2] = 0.5 * s0.a;
  s.coeffs[3] = j / 6.0;
  s.duration = duration;
  return s;
}

PolySegment PolySegment::minimumJerk(const State& s0, const State& s1, double T) {
  // p(t) = c0 + c1 t + c2 t^2 + c3 t^3 + c4 t^4 + c5 t^5 with p, v, a fixed at both ends.
  PolySegment s;
  s.duration = T;
  s.coeffs[0] = s0.p;
  s.coeffs[1] = s0.v;
  s.coeffs[2] = 0.5 * s0.a;
  if (!(T > 0.0)) return s;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  // Residuals of the end state left after the first three terms.
  const Vec3 dp = s1.p - (s0.p + s0.v * T + 0.5 * s0.a * T2);
  const Vec3 dv = s1.v - (s0.v + s0.a * T);
  const Vec3 da = s1.a - s0.a;
  s.coeffs[3] = (10.0 * dp - 4.0 * dv * T + 0.5 * da * T2) / T3;
  s.coeffs[4] = (-15.0 * dp + 7.0 * dv * T - da * T2) / T4;
  s.coeffs[5] = (6.0 * dp - 3.0 * dv * T + 0.5 * da * T2) / T5;
  return s;
}

TrajectorySample PolySegment::sample(double t) const {
  TrajectorySample out;
  out.t = t;
  const auto& c = coeffs;
  // Horner for each derivative.
  out.p = polyPosition(c, t);
  out.v = (((5.0 * c[5] * t + 4.0 * c[4]) * t + 3.0 * c[3]) * t + 2.0 * c[2]) * t + c[1];
  out.a = ((20.0 * c[5] * t + 12.0 * c[4]) * t + 6.0 * c[3]) * t + 2.0 * c[2];
  out.j = (60.0 * c[5] * t + 24.0 * c[4]) * t + 6.0 * c[3];
  return out;
}

PolyTrajectory::PolyTrajectory(std::vector<PolySegment> segments) {
  for (const auto& s : segments) append(s);
}

void PolyTrajectory::append(const PolySegment& segment) {
  start_times_.push_back(duration_);
  segments_.push_back(segment);
  duration_ += std::max(0.0, segment.duration);
}

TrajectorySample PolyTrajectory::sample(double t) const {
  if (segments_.empty()) return TrajectorySample{};
  t = std::clamp(t, 0.0, duration_);
  auto it = std::upper_bound(start_times_.begin(), start_times_.end(), t);
  std::size_t i = static_cast<std::size_t>(std::distance(start_times_.begin(), it));
  i = i == 0 ? 0 : i - 1;
  // Skip zero-length segments at the very end.
  while (i > 0 && segments_[i].duration <= 0.0) --i;
  TrajectorySample s = segments_[i].sample(std::min(t - start_times_[i], segments_[i].duration));
  s.t = t;
  return s;
}

BSplineTrajectory::BSplineTrajectory(PointList control_points, double dt)
    : q_(std::move(control_points)), dt_(dt) {
  if (q_.size() < 4) throw std::invalid_argument("a cubic B-spline needs at least 4 control points");
  if (!(dt_ > 0.0)) throw std::invalid_argument("a B-spline needs a positive knot interval");
}

double BSplineTrajectory::duration() const {
  return q_.size() < 4 ? 0.0 : static_cast<double>(q_.size() - 3) * dt_;
}

TrajectorySample BSplineTrajectory::sample(double t) const {
  TrajectorySample out;
  out.t = t;
  if (q_.size() < 4) return out;
  const double T = duration();
  t = std::clamp(t, 0.0, T);
  const std::size_t segments = q_.size() - 3;
  std::size_t i = std::min(static_cast<std::size_t>(t / dt_), segments - 1);
  const double u = t / dt_ - static_cast<double>(i);
  const Vec3& q0 = q_[i];
  const Vec3& q1 = q_[i + 1];
  const Vec3& q2 = q_[i + 2];
  const Vec3& q3 = q_[i + 3];
  const double u2 = u * u;
  // Uniform cubic B-spline basis (matrix form), and its derivatives in u.
  out.p = bsplinePosition(q0, q1, q2, q3, u);
  out.v = (-(1 - u) * (1 - u) * q0 + (3 * u2 - 4 * u) * q1 + (-3 * u2 + 2 * u + 1) * q2 + u2 * q3) /
          (2.0 * dt_);
  out.a = ((1 - u) * q0 + (3 * u - 2) * q1 + (1 - 3 * u) * q2 + u * q3) / (dt_ * dt_);
  out.j = (-q0 + 3 * q1 - 3 * q2 + q3) / (dt_ * dt_ * dt_);
  return out;
}

namespace {
PointList differences(const PointList& q, double dt) {
  PointList d;
  if (q.size() < 2) return d;
  d.reserve(q.size() - 1);
  for (std::size_t i = 0; i + 1 < q.size(); ++i) d.push_back((q[i + 1] - q[i]) / dt);
  return d;
}
}  // namespace

PointList BSplineTrajectory::velocityControlPoints() const { return differences(q_, dt_); }
PointList BSplineTrajectory::accelerationControlPoints() const {
  return differences(velocityControlPoints(), dt_);
}
PointList BSplineTrajectory::jerkControlPoints() const {
  return differences(accelerationControlPoints(), dt_);
}

State BSplineTrajectory::startState() const { return sample(0.0).state(); }
State BSplineTrajectory::endState() const { return sample(duration()).state(); }

}  // namespace poiplan
