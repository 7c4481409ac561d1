// The `astar` and `jps` searcher plugins: grid search, then time parameterisation.
#include "grid_search.hpp"
#include "poiplan/plugin.hpp"

namespace poiplan::grid_search {
namespace {

template <Algorithm kAlgorithm>
class GridSearcher final : public Searcher {
 public:
  GridSearcher(const ParamSet& params, const PluginContext& context)
      : search_(kAlgorithm, GridSearchConfig::fromParams(params), context.vehicle) {}
  SearchResult search(const MapQueries& map, const State& start, const State& goal,
                      const Deadline& deadline) override {
    return search_.search(map, start, goal, deadline);
  }
  double clearance() const override { return search_.config().common.d_sear; }

 private:
  GridSearch search_;
};

}  // namespace
}  // namespace poiplan::grid_search

POIPLAN_PLUGINS(
    poiplan::makeSearcherPlugin<poiplan::grid_search::GridSearcher<poiplan::grid_search::Algorithm::kAStar>>(
        "astar", "1.0.0",
        "26-connected grid A* over the d_sear-inflated occupancy, then time parameterisation",
        poiplan::grid_search::gridSearchSchema()),
    poiplan::makeSearcherPlugin<poiplan::grid_search::GridSearcher<poiplan::grid_search::Algorithm::kJps>>(
        "jps", "1.0.0",
        "3-D jump point search over the d_sear-inflated occupancy, then time parameterisation",
        poiplan::grid_search::gridSearchSchema()))
