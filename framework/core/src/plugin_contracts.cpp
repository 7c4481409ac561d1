#include "poiplan/plugin_contracts.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>

#include "poiplan/params.hpp"

namespace poiplan::contracts {
namespace {

// Numbers in messages: six significant digits ("0.7", "1.00012", "-4.3"), not the ten of the
// configuration's own format, which printed a measured 5004.621079 ms.
std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}
std::string fmt(const Vec3& v) { return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]"; }
/// A duration to a tenth of a millisecond ("5004.6", "2000").
std::string fmtMs(double ms) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << ms;
  std::string s = os.str();
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}

bool finite(const TrajectorySample& s) {
  return s.p.allFinite() && s.v.allFinite() && s.a.allFinite();
}

/// "" when `got` is within `tol` of `want`, else what differs.
std::string compare(const char* what, const Vec3& got, const Vec3& want, double tol,
                    const char* unit) {
  const double d = (got - want).norm();
  if (d <= tol) return "";
  return std::string(what) + " " + fmt(got) + ", " + fmt(d) + " " + unit + " from the requested " +
         fmt(want) + " (allowed " + fmt(tol) + " " + unit + ")";
}

}  // namespace

std::string checkDistance(const DistanceResult& r, const Vec3& p) {
  if (!r.valid) return "";
  // The message is formatted only for a breach: the planner checks every answer it uses, and
  // formatting p each time cost more than the map's queries (issue 23).
  const auto at = [&p] { return "distance(" + fmt(p) + ") "; };
  if (!std::isfinite(r.distance)) return at() + "is valid but not finite";
  if (!r.gradient.allFinite()) return at() + "is valid with a gradient that is not finite";
  const double g = r.gradient.norm();
  const bool exact =
      r.source == DistanceSource::kLongTerm || r.source == DistanceSource::kShortTerm;
  if (exact && std::abs(g - 1.0) > kUnitGradientTol)
    return at() + "is valid (source " + toString(r.source) + ") with a gradient of length " +
           fmt(g) + "; an exact distance has a unit gradient (allowed " + fmt(kUnitGradientTol) + ")";
  if (r.source == DistanceSource::kField && g > kFieldGradientMax)
    return at() + "has a gradient of length " + fmt(g) +
           "; a distance field's gradient is at most sqrt(3) long";
  return "";
}

std::string checkClosestObstacle(const std::optional<Vec3>& obstacle, const Vec3& p, double radius,
                                 double slack, const Box3& bounds) {
  if (!obstacle) return "";
  const auto at = [&p] { return "the closest obstacle to " + fmt(p) + " "; };  // for a breach only
  if (!obstacle->allFinite()) return at() + "is not finite";
  const Box3 grown(bounds.min() - Vec3::Constant(slack), bounds.max() + Vec3::Constant(slack));
  if (!grown.contains(*obstacle))
    return at() + "is " + fmt(*obstacle) + ", outside the map's bounds " + fmt(bounds.min()) +
           " to " + fmt(bounds.max());
  const double d = (*obstacle - p).norm();
  if (std::isfinite(radius) && d > radius + slack)
    return at() + "is " + fmt(*obstacle) + ", " + fmt(d) + " m away, beyond the radius " +
           fmt(radius) + " m it was asked within";
  return "";
}

std::string checkSearchResult(const SearchResult& result, const State& start, const State& goal) {
  const PolyTrajectory& t = result.trajectory;
  if (!std::isfinite(t.duration())) return "the trajectory's duration is not finite";
  if (t.empty()) return "success with an empty trajectory";
  for (double time = 0.0;; time = std::min(time + 0.05, t.duration())) {
    if (!finite(t.sample(time)))
      return "the trajectory is not finite at t = " + fmt(time) + " s";
    if (time >= t.duration()) break;
  }
  const TrajectorySample a = t.sample(0.0), b = t.sample(t.duration());
  for (const std::string& broken :
       {compare("it starts at", a.p, start.p, kEndPositionTol, "m"),
        compare("its start velocity", a.v, start.v, kEndVelocityTol, "m/s"),
        compare("its start acceleration", a.a, start.a, kEndAccelerationTol, "m/s^2"),
        compare("it ends at", b.p, goal.p, kEndPositionTol, "m"),
        compare("its end velocity", b.v, goal.v, kEndVelocityTol, "m/s"),
        compare("its end acceleration", b.a, goal.a, kEndAccelerationTol, "m/s^2")})
    if (!broken.empty()) return broken;
  return "";
}

std::string checkOptimizeResult(const OptimizeResult& result, const BSplineTrajectory& input) {
  const PointList& q = result.trajectory.controlPoints();
  const PointList& q0 = input.controlPoints();
  if (q.size() < 6)
    return "it returned " + std::to_string(q.size()) + " control points (at least 6 needed)";
  const double dt = result.trajectory.knotInterval();
  if (!(std::isfinite(dt) && dt > 0.0)) return "its knot interval " + fmt(dt) + " s is not > 0";
  for (std::size_t i = 0; i < q.size(); ++i)
    if (!q[i].allFinite()) return "control point " + std::to_string(i) + " is not finite";
  // The fixed control points keep the boundary velocity and acceleration only on the same knots.
  const double dt0 = input.knotInterval();
  if (std::abs(dt - dt0) > kKnotIntervalRelTol * dt0)
    return "it changed the knot interval from " + fmt(dt0) + " s to " + fmt(dt) +
           " s (the fixed control points keep the boundary states only on the input's knots)";
  if (q0.size() >= 6) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t head = k, tail = q.size() - 1 - k, tail0 = q0.size() - 1 - k;
      if ((q[head] - q0[head]).norm() > kFixedControlPointTol)
        return "it moved fixed control point " + std::to_string(head) + " from " + fmt(q0[head]) +
               " to " + fmt(q[head]) + " (the first and last three fix the boundary states)";
      if ((q[tail] - q0[tail0]).norm() > kFixedControlPointTol)
        return "it moved fixed control point " + std::to_string(tail) + " from " +
               fmt(q0[tail0]) + " to " + fmt(q[tail]) +
               " (the first and last three fix the boundary states)";
    }
  }
  return "";
}

std::string checkPunctuality(double elapsed_ms, double budget_ms) {
  if (!std::isfinite(budget_ms)) return "";
  const double allowed = budget_ms + std::max(kLateGraceMs, budget_ms);
  if (elapsed_ms <= allowed) return "";
  return "it took " + fmtMs(elapsed_ms) + " ms with " + fmtMs(budget_ms) +
         " ms left on its deadline (allowed " + fmtMs(allowed) + " ms)";
}

namespace {
thread_local char current_call[256] = {0};
}  // namespace

PluginCallScope::PluginCallScope(const std::string& what) {
  std::memcpy(previous_, current_call, sizeof previous_);
  const std::size_t n = std::min(what.size(), sizeof current_call - 1);
  std::memcpy(current_call, what.data(), n);
  current_call[n] = '\0';
}

PluginCallScope::~PluginCallScope() { std::memcpy(current_call, previous_, sizeof previous_); }

const char* currentPluginCall() { return current_call; }

}  // namespace poiplan::contracts
