// Time-parameterised trajectories.
//
// Two concrete kinds: PolyTrajectory, a chain of polynomial segments (what the
// searchers return: constant-jerk primitives, minimum-jerk connections,
// trapezoidal velocity profiles), and BSplineTrajectory, a uniform cubic
// B-spline (what the optimizers work on; DESIGN.md "The three interfaces").
// Both sample position, velocity, acceleration and jerk at any time.
// Thread safety: const methods may be called concurrently.
#pragma once

#include <array>
#include <vector>

#include "poiplan/types.hpp"

namespace poiplan {

/// One sample of a trajectory at time t (seconds from its start).
struct TrajectorySample {
  double t = 0.0;
  Vec3 p{Vec3::Zero()};
  Vec3 v{Vec3::Zero()};
  Vec3 a{Vec3::Zero()};
  Vec3 j{Vec3::Zero()};
  State state() const { return State{p, v, a}; }
};

/// A trajectory over [0, duration()]. Times outside are clamped to the ends.
class Trajectory {
 public:
  virtual ~Trajectory();
  virtual double duration() const = 0;
  virtual TrajectorySample sample(double t) const = 0;
  bool empty() const { return !(duration() > 0.0); }
  /// Samples at t = 0, dt, 2 dt, ... and always at duration() itself.
  std::vector<TrajectorySample> sampleEvery(double dt) const;
  /// Positions spaced about `ds` apart in arc length (dense time sampling underneath).
  PointList samplePositionsByArcLength(double ds) const;
  /// Length of the polyline through the positions at n + 1 equally spaced times, n the
  /// smallest count whose step is at most `max_dt` [s] (at least 1): the same sum as over
  /// sample(t).p, read faster for the two kinds the planner fits and optimises.
  double chordLength(double max_dt) const;
};

/// A polynomial segment: p(t) = sum_k coeffs[k] t^k for t in [0, duration], degree <= 5.
struct PolySegment {
  std::array<Vec3, 6> coeffs{{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                              Vec3::Zero(), Vec3::Zero()}};
  double duration = 0.0;

  /// Constant jerk `j` for `duration` starting at `s0` (Eq. 7 of the paper).
  static PolySegment constantJerk(const State& s0, const Vec3& j, double duration);
  /// Quintic with the given boundary states: the minimum-jerk connection (Mueller et al. 2015).
  static PolySegment minimumJerk(const State& s0, const State& s1, double duration);
  TrajectorySample sample(double t) const;
};

/// Piecewise-polynomial trajectory: segments played one after another.
class PolyTrajectory final : public Trajectory {
 public:
  PolyTrajectory() = default;
  explicit PolyTrajectory(std::vector<PolySegment> segments);
  void append(const PolySegment& segment);
  const std::vector<PolySegment>& segments() const { return segments_; }
  double duration() const override { return duration_; }
  TrajectorySample sample(double t) const override;

 private:
  std::vector<PolySegment> segments_;
  std::vector<double> start_times_;
  double duration_ = 0.0;
};

/// Uniform cubic B-spline with control points q_0..q_n and knot interval dt.
///
/// The curve is defined on [0, (n - 2) dt]. Velocity, acceleration and jerk
/// are B-splines of degree 2, 1, 0 whose control points are scaled differences
/// of q, so the smoothness and feasibility terms of Eq. (13) are expressed on
/// control points directly.
class BSplineTrajectory final : public Trajectory {
 public:
  BSplineTrajectory() = default;
  /// @throw std::invalid_argument with fewer than 4 control points or dt <= 0.
  BSplineTrajectory(PointList control_points, double dt);

  const PointList& controlPoints() const { return q_; }
  PointList& mutableControlPoints() { return q_; }
  double knotInterval() const { return dt_; }
  double duration() const override;
  TrajectorySample sample(double t) const override;

  /// Control points of the derivative splines: (q_{i+1} - q_i) / dt and so on.
  PointList velocityControlPoints() const;
  PointList accelerationControlPoints() const;
  PointList jerkControlPoints() const;

  /// Boundary states the spline takes at t = 0 and t = duration().
  State startState() const;
  State endState() const;

 private:
  PointList q_;
  double dt_ = 0.0;
};

}  // namespace poiplan
