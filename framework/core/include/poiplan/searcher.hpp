// The Searcher interface (paper §3.3.1): two states in, a dynamically
// feasible initial trajectory out, with the POIs the search came near.
#pragma once

#include <cstddef>
#include <string>

#include "poiplan/component.hpp"
#include "poiplan/deadline.hpp"
#include "poiplan/map.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan {

enum class SearchStatus {
  kSuccess,
  kStartInfeasible,  ///< start in an obstacle, too close to one, or out of bounds
  kGoalInfeasible,
  kNoPath,           ///< open set exhausted
  kBudgetExceeded,   ///< time or node budget ran out
};
const char* toString(SearchStatus status);

struct SearchResult {
  SearchStatus status = SearchStatus::kNoPath;
  std::string message;             ///< why, in words, when not kSuccess
  PolyTrajectory trajectory;       ///< from the start state to the goal state
  PointList waypoints;             ///< the geometric path (node positions) for pictures
  double cost = 0.0;
  std::size_t expanded_nodes = 0;
  std::size_t generated_nodes = 0;
  PointList pois;                  ///< closest occupied voxels the search came near, unique
  double time_ms = 0.0;
  bool ok() const { return status == SearchStatus::kSuccess; }
};

class Searcher : public Component {
 public:
  ~Searcher() override;
  virtual SearchResult search(const MapQueries& map, const State& start, const State& goal,
                              const Deadline& deadline) = 0;
  /// The clearance [m] the searcher keeps every sample of its trajectory from obstacles in the
  /// map (the paper's d_sear), and so asks of a start and a goal: a host that picks goals for it
  /// (a receding horizon's local goal) keeps at least this. 0: it declares none.
  virtual double clearance() const { return 0.0; }
};

}  // namespace poiplan
