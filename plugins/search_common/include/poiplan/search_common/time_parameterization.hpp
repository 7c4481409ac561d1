// From a geometric path to a dynamically feasible trajectory.
//
// The grid and sampling searchers find polylines; this turns one into a
// PolyTrajectory from the exact start state to the exact goal state that keeps
// |v| <= max_vel and |a| <= max_acc everywhere and the d_sear clearance at
// every half-voxel sample:
//   1. shortcutPath drops vertices while the straight shortcut stays clear;
//   2. each edge becomes one minimum-jerk (quintic) segment between vertex
//      states. Interior vertices are passed at a reduced speed along the
//      bisector of the turn (corner cutting) or, where that segment is not
//      clear or not feasible, at rest, which keeps the segment exactly on the
//      straight edge. The first and last segments start and end at the given
//      states; if they are not clear, an extra rest point on the edge is tried.
// Each duration is the shortest that keeps the limits: closed form for
// rest-to-rest edges (peak speed 15/8 L/T, peak acceleration 10/sqrt(3) L/T^2),
// a scan with bisection otherwise.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "poiplan/search_common/clearance.hpp"
#include "poiplan/search_common/dynamic_limits.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan::search {

struct TimeParameterizationConfig {
  /// Speed at an interior vertex as a fraction of max_vel for a straight pass, scaled by
  /// (1 + cos(turn angle)) / 2; 0 stops at every vertex.
  double corner_speed_ratio = 0.6;  ///< [0, 1]: searcher_config.hpp's timingTable()
};

/// Drops vertices of `path` while the shortcut between the kept ones is clear (sampled by
/// `checker`). Keeps the first and last points. Edges of the input path are kept as they are
/// when nothing shorter is clear; `kept_input_edge`, when given, tells for each output edge
/// whether it is such an edge of the input.
PointList shortcutPath(const PointList& path, const ClearanceChecker& checker,
                       std::vector<bool>* kept_input_edge = nullptr);

/// Time-parameterises `path` (path.front() == start.p, path.back() == goal.p).
/// `trusted_edges` (one flag per edge, optional) marks edges the searcher already certified
/// in its own terms, e.g. a grid path's moves between free cells, whose straight rest-to-rest
/// segment is then accepted without re-sampling (its clearance can dip between cell centres by
/// at most half a voxel diagonal). Nothing, with the reason in `why`, when no clear and
/// feasible trajectory was found.
std::optional<PolyTrajectory> parameterizePath(const PointList& path, const State& start,
                                               const State& goal, const DynamicLimits& limits,
                                               const ClearanceChecker& checker,
                                               const TimeParameterizationConfig& config,
                                               std::string* why = nullptr,
                                               const std::vector<bool>* trusted_edges = nullptr);

/// Duration of the rest-to-rest minimum-jerk motion over `length` at the limits.
double restToRestDuration(double length, const DynamicLimits& limits);

}  // namespace poiplan::search
