#include "poiplan/search_common/search_run.hpp"

#include <utility>

namespace poiplan::search {

SearchRun::SearchRun(const MapQueries& map, const Deadline& host, const CommonSearchConfig& common,
                     double clearance, PoiSource source)
    : deadline_(searchDeadline(host, common.time_budget_ms)),
      checker_(map, clearance),
      recorder_(map),
      along_path_(source == PoiSource::kPath) {}

std::optional<SearchResult> SearchRun::screen(const State& start, const State& goal,
                                              const DynamicLimits& limits) {
  if (auto bad = screenEndpoints(checker_, start, goal, limits)) return finish(std::move(*bad));
  return std::nullopt;
}

SearchResult SearchRun::finish(SearchResult result) {
  if (along_path_ && result.ok())
    recorder_.recordAlong(result.waypoints, result.trajectory, checker_.spacing());
  result.pois = recorder_.take();
  result.time_ms = watch_.elapsedMs();
  return result;
}

}  // namespace poiplan::search
