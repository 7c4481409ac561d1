#include "poiplan/search_common/time_parameterization.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "poiplan/error.hpp"

namespace poiplan::search {
namespace {

constexpr double kMinSegmentDuration = 0.01;  // [s] keeps a zero-length edge a valid segment

bool isRest(const State& s) { return s.v.isZero(0.0) && s.a.isZero(0.0); }

State restAt(const Vec3& p) { return State{p, Vec3::Zero(), Vec3::Zero()}; }

struct Edge {
  PolySegment segment;
  bool ok = false;
  std::string why;
};

Edge makeEdge(const State& s0, const State& s1, const DynamicLimits& limits,
              const ClearanceChecker& checker, bool trusted = false) {
  Edge e;
  double T = 0.0;
  if (isRest(s0) && isRest(s1)) {
    T = std::max(kMinSegmentDuration, restToRestDuration((s1.p - s0.p).norm(), limits));
  } else {
    const auto t = feasibleMinimumJerkDuration(
        s0, s1, limits, std::max(kMinSegmentDuration, durationLowerBound(s0, s1, limits)));
    if (!t) {
      e.why = "no duration keeps the dynamic limits";
      return e;
    }
    T = *t;
  }
  e.segment = PolySegment::minimumJerk(s0, s1, T);
  // Rest-to-rest edges are straight, so their peak speed is known in closed form.
  const bool straight = isRest(s0) && isRest(s1);
  if (straight && trusted) {
    e.ok = true;
    return e;
  }
  // A straight edge is checked as a line, with the same samples the shortcut used.
  const bool clear = straight ? checker.isSegmentFree(s0.p, s1.p)
                              : checker.isSegmentFree(e.segment, maxSpeed(e.segment));
  if (!clear) {
    e.why = "segment not clear";
    return e;
  }
  e.ok = true;
  return e;
}

}  // namespace

double restToRestDuration(double length, const DynamicLimits& limits) {
  constexpr double kPeakVelocity = 15.0 / 8.0;          // max s'(tau) of 10t^3 - 15t^4 + 6t^5
  const double kPeakAcceleration = 10.0 / std::sqrt(3.0);  // max s''(tau)
  const double T = std::max(kPeakVelocity * length / limits.max_vel,
                            std::sqrt(kPeakAcceleration * length / limits.max_acc));
  return T * (1.0 + 1e-9);
}

PointList shortcutPath(const PointList& path, const ClearanceChecker& checker,
                       std::vector<bool>* kept_input_edge) {
  if (kept_input_edge) kept_input_edge->clear();
  if (path.size() <= 2) {
    if (kept_input_edge && path.size() == 2) kept_input_edge->push_back(true);
    return path;
  }
  PointList out{path.front()};
  const std::size_t last = path.size() - 1;
  std::size_t i = 0;
  while (i < last) {
    // Galloping then bisection over the index of the farthest visible vertex: visibility is
    // not monotone in the index, but every accepted shortcut is checked, so this only risks
    // keeping a vertex that a full scan would drop.
    std::size_t best = i + 1;
    std::size_t step = 2;
    std::size_t fail = last + 1;
    while (i + step <= last) {
      if (checker.isSegmentFree(path[i], path[i + step])) {
        best = i + step;
        step *= 2;
      } else {
        fail = i + step;
        break;
      }
    }
    if (fail > last && best < last) {
      if (checker.isSegmentFree(path[i], path[last])) best = last; else fail = last;
    }
    std::size_t lo = best, hi = std::min(fail, last + 1);
    while (hi - lo > 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (checker.isSegmentFree(path[i], path[mid])) lo = mid; else hi = mid;
    }
    // An input edge kept because nothing longer checked clear.
    if (kept_input_edge) kept_input_edge->push_back(lo == i + 1);
    out.push_back(path[lo]);
    i = lo;
  }
  return out;
}

std::optional<PolyTrajectory> parameterizePath(const PointList& path, const State& start,
                                               const State& goal, const DynamicLimits& limits,
                                               const ClearanceChecker& checker,
                                               const TimeParameterizationConfig& config,
                                               std::string* why,
                                               const std::vector<bool>* trusted_edges) {
  auto fail = [&](const std::string& reason) -> std::optional<PolyTrajectory> {
    if (why) *why = reason;
    return std::nullopt;
  };
  // Vertices without repeats; the ends are exactly the start and goal positions.
  // trusted[i]: edge q[i] -> q[i + 1] lies on a certified input edge.
  PointList q{start.p};
  std::vector<bool> trusted;
  auto inputTrusted = [&](std::size_t edge) {
    return trusted_edges && edge < trusted_edges->size() && (*trusted_edges)[edge];
  };
  bool pending = true;  // every input edge merged into the current output edge is trusted
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    pending = pending && inputTrusted(i - 1);
    if ((path[i] - q.back()).norm() > 1e-9) {
      q.push_back(path[i]);
      trusted.push_back(pending);
      pending = true;
    }
  }
  pending = pending && inputTrusted(path.size() >= 2 ? path.size() - 2 : 0);
  if (q.size() > 1 && (goal.p - q.back()).norm() <= 1e-9) {
    q.pop_back();
    pending = pending && trusted.back();
    trusted.pop_back();
  }
  q.push_back(goal.p);
  trusted.push_back(pending && path.size() >= 2);

  // rest[i]: interior vertex i is passed at rest (else at the corner velocity).
  std::vector<bool> rest(q.size(), config.corner_speed_ratio <= 0.0);
  auto vertexState = [&](std::size_t i) -> State {
    if (i == 0) return start;
    if (i + 1 == q.size()) return goal;
    if (rest[i]) return restAt(q[i]);
    const Vec3 in = q[i] - q[i - 1], out = q[i + 1] - q[i];
    const Vec3 u_in = in.normalized(), u_out = out.normalized();
    const Vec3 w = u_in + u_out;
    if (w.norm() < 1e-6) return restAt(q[i]);
    const double turn_factor = 0.5 * (1.0 + u_in.dot(u_out));
    const double speed =
        std::min(config.corner_speed_ratio * limits.max_vel * turn_factor,
                 std::sqrt(limits.max_acc * std::min(in.norm(), out.norm())));
    return State{q[i], speed * w.normalized(), Vec3::Zero()};
  };

  // Each round either succeeds, sets a vertex to rest, inserts a rest point, or gives up,
  // so it ends after at most a few rounds per vertex.
  for (std::size_t round = 0; round < 4 * q.size() + 8; ++round) {
    std::vector<Edge> edges;
    edges.reserve(q.size() - 1);
    std::size_t failed = q.size();
    for (std::size_t i = 0; i + 1 < q.size(); ++i) {
      edges.push_back(makeEdge(vertexState(i), vertexState(i + 1), limits, checker, trusted[i]));
      if (!edges.back().ok) {
        failed = i;
        break;
      }
    }
    if (failed == q.size()) {
      PolyTrajectory traj;
      for (const auto& e : edges) traj.append(e.segment);
      return traj;
    }
    const std::size_t i = failed;
    bool changed = false;
    if (i > 0 && !rest[i]) rest[i] = changed = true;
    if (i + 2 < q.size() && !rest[i + 1]) rest[i + 1] = changed = true;
    if (changed) continue;
    // Both interior ends at rest already. A moving start or goal may still leave or reach the
    // path through an extra rest point on the edge, closer to that end.
    const bool moving_start = i == 0 && !isRest(start);
    const bool moving_goal = i + 2 == q.size() && !isRest(goal);
    if (!moving_start && !moving_goal)
      return fail("edge " + std::to_string(i) + " of the path: " + edges.back().why);
    bool inserted = false;
    for (double f : {0.5, 0.25, 0.1}) {
      if (moving_start) {
        const Vec3 p = q[0] + f * (q[1] - q[0]);
        if (makeEdge(start, restAt(p), limits, checker).ok) {
          q.insert(q.begin() + 1, p);
          rest.insert(rest.begin() + 1, true);
          trusted.insert(trusted.begin() + 1, trusted[0]);
          inserted = true;
          break;
        }
      } else {
        const std::size_t n = q.size() - 1;
        const Vec3 p = q[n] + f * (q[n - 1] - q[n]);
        if (makeEdge(restAt(p), goal, limits, checker).ok) {
          q.insert(q.begin() + static_cast<std::ptrdiff_t>(n), p);
          rest.insert(rest.begin() + static_cast<std::ptrdiff_t>(n), true);
          trusted.insert(trusted.begin() + static_cast<std::ptrdiff_t>(n), trusted[n - 1]);
          inserted = true;
          break;
        }
      }
    }
    if (!inserted)
      return fail(std::string("cannot ") + (moving_start ? "leave the moving start state" : "reach the moving goal state") +
                  " along the path (" + edges.back().why + ")");
  }
  return fail("time parameterisation did not settle");
}

}  // namespace poiplan::search
