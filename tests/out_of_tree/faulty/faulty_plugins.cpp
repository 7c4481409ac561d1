// Plugins a third party might write, each with one fault the installed contract suites must
// catch with the rule and the plugin's name in one line (issue 25). One source, one plugin per
// shared object, chosen by a compile definition (CMakeLists.txt):
//   SLEEPY_SEARCHER     returns a straight line after 5 s and never polls its deadline
//   THROWING_SEARCHER   throws an int out of search()
//   THROWING_OPTIMIZER  throws an int out of optimize()
#include <chrono>
#include <thread>

#include <poiplan/plugin.hpp>

namespace {

/// A straight minimum-jerk line from the start to the goal, without a look at the map.
poiplan::SearchResult straightLine(const poiplan::State& start, const poiplan::State& goal,
                                   double max_vel) {
  poiplan::SearchResult r;
  const double T = std::max(0.1, 2.0 * (goal.p - start.p).norm() / max_vel);
  r.trajectory.append(poiplan::PolySegment::minimumJerk(start, goal, T));
  r.waypoints = {start.p, goal.p};
  r.expanded_nodes = 1;
  r.status = poiplan::SearchStatus::kSuccess;
  return r;
}

class FaultySearcher final : public poiplan::Searcher {
 public:
  FaultySearcher(const poiplan::ParamSet&, const poiplan::PluginContext& ctx)
      : max_vel_(ctx.vehicle.max_vel) {}
  poiplan::SearchResult search(const poiplan::MapQueries&, const poiplan::State& start,
                               const poiplan::State& goal, const poiplan::Deadline&) override {
#ifdef THROWING_SEARCHER
    throw 42;
#endif
    std::this_thread::sleep_for(std::chrono::seconds(5));  // "planning", deadline unread
    return straightLine(start, goal, max_vel_);
  }

 private:
  double max_vel_;
};

class ThrowingOptimizer final : public poiplan::Optimizer {
 public:
  ThrowingOptimizer(const poiplan::ParamSet&, const poiplan::PluginContext&) {}
  poiplan::OptimizeResult optimize(const poiplan::MapQueries&, const poiplan::BSplineTrajectory&,
                                   const poiplan::OptimizeRequest&) override {
    throw 42;
  }
};

}  // namespace

#if defined(SLEEPY_SEARCHER)
POIPLAN_PLUGINS(poiplan::makeSearcherPlugin<FaultySearcher>(
    "sleepy_searcher", "1.0.0", "sleeps 5 s, never polls its deadline", poiplan::ParamSchema()))
#elif defined(THROWING_SEARCHER)
POIPLAN_PLUGINS(poiplan::makeSearcherPlugin<FaultySearcher>(
    "throwing_searcher", "1.0.0", "throws an int out of search()", poiplan::ParamSchema()))
#elif defined(THROWING_OPTIMIZER)
POIPLAN_PLUGINS(poiplan::makeOptimizerPlugin<ThrowingOptimizer>(
    "throwing_optimizer", "1.0.0", "throws an int out of optimize()", poiplan::ParamSchema()))
#endif
