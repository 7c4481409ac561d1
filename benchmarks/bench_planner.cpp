// Whole-plan kernel: SequentialPlanner (search + every refinement loop +
// safety check) on 10 m queries in the paper's medium forest, with the
// default plugins loaded from the build tree exactly as `poiplan` loads them.
// The map is built once; POIs are cleared before every plan.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include "poiplan/assembly.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/config.hpp"
#include "poiplan/sim/ground_truth.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/sim/scene.hpp"
#include "poiplan/sequential_planner.hpp"

using namespace poiplan;
using namespace poiplan::sim;

namespace {

struct PlannerFixture {
  std::unique_ptr<PluginRegistry> registry;
  Scene scene;
  std::unique_ptr<GroundTruth> truth;
  PluginPtr<Map> map;
  PluginPtr<Searcher> searcher;
  PluginPtr<Optimizer> optimizer;
  std::vector<QueryPair> pairs;
  Vehicle vehicle;
  PlannerOptions options;

  PlannerFixture(const std::string& map_plugin, const std::string& optimizer_plugin,
                 const std::string& poi_radius) {
    registry = std::make_unique<PluginRegistry>(defaultSearchDirs({}));
    const std::string yaml = "scene: {generator: forest, density: medium, size: [40, 40, 5], seed: 7}\n"
                             "map: {plugin: " + map_plugin + "}\nsearcher: {plugin: hybrid_astar}\n"
                             "optimizer: {plugin: " + optimizer_plugin + "}\n"
                             "query: {random_pairs: 30, distance: 10, seed: 1}\n";
    const auto config =
        experiments::parseConfiguration(yaml, "bench_planner", {"planner.poi_radius=" + poi_radius},
                                        *registry);
    scene = makeScene(config.section("scene"), config.section("query"));
    truth = std::make_unique<GroundTruth>(scene.points);
    const auto ctx = config.context();
    vehicle = ctx.vehicle;
    Components c = buildComponents(config, *registry);
    map = std::move(c.map);
    map->reset(scene.bounds);
    map->insertObstacles(scene.points);
    searcher = std::move(c.searcher);
    optimizer = std::move(c.optimizer);
    pairs = sampleQueryPairs(scene, *truth, queryOptions(config.section("query")));
    options = config.plannerOptions();
  }
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

void planQueries(benchmark::State& state, const std::string& map_plugin,
                 const std::string& optimizer_plugin, const std::string& poi_radius = "d_opt") {
  static std::map<std::string, std::unique_ptr<PlannerFixture>> fixtures;
  auto& f = fixtures[map_plugin + "/" + optimizer_plugin + "/" + poi_radius];
  if (!f) f = std::make_unique<PlannerFixture>(map_plugin, optimizer_plugin, poi_radius);
  std::vector<double> total, search, optimize;
  std::size_t i = 0, within_two = 0, failures = 0, max_loops = 0;
  for (auto _ : state) {
    const QueryPair& q = f->pairs[i++ % f->pairs.size()];
    if (PoiMemory* pois = f->map->pois()) pois->clearPois();
    SequentialPlanner planner(*f->map, *f->searcher, *f->optimizer, f->vehicle, f->options);
    const PlanResult r = planner.plan(State{q.start}, State{q.goal});
    benchmark::DoNotOptimize(r.trajectory);
    total.push_back(r.timing.total_ms);
    search.push_back(r.timing.search_ms);
    optimize.push_back(r.timing.optimize_ms + r.timing.poi_ms);
    within_two += r.loops.size() <= 2 ? 1 : 0;
    max_loops = std::max(max_loops, r.loops.size());
    failures += r.ok() ? 0 : 1;
  }
  state.counters["total_median_ms"] = quantile(total, 0.5);
  state.counters["total_p99_ms"] = quantile(total, 0.99);
  state.counters["search_median_ms"] = quantile(search, 0.5);
  state.counters["loops_median_ms"] = quantile(optimize, 0.5);
  state.counters["within_2_loops"] = static_cast<double>(within_two) / static_cast<double>(total.size());
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["loops_max"] = static_cast<double>(max_loops);
}

}  // namespace

// 90 plans = each of the 30 query pairs three times.
BENCHMARK_CAPTURE(planQueries, heuristic_lbfgs, std::string("heuristic_map"), std::string("nlopt_lbfgs"))
    ->Iterations(90)->Unit(benchmark::kMillisecond);
// The paper's POI rule (band only), the default before issue 12.
BENCHMARK_CAPTURE(planQueries, heuristic_lbfgs_band, std::string("heuristic_map"),
                  std::string("nlopt_lbfgs"), std::string("band"))
    ->Iterations(90)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(planQueries, esdf_lbfgs, std::string("esdf_map"), std::string("nlopt_lbfgs"))
    ->Iterations(90)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(planQueries, heuristic_ipopt, std::string("heuristic_map"), std::string("ipopt"))
    ->Iterations(30)->Unit(benchmark::kMillisecond);
