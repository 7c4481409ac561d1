// What the host checks of every searcher and optimizer result before it uses it (issue 13,
// DESIGN.md "The host checks what every plugin returns"). A breach is the plugin's fault: the
// sequential planner turns it into PlanStatus::kPluginContract, naming the plugin and the rule,
// never into a success and never into a crash of the host.
//
// Thread safety: pure functions.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "poiplan/map.hpp"
#include "poiplan/optimizer.hpp"
#include "poiplan/searcher.hpp"

namespace poiplan::contracts {

/// Tolerances on a search trajectory's ends against the requested states.
inline constexpr double kEndPositionTol = 1e-3;      ///< [m]
inline constexpr double kEndVelocityTol = 1e-2;      ///< [m/s]
inline constexpr double kEndAccelerationTol = 5e-2;  ///< [m/s^2]
/// How far an optimizer may move the three fixed control points at each end [m].
inline constexpr double kFixedControlPointTol = 1e-6;
/// How much an optimizer may change the knot interval, relative to the input's.
inline constexpr double kKnotIntervalRelTol = 1e-9;
/// A plugin may return this much after its deadline's end before it counts as late: the larger
/// of kLateGraceMs and the budget it had.
inline constexpr double kLateGraceMs = 100.0;

/// The broken rule of a successful search result, or "" when it keeps the contract: a
/// non-empty trajectory, finite wherever it is sampled (every 0.05 s and at both ends), that
/// starts at `start` and ends at `goal` within the tolerances above.
std::string checkSearchResult(const SearchResult& result, const State& start, const State& goal);

/// The broken rule of an optimizer result for `input`, or "": at least as many control points
/// as a cubic B-spline with fixed ends needs (6), all finite, a finite positive knot interval
/// equal to the input's, and the first and last three control points where `input` had them.
std::string checkOptimizeResult(const OptimizeResult& result, const BSplineTrajectory& input);

/// How far from unit length a gradient the map marks exact (DistanceSource kLongTerm, kShortTerm)
/// may be.
inline constexpr double kUnitGradientTol = 1e-3;
/// The longest gradient an interpolated distance field (kField) may report: trilinear
/// interpolation of a 1-Lipschitz grid keeps each component within 1.
inline constexpr double kFieldGradientMax = 1.7320508075688772 + 1e-6;

/// The broken rule of a map's distance answer at `p`, or "": when valid, a finite distance and
/// a finite gradient, of unit length for the exact sources (long-term band, short-term POI
/// proxy) and at most sqrt(3) long for an interpolated field (kField). A blend (Eq. 3) is only
/// required to be finite: the derivative of its weight makes its gradient longer than 1.
std::string checkDistance(const DistanceResult& result, const Vec3& p);

/// The broken rule of a closest-obstacle answer for `p` within `radius` (infinite: any), or "":
/// a finite point inside the map's `bounds` and no farther than `radius` from `p`, both up to
/// `slack` (half a voxel diagonal).
std::string checkClosestObstacle(const std::optional<Vec3>& obstacle, const Vec3& p, double radius,
                                 double slack, const Box3& bounds);

/// The broken rule of a call that took `elapsed_ms` with `budget_ms` left on its deadline
/// (infinite: no end time), or "".
std::string checkPunctuality(double elapsed_ms, double budget_ms);

/// Marks the plugin call the host is in on this thread, so that a crash handler can name the
/// plugin that crashed (apps/poiplan_main.cpp installs one). Scopes nest; the innermost wins.
class PluginCallScope {
 public:
  /// `what`: e.g. "searcher 'hybrid_astar' in search()"; cut to 255 characters.
  explicit PluginCallScope(const std::string& what);
  ~PluginCallScope();
  PluginCallScope(const PluginCallScope&) = delete;
  PluginCallScope& operator=(const PluginCallScope&) = delete;

 private:
  char previous_[256];
};

/// The innermost PluginCallScope's text on this thread, or "" outside any. Safe to call from a
/// signal handler (it reads a thread-local buffer).
const char* currentPluginCall();

// ---- The host's side of each call -------------------------------------------------------
// Each wrapper makes the call inside a PluginCallScope, turns an exception of any type into a
// breach and checks the answer with the rules above. A call returns "" when the plugin kept its
// contract, else "KIND 'NAME' broke its contract: RULE", ready for a message.

/// What an exception of any type says: "an exception: WHAT", or that its type is not
/// std::exception. Call it inside a catch block.
std::string describeCurrentException();

class CheckedSearcher {
 public:
  CheckedSearcher(Searcher& searcher, std::string name)
      : searcher_(searcher), name_(std::move(name)) {}
  /// search(), checked: no exception, checkSearchResult on a success, checkPunctuality.
  /// On a breach `*out` holds no trajectory (not to be drawn or judged).
  std::string search(const MapQueries& map, const State& start, const State& goal,
                     const Deadline& deadline, SearchResult* out) const;
  const std::string& name() const { return name_; }

 private:
  Searcher& searcher_;
  std::string name_;
};

class CheckedOptimizer {
 public:
  CheckedOptimizer(Optimizer& optimizer, std::string name)
      : optimizer_(optimizer), name_(std::move(name)) {}
  /// optimize(), checked: no exception, checkOptimizeResult against `input`, checkPunctuality.
  std::string optimize(const MapQueries& map, const BSplineTrajectory& input,
                       const OptimizeRequest& request, OptimizeResult* out) const;
  const std::string& name() const { return name_; }

 private:
  Optimizer& optimizer_;
  std::string name_;
};

class CheckedMap {
 public:
  CheckedMap(Map& map, std::string name) : map_(map), name_(std::move(name)) {}
  /// Runs `calls` (map calls that return the first broken rule of their answers, or "") inside
  /// the map's scope; an exception is a breach too.
  std::string run(const std::function<std::string()>& calls) const;
  Map& map() const { return map_; }
  const std::string& name() const { return name_; }

 private:
  Map& map_;
  std::string name_;
};

}  // namespace poiplan::contracts
