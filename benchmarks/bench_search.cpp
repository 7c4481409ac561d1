// Searcher kernels (issue #5; results in docs/performance.md "Searchers").
//
// Table 1's setting: the medium forest (40 x 40 x 5 m, 80 cylinders and 60
// rings, solid, 0.1 m; poiplan/sim/scene.hpp, seed 7) in the heuristic map
// (d_map 0.5 m, its default inflation of one voxel, built with
// insertObstacles), d_sear 0.2 m, v_max 3 m/s, a_max 2 m/s^2, and 30 queries
// of exactly 10 m between points of at least 0.5 m clearance at 1-2 m height
// (sampleQueryPairs, seed 1), all at rest.
//
// One benchmark iteration runs the 30 queries; the counters are per query over
// every iteration: median_ms / mean_ms / p90_ms of SearchResult::time_ms (wall
// clock), cpu_median_ms / cpu_mean_ms of the thread's CPU time around the call
// (what to compare on a loaded machine), the means of expanded nodes and POIs,
// and the successes out of 30.
//
// BM_SearchDenseLong goes beyond Table 1: the high-density forest (120
// cylinders, 90 rings) and 30 queries of 30 m, same parameters otherwise.
// BM_Search3D: the medium hall and canopy (3-D structure), 40 queries of 15 m, each searcher
// with its defaults (100 ms hybrid A* budget); cpu_us_per_expansion = CPU time / expansions,
// cpu_p99_ms, planned_pct, and (untimed) the least distance of a planned trajectory to the
// scene's points and the trajectories closer than the searchers' promise (collisions). The
// third argument 1 drops the time budgets (the node budgets stay), so that a loaded machine's
// wall clock does not decide what is planned; planned_in_budget_pct then counts the plans whose
// CPU time is within the default budget; 2 is that with the obstacle-aware heuristic on, 3 the
// obstacle-aware heuristic with the default budgets, 4 that with hybrid A*'s field built only
// after 300 expansions. BM_FreePathField: the field alone.
//
// Run: poiplan_benchmarks --benchmark_filter=Search
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "grid_search.hpp"
#include "heuristic_map.hpp"
#include "hybrid_astar.hpp"
#include "poiplan/search_common/free_path_field.hpp"
#include "poiplan/cpu_clock.hpp"
#include "poiplan/sim/ground_truth.hpp"
#include "poiplan/sim/scene.hpp"
#ifdef POIPLAN_BENCH_WITH_OMPL
#include "ompl_search.hpp"
#endif

namespace {

using namespace poiplan;
using namespace poiplan::sim;

/// A scene, its map and its queries.
struct Table1 {
  Scene scene;
  std::unique_ptr<heuristic_map::HeuristicMap> map;
  std::vector<QueryPair> queries;
  std::unique_ptr<GroundTruth> truth;
};

Table1 makeSetting(Density density, double distance, const char* generator = "forest",
                   std::size_t count = 30) {
  Table1 s;
  SceneOptions o;
  o.generator = generator;
  o.density = density;
  o.size = Vec3(40, 40, 5);
  o.seed = 7;
  o.resolution = 0.1;
  s.scene = generateScene(o);
  heuristic_map::HeuristicMapConfig config;
  config.occupancy.resolution = 0.1;
  config.d_map = 0.5;
  s.map = std::make_unique<heuristic_map::HeuristicMap>(config);
  s.map->reset(s.scene.bounds);
  s.map->insertObstacles(s.scene.points);
  s.truth = std::make_unique<GroundTruth>(s.scene.points);
  const GroundTruth& truth = *s.truth;
  QueryOptions q;
  q.count = count;
  q.distance = distance;
  q.min_clearance = 0.5;
  q.seed = 1;
  s.queries = sampleQueryPairs(s.scene, truth, q);
  return s;
}

const Table1& table1() {
  static const Table1 t = makeSetting(Density::kMedium, 10.0);
  return t;
}

/// Beyond Table 1: the dense forest and 30 m queries, where the search does real work.
const Table1& denseLong() {
  static const Table1 t = makeSetting(Density::kHigh, 30.0);
  return t;
}

State rest(const Vec3& p) { return State{p, Vec3::Zero(), Vec3::Zero()}; }

double quantile(std::vector<double> v, double f) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(f * static_cast<double>(v.size() - 1))];
}
double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

/// The least distance from the trajectory (every 0.01 s) to the scene's points, untimed.
double trajectoryClearance(const SearchResult& r, const GroundTruth& truth) {
  double least = std::numeric_limits<double>::infinity();
  const double T = r.trajectory.duration();
  for (double t = 0.0; t <= T; t += 0.01) least = std::min(least, truth.distance(r.trajectory.sample(t).p));
  return least;
}

/// cpu_budget_ms > 0: also count the plans whose CPU time is within it (planned_in_budget_pct).
template <class Search>
void runQueries(benchmark::State& state, Search& search, const Table1& t, bool clearance = false,
                double cpu_budget_ms = 0.0) {
  std::vector<double> times, cpu;
  double expanded = 0, pois = 0, successes = 0, runs = 0, collisions = 0, in_budget = 0;
  double least_clearance = std::numeric_limits<double>::infinity();
  // A searcher promises d_sear - (sqrt(3)/2 + 1/4) r of clearance (docs/searchers.md): a
  // trajectory that comes closer to the scene than that counts as a collision.
  const double promised = 0.2 - (0.5 * std::sqrt(3.0) + 0.25) * 0.1;
  for (auto _ : state) {
    for (const QueryPair& q : t.queries) {
      const double c0 = threadCpuMs();
      const SearchResult r = search.search(*t.map, rest(q.start), rest(q.goal), Deadline());
      cpu.push_back(threadCpuMs() - c0);
      benchmark::DoNotOptimize(r.trajectory.duration());
      if (r.ok() && cpu.back() <= cpu_budget_ms) in_budget += 1.0;
      if (clearance && r.ok() && t.truth) {
        const double c = trajectoryClearance(r, *t.truth);
        least_clearance = std::min(least_clearance, c);
        if (c < promised) collisions += 1.0;
      }
      times.push_back(r.time_ms);
      expanded += static_cast<double>(r.expanded_nodes);
      pois += static_cast<double>(r.pois.size());
      successes += r.ok() ? 1.0 : 0.0;
      runs += 1.0;
    }
  }
  state.counters["median_ms"] = quantile(times, 0.5);
  state.counters["p90_ms"] = quantile(times, 0.9);
  state.counters["mean_ms"] = mean(times);
  state.counters["cpu_median_ms"] = quantile(cpu, 0.5);
  state.counters["cpu_mean_ms"] = mean(cpu);
  state.counters["cpu_p99_ms"] = quantile(cpu, 0.99);
  if (clearance) {
    state.counters["collisions"] = collisions;
    state.counters["min_clearance_m"] = least_clearance;
  }
  state.counters["expanded"] = expanded / runs;
  state.counters["pois"] = pois / runs;
  state.counters["success_of_30"] = 30.0 * successes / runs;
  state.counters["planned_pct"] = 100.0 * successes / runs;
  if (cpu_budget_ms > 0.0) state.counters["planned_in_budget_pct"] = 100.0 * in_budget / runs;
  state.counters["cpu_us_per_expansion"] =
      expanded > 0.0 ? 1e3 * mean(cpu) * runs / expanded : 0.0;
}

void BM_SearchHybridAStar(benchmark::State& state) {
  table1();
  hybrid_astar::HybridAStar search(hybrid_astar::HybridAStarConfig{}, Vehicle{});
  runQueries(state, search, table1());
}
BENCHMARK(BM_SearchHybridAStar)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_SearchDenseLong(benchmark::State& state, int which) {
  denseLong();
  if (which == 0) {
    hybrid_astar::HybridAStar search(hybrid_astar::HybridAStarConfig{}, Vehicle{});
    runQueries(state, search, denseLong());
  } else {
    grid_search::GridSearch search(which == 1 ? grid_search::Algorithm::kAStar
                                              : grid_search::Algorithm::kJps,
                                   grid_search::GridSearchConfig{}, Vehicle{});
    runQueries(state, search, denseLong());
  }
}
BENCHMARK_CAPTURE(BM_SearchDenseLong, hybrid_astar, 0)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_SearchDenseLong, astar, 1)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_SearchDenseLong, jps, 2)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_SearchGrid(benchmark::State& state, grid_search::Algorithm algorithm) {
  table1();
  grid_search::GridSearch search(algorithm, grid_search::GridSearchConfig{}, Vehicle{});
  runQueries(state, search, table1());
}
BENCHMARK_CAPTURE(BM_SearchGrid, astar, grid_search::Algorithm::kAStar)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_SearchGrid, jps, grid_search::Algorithm::kJps)
    ->Unit(benchmark::kMillisecond)->Iterations(1);

/// 3-D structure (issue 24): the medium hall (walls with windows between a floor and a ceiling)
/// and the medium canopy (trunks with level branches), 40 queries of 15 m each (issue 24's count).
const Table1& structure(int kind) {
  static const Table1 hall = makeSetting(Density::kMedium, 15.0, "hall", 40);
  static const Table1 canopy = makeSetting(Density::kMedium, 15.0, "canopy", 40);
  return kind == 0 ? hall : canopy;
}

void BM_Search3D(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0)), which = static_cast<int>(state.range(1));
  const bool unbudgeted = state.range(2) == 1 || state.range(2) == 2;
  // The obstacle-aware heuristic (3: with the budget; 4: with the budget, and hybrid A* builds
  // its field only after 300 expansions).
  const bool field = state.range(2) >= 2;
  const bool late_field = state.range(2) == 4;
  const Table1& t = structure(kind);
  state.SetLabel(std::string(kind == 0 ? "hall " : "canopy ") +
                 (which == 0 ? "hybrid_astar" : which == 1 ? "astar" : "jps") +
                 (unbudgeted ? " unbudgeted" : "") + (field ? " obstacle_heuristic" : "") +
                 (late_field ? " after 300" : ""));
  if (which == 0) {
    hybrid_astar::HybridAStarConfig config;
    const double budget = config.common.time_budget_ms;
    if (unbudgeted) config.common.time_budget_ms = 0.0;
    config.obstacle_heuristic = field;
    if (late_field) config.obstacle_after_expansions = 300;
    hybrid_astar::HybridAStar search(config, Vehicle{});
    runQueries(state, search, t, true, unbudgeted ? budget : 0.0);
  } else {
    grid_search::GridSearchConfig config;
    const double budget = config.common.time_budget_ms;
    if (unbudgeted) config.common.time_budget_ms = 0.0;
    config.obstacle_heuristic = field;
    grid_search::GridSearch search(which == 1 ? grid_search::Algorithm::kAStar
                                              : grid_search::Algorithm::kJps,
                                   config, Vehicle{});
    runQueries(state, search, t, true, unbudgeted ? budget : 0.0);
  }
}
BENCHMARK(BM_Search3D)
    ->ArgsProduct({{0, 1}, {0, 1, 2}, {0, 1, 2, 3, 4}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

/// The free-path field of hybrid A*'s obstacle heuristic alone, built for each of the 40
/// queries of BM_Search3D (hall 0, canopy 1) with cells of range(1) voxels: build CPU time
/// median / p99 and the cells settled and voxels read per query.
void BM_FreePathField(benchmark::State& state) {
  const Table1& t = structure(static_cast<int>(state.range(0)));
  search::FreePathFieldConfig config;
  config.cell_voxels = static_cast<int>(state.range(1));
  search::FreePathField field;
  std::vector<double> cpu;
  double reached = 0, voxels = 0, cells = 0;
  for (auto _ : state)
    for (const QueryPair& q : t.queries) {
      const double c0 = threadCpuMs();
      field.build(*t.map, q.start, q.goal, config);
      cpu.push_back(threadCpuMs() - c0);
      reached += static_cast<double>(field.stats().reached);
      voxels += static_cast<double>(field.stats().voxel_queries);
      cells += static_cast<double>(field.stats().cells);
    }
  const double n = static_cast<double>(cpu.size());
  state.counters["cpu_median_ms"] = quantile(cpu, 0.5);
  state.counters["cpu_p99_ms"] = quantile(cpu, 0.99);
  state.counters["cells"] = cells / n;
  state.counters["reached"] = reached / n;
  state.counters["voxel_reads"] = voxels / n;
}
BENCHMARK(BM_FreePathField)->ArgsProduct({{0, 1}, {1, 2}})->Unit(benchmark::kMillisecond)->Iterations(1);

#ifdef POIPLAN_BENCH_WITH_OMPL
void BM_SearchOmpl(benchmark::State& state, const char* planner) {
  table1();
  ompl_planners::OmplConfig config;
  config.planner = planner;
  // Anytime planners: a fixed iteration count, so the number compares work, not a time limit.
  config.max_iterations = 2000;
  config.common.time_budget_ms = 2000.0;
  PluginContext context;
  context.seed = 1;
  ompl_planners::OmplSearch search(config, context);
  runQueries(state, search, table1());
}
BENCHMARK_CAPTURE(BM_SearchOmpl, RRTConnect, "RRTConnect")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_SearchOmpl, RRTstar, "RRTstar")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_SearchOmpl, InformedRRTstar, "InformedRRTstar")
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_SearchOmpl, BITstar, "BITstar")->Unit(benchmark::kMillisecond)->Iterations(1);
#endif

}  // namespace
