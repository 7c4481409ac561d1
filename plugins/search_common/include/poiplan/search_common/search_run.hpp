// What every bundled searcher does around its algorithm, stated once: the clock, the deadline
// (the host's, tightened by the searcher's own time_budget_ms), the clearance checker, the POI
// recorder, the screening of start and goal, and the result's POIs and time when it returns.
//
//   search::SearchRun run(map, host_deadline, config_.common, clearance, config_.poi_source);
//   if (auto bad = run.screen(start, goal, limits_)) return *bad;
//   ... the algorithm, with run.deadline(), run.checker(), run.examined() ...
//   return run.finish(result);
#pragma once

#include <optional>

#include "poiplan/deadline.hpp"
#include "poiplan/map.hpp"
#include "poiplan/searcher.hpp"
#include "poiplan/search_common/clearance.hpp"
#include "poiplan/search_common/dynamic_limits.hpp"
#include "poiplan/search_common/poi_recorder.hpp"
#include "poiplan/search_common/searcher_config.hpp"

namespace poiplan::search {

/// One search's scope. Thread safety: none; one per search() call, on its stack.
class SearchRun {
 public:
  /// `clearance` [m] is what every sample keeps (normally common.d_sear); `source` says where
  /// the POIs come from: every examined sample (kSearch), or the returned path (kPath, recorded
  /// by finish()).
  SearchRun(const MapQueries& map, const Deadline& host, const CommonSearchConfig& common,
            double clearance, PoiSource source = PoiSource::kSearch);

  const Deadline& deadline() const { return deadline_; }
  const ClearanceChecker& checker() const { return checker_; }
  /// The recorder, for a searcher that records directly.
  PoiRecorder& recorder() { return recorder_; }
  /// Where the checker records what the search examines: the recorder, or nullptr when the
  /// POIs come from the path (poi_source: path).
  PoiRecorder* examined() { return along_path_ ? nullptr : &recorder_; }

  /// The finished failure when start or goal is outside the bounds, not clear or beyond the
  /// limits (screenEndpoints), or nothing when both are acceptable.
  std::optional<SearchResult> screen(const State& start, const State& goal,
                                     const DynamicLimits& limits);
  /// `result` with its POIs (for poi_source path, those along its path when it succeeded) and
  /// its wall time.
  SearchResult finish(SearchResult result);

 private:
  Stopwatch watch_;
  Deadline deadline_;
  ClearanceChecker checker_;
  PoiRecorder recorder_;
  bool along_path_;
};

}  // namespace poiplan::search
