// Whole plans through the bundled plugins, judged against ground truth.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "poiplan/assembly.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/error.hpp"
#include "poiplan/experiments/plan_job.hpp"
#include "poiplan/io/pointcloud_io.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::sim;
using namespace poiplan::io;
using namespace poiplan::experiments;
namespace fs = std::filesystem;

namespace {

fs::path tempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("poiplan_it_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

/// A solid vertical cylinder of points at 0.1 m spacing.
void addPillar(PointList* pts, double cx, double cy, double r, double height) {
  for (double x = cx - r; x <= cx + r + 1e-9; x += 0.1)
    for (double y = cy - r; y <= cy + r + 1e-9; y += 0.1)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r + 1e-9)
        for (double z = 0.05; z < height; z += 0.1) pts->emplace_back(x, y, z);
}

Configuration configFor(const PluginRegistry& registry, const std::string& map_yaml,
                        const std::vector<std::string>& sets) {
  const std::string yaml = R"(
vehicle: {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
map: )" + map_yaml + R"(
searcher: {plugin: hybrid_astar, params: {d_sear: 0.2}}
optimizer: {plugin: nlopt_lbfgs, params: {d_opt: 1.0, lambda_s: 2.0, lambda_o: 1.0, lambda_f: 0.01}}
planner: {max_loops: 8, time_budget_ms: 0}
)";
  // No wall-clock budget anywhere (the planner's above, the searcher's here): node, iteration
  // and loop counts end the work, so no verdict depends on how fast the machine is.
  std::vector<std::string> all{"searcher.params.time_budget_ms=0"};
  all.insert(all.end(), sets.begin(), sets.end());
  return poiplan::experiments::parseConfiguration(yaml, "inline.yaml", all, registry);
}

}  // namespace

// Paper Fig. 4: with d_map = 0.5 and d_opt = 1.0 the heuristic map's POIs let the
// optimizer reach ~d_opt, while an ESDF truncated at the same d_map cannot push
// the trajectory beyond its band.
TEST(PlanPipeline, HeuristicMapReachesDoptWhereEsdfStallsAtDmap) {
  auto registry = test::bundledRegistry();
  const fs::path dir = tempDir("fig4");
  PointList pts;
  addPillar(&pts, 6.0, 0.45, 0.25, 4.0);   // grazes the straight line y = 0
  addPillar(&pts, 12.0, -0.45, 0.25, 4.0);
  pts.emplace_back(-1.0, -5.0, 0.05);      // two markers that set the map bounds
  pts.emplace_back(19.0, 5.0, 3.95);
  const std::string cloud = (dir / "pillars.pcd").string();
  writePcd(cloud, pts);
  const std::vector<std::string> common{"scene.file=" + cloud, "scene.margin=0.5",
                                        "query.start=[0, 0, 1.5]", "query.goal=[18, 0, 1.5]"};
  const auto run = [&](const std::string& map_yaml) {
    const auto config = configFor(*registry, map_yaml, common);
    return runPlan(config, *registry, PlanInputs{});
  };
  const PlanRun heuristic = run("{plugin: heuristic_map, params: {resolution: 0.1, d_map: 0.5}}");
  const PlanRun esdf = run("{plugin: esdf_map, params: {resolution: 0.1, d_map: 0.5}}");
  ASSERT_TRUE(heuristic.result.ok()) << heuristic.result.message;
  ASSERT_TRUE(esdf.result.ok()) << esdf.result.message;
  ASSERT_TRUE(heuristic.metrics && esdf.metrics);
  // The search passes closer than d_map (that is what makes the test meaningful).
  ASSERT_LT(heuristic.search_metrics->min_clearance, 0.5);
  EXPECT_GE(heuristic.metrics->min_clearance, 0.9 * 1.0)
      << "loops " << heuristic.result.loops.size() << ", POIs "
      << heuristic.result.pois_from_search + heuristic.result.pois_from_optimization;
  EXPECT_LT(esdf.metrics->min_clearance, 0.75);
  EXPECT_GT(heuristic.metrics->min_clearance, esdf.metrics->min_clearance + 0.2);
  fs::remove_all(dir);
}

// Every trajectory `plan` returns as a success is collision-free against the
// ground truth and within the dynamic limits, over seeds and scene kinds.
TEST(PlanPipeline, EverySuccessIsSafeAgainstGroundTruth) {
  auto registry = test::bundledRegistry();
  struct Kind {
    const char* generator;
    const char* density;
  };
  const Kind kinds[] = {{"forest", "low"}, {"forest", "medium"}, {"forest", "high"},
                        {"buildings", "medium"}};
  int successes = 0, runs = 0;
  for (const auto& kind : kinds) {
    for (int seed = 1; seed <= 4; ++seed) {
      const std::vector<std::string> sets{
          std::string("scene.generator=") + kind.generator,
          std::string("scene.density=") + kind.density, "scene.size=[16, 16, 4]",
          "scene.seed=" + std::to_string(seed), "query.random_pairs=1", "query.distance=8",
          "query.seed=" + std::to_string(seed)};
      const auto config =
          configFor(*registry, "{plugin: heuristic_map, params: {resolution: 0.1, d_map: 0.5}}", sets);
      const PlanRun run = runPlan(config, *registry, PlanInputs{});
      ++runs;
      const std::string where = std::string(kind.generator) + "/" + kind.density + " seed " +
                                std::to_string(seed);
      EXPECT_LE(static_cast<int>(run.result.loops.size()), 8) << where;
      if (!run.result.ok()) continue;
      ++successes;
      ASSERT_TRUE(run.metrics) << where;
      EXPECT_GE(run.metrics->min_clearance, config.vehicle().radius) << where;
      EXPECT_TRUE(run.metrics->dynamics_ok)
          << where << ": max speed " << run.metrics->max_speed << ", max acc " << run.metrics->max_acc;
      const auto& t = *run.result.trajectory;
      EXPECT_LT((t.sample(0).p - run.start.p).norm(), 1e-6) << where;
      EXPECT_LT((t.sample(t.duration()).p - run.goal.p).norm(), 1e-6) << where;
    }
  }
  EXPECT_GE(successes, runs * 3 / 4) << "too few plans succeeded to judge safety";
}

// The generated scenes have no ground and no ceiling: only the workspace bound
// keeps the optimised trajectories inside the map's z range (planner.workspace_bounds),
// and planner.z_max lowers the ceiling further.
TEST(PlanPipeline, ForestPlansStayInsideTheMapsZRange) {
  auto registry = test::bundledRegistry();
  int optimised = 0;
  for (const char* density : {"medium", "high"}) {
    for (int seed = 1; seed <= 5; ++seed) {
      for (const char* z_max : {"1000", "2.4"}) {
        const std::vector<std::string> sets{"scene.generator=forest",
                                            std::string("scene.density=") + density,
                                            "scene.size=[16, 16, 3]",
                                            "scene.seed=" + std::to_string(seed),
                                            "query.random_pairs=1",
                                            "query.distance=8",
                                            "query.seed=" + std::to_string(seed),
                                            "optimizer.params.d_opt=1.5",
                                            std::string("planner.z_max=") + z_max};
        const auto config = configFor(
            *registry, "{plugin: heuristic_map, params: {resolution: 0.1, d_map: 0.5}}", sets);
        const PlanRun run = runPlan(config, *registry, PlanInputs{});
        const std::string where = std::string(density) + " seed " + std::to_string(seed) +
                                  " z_max " + z_max + ": " + run.result.message;
        EXPECT_EQ(run.result.message.find("leaves the map"), std::string::npos) << where;
        if (!run.result.ok() || run.result.used_search_fallback) continue;
        ++optimised;
        const Box3 bounds = run.prepared.map->bounds();
        const double r = config.vehicle().radius;
        const double top = std::min(bounds.max().z() - r, std::stod(z_max));
        double lo = 1e9, hi = -1e9;
        for (const auto& p : run.result.trajectory->samplePositionsByArcLength(0.05)) {
          lo = std::min(lo, p.z());
          hi = std::max(hi, p.z());
        }
        // A penalty: a few millimetres of give at most.
        EXPECT_GE(lo, bounds.min().z() + r - 0.01) << where;
        EXPECT_LE(hi, top + 0.01) << where;
      }
    }
  }
  EXPECT_GE(optimised, 14) << "too few optimised trajectories to judge";
}

TEST(PlanPipeline, StartInsideAnObstacleIsBadInput) {
  auto registry = test::bundledRegistry();
  const fs::path dir = tempDir("inside");
  PointList pts;
  addPillar(&pts, 5.0, 0.0, 0.5, 4.0);
  pts.emplace_back(-1.0, -3.0, 0.05);
  pts.emplace_back(11.0, 3.0, 3.95);
  const std::string cloud = (dir / "pillar.pcd").string();
  writePcd(cloud, pts);
  const auto config = configFor(*registry, "{plugin: heuristic_map}",
                                {"scene.file=" + cloud, "query.start=[5, 0, 1.5]",
                                 "query.goal=[10, 0, 1.5]"});
  try {
    runPlan(config, *registry, PlanInputs{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("query.start = [5, 0, 1.5] is inside or touching an obstacle"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}
