// The `ompl` searcher plugin: OMPL's geometric planners chosen by `planner`.
#include "ompl_search.hpp"
#include "poiplan/plugin.hpp"

namespace poiplan::ompl_planners {
namespace {

class OmplSearcher final : public Searcher {
 public:
  OmplSearcher(const ParamSet& params, const PluginContext& context)
      : search_(OmplConfig::fromParams(params), context) {}
  SearchResult search(const MapQueries& map, const State& start, const State& goal,
                      const Deadline& deadline) override {
    return search_.search(map, start, goal, deadline);
  }
  double clearance() const override { return search_.config().common.d_sear; }

 private:
  OmplSearch search_;
};

}  // namespace
}  // namespace poiplan::ompl_planners

POIPLAN_PLUGINS(poiplan::makeSearcherPlugin<poiplan::ompl_planners::OmplSearcher>(
    "ompl", "1.0.0",
    "OMPL 1.5 geometric planners (RRTConnect, RRTstar, InformedRRTstar, BITstar) over the "
    "d_sear-inflated occupancy, simplified and time-parameterised",
    poiplan::ompl_planners::omplSchema()))
