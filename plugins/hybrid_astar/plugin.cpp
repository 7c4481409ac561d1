// The `hybrid_astar` searcher plugin: the paper's improved kinodynamic A*.
#include "hybrid_astar.hpp"
#include "poiplan/plugin.hpp"

namespace poiplan::hybrid_astar {
namespace {

class HybridAStarSearcher final : public Searcher {
 public:
  HybridAStarSearcher(const ParamSet& params, const PluginContext& context)
      : search_(HybridAStarConfig::fromParams(params), context.vehicle) {}
  SearchResult search(const MapQueries& map, const State& start, const State& goal,
                      const Deadline& deadline) override {
    return search_.search(map, start, goal, deadline);
  }
  double clearance() const override { return search_.config().common.d_sear; }

 private:
  HybridAStar search_;
};

}  // namespace
}  // namespace poiplan::hybrid_astar

POIPLAN_PLUGINS(poiplan::makeSearcherPlugin<poiplan::hybrid_astar::HybridAStarSearcher>(
    "hybrid_astar", "1.0.0",
    "improved hybrid A* (paper §3.3.1): jerk primitives, Pontryagin heuristic, voxel pruning, "
    "d_sear feasibility, POI recording",
    poiplan::hybrid_astar::hybridAStarSchema()))
