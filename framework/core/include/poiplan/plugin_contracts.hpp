// What the host checks of every searcher and optimizer result before it uses it (issue 13,
// DESIGN.md "The host checks what every plugin returns"). A breach is the plugin's fault: the
// sequential planner turns it into PlanStatus::kPluginContract, naming the plugin and the rule,
// never into a success and never into a crash of the host.
//
// Thread safety: pure functions.
#pragma once

#include <string>

#include "poiplan/optimizer.hpp"
#include "poiplan/searcher.hpp"

namespace poiplan::contracts {

/// Tolerances on a search trajectory's ends against the requested states.
inline constexpr double kEndPositionTol = 1e-3;      ///< [m]
inline constexpr double kEndVelocityTol = 1e-2;      ///< [m/s]
inline constexpr double kEndAccelerationTol = 5e-2;  ///< [m/s^2]
/// How far an optimizer may move the three fixed control points at each end [m].
inline constexpr double kFixedControlPointTol = 1e-6;
/// A plugin may return this much after its deadline's end before it counts as late: the larger
/// of kLateGraceMs and the budget it had.
inline constexpr double kLateGraceMs = 100.0;

/// The broken rule of a successful search result, or "" when it keeps the contract: a
/// non-empty trajectory, finite wherever it is sampled (every 0.05 s and at both ends), that
/// starts at `start` and ends at `goal` within the tolerances above.
std::string checkSearchResult(const SearchResult& result, const State& start, const State& goal);

/// The broken rule of an optimizer result for `input`, or "": at least as many control points
/// as a cubic B-spline with fixed ends needs (6), all finite, a finite positive knot interval,
/// and the first and last three control points where `input` had them.
std::string checkOptimizeResult(const OptimizeResult& result, const BSplineTrajectory& input);

/// The broken rule of a call that took `elapsed_ms` with `budget_ms` left on its deadline
/// (infinite: no end time), or "".
std::string checkPunctuality(double elapsed_ms, double budget_ms);

}  // namespace poiplan::contracts
