// Exact velocity and acceleration extrema of polynomial segments, and the
// shortest duration at which a minimum-jerk connection respects the limits.
#pragma once

#include <optional>

#include "poiplan/trajectory.hpp"
#include "poiplan/types.hpp"

namespace poiplan::search {

/// Velocity and acceleration bounds (Euclidean norms), from PluginContext::vehicle.
struct DynamicLimits {
  double max_vel = 3.0;  ///< [m/s]
  double max_acc = 2.0;  ///< [m/s^2]
  static DynamicLimits of(const Vehicle& v) { return {v.max_vel, v.max_acc}; }
};

/// max |v(t)| over [0, duration]: the ends and every root of v.a (exact up to root precision).
double maxSpeed(const PolySegment& segment);
/// max |a(t)| over [0, duration]: the ends and every root of a.j.
double maxAcceleration(const PolySegment& segment);
/// max |v| (derivative 1) or |a| (2) over samples + 1 instants evenly spaced in time, ends
/// included: a lower bound of maxSpeed() / maxAcceleration() without root finding, to reject a
/// segment cheaply (a value above a limit means the exact maximum is above it too).
double sampledMaxNorm(const PolySegment& segment, int derivative, int samples);
/// Both limits hold on the whole segment (a relative slack of 1e-9 absorbs rounding).
bool withinLimits(const PolySegment& segment, const DynamicLimits& limits);

/// The shortest duration T >= t_min (to about 1 %) at which minimumJerk(s0, s1, T) keeps the
/// limits, scanning T upward geometrically up to t_min * max_factor, then bisecting the step
/// where it became feasible. Nothing when no scanned duration is feasible.
std::optional<double> feasibleMinimumJerkDuration(const State& s0, const State& s1,
                                                  const DynamicLimits& limits, double t_min,
                                                  double max_factor = 1000.0);

/// A lower bound on the duration of any feasible motion between the two states:
/// |dp| / v_max and |dv| / a_max.
double durationLowerBound(const State& s0, const State& s1, const DynamicLimits& limits);

}  // namespace poiplan::search
