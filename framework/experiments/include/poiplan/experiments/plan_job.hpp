// One complete `poiplan plan` run: scene, map, planner, metrics against
// ground truth, and the output files. Lives in the framework so that the
// command line, `bench` and tests share it; the app only prints and exits.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "poiplan/assembly.hpp"
#include "poiplan/config.hpp"
#include "poiplan/sim/ground_truth.hpp"
#include "poiplan/sim/metrics.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/sim/scene.hpp"
#include "poiplan/sequential_planner.hpp"

namespace poiplan::experiments {

using sim::GroundTruth;
using sim::Scene;
using sim::TrajectoryMetrics;

/// What the command line may override on top of the configuration.
struct PlanInputs {
  std::string scene_file;     ///< --scene: a point cloud instead of the configured scene
  std::optional<Vec3> start;  ///< --start
  std::optional<Vec3> goal;   ///< --goal
};

/// The scene with its ground truth and the map built from it.
struct PreparedScene {
  Scene scene;
  std::shared_ptr<const GroundTruth> truth;
  PluginPtr<Map> map;
  double map_ms = 0.0;  ///< reset + insertObstacles
};

/// Builds the configured (or given) scene and a map plugin over it.
/// @throw InputError (FileError, ConfigError, PluginError).
PreparedScene prepareScene(const Configuration& config, const PluginRegistry& registry,
                           const std::string& scene_file = "");
/// Builds the configured map over a scene made already (so that several configurations
/// share one generated scene and its ground truth, as `poiplan bench` does).
/// @throw InputError (ConfigError, PluginError).
PreparedScene prepareScene(const Configuration& config, const PluginRegistry& registry,
                           Scene scene, std::shared_ptr<const GroundTruth> truth);

/// Checks a query position: inside `bounds`, not `blocked`, and at least `need` from the nearest
/// obstacle (`clearance`). @throw InputError naming `what`, the value and the fix.
void checkQueryPoint(const Box3& bounds, double clearance, double need, bool blocked, const Vec3& p,
                     const std::string& what);

/// Checks a query position against the scene: inside the map, and clear of
/// obstacles by at least the vehicle's radius (and one voxel).
/// @throw InputError naming `what` ("query.start" or "--start"), the value and the fix.
void validateQueryPoint(const PreparedScene& prepared, const Vehicle& vehicle, const Vec3& p,
                        const std::string& what);

/// Everything one plan produces.
struct PlanRun {
  PreparedScene prepared;
  PluginPtr<Searcher> searcher;
  PluginPtr<Optimizer> optimizer;
  State start, goal;
  PlanResult result;
  std::optional<TrajectoryMetrics> metrics;         ///< of the returned trajectory
  std::optional<TrajectoryMetrics> search_metrics;  ///< of the search trajectory
};

/// Runs one plan as the configuration says. Planning failures are in
/// result.status; bad input throws InputError before anything runs.
PlanRun runPlan(const Configuration& config, const PluginRegistry& registry,
                const PlanInputs& inputs);
/// The same in a scene made already: builds the map over `scene`, judges against `truth`.
/// inputs.scene_file is ignored; inputs.start/goal replace the configured query.
PlanRun runPlan(const Configuration& config, const PluginRegistry& registry, Scene scene,
                std::shared_ptr<const GroundTruth> truth, const PlanInputs& inputs);
/// The same with a map built already (prepareScene), e.g. one map shared by many queries.
/// The map is used as it is: it must hold no POIs of an earlier plan.
PlanRun runPlan(const Configuration& config, const PluginRegistry& registry,
                PreparedScene prepared, const PlanInputs& inputs);

/// The planner's part of report.json, for any PlanResult (a map of one's own, no ground
/// truth): status, message, loops, POIs, timing_ms (without "map"), search, loop_details, safety.
std::string planResultJson(const PlanResult& result);
/// report.json's content (DESIGN.md "The command line"): planResultJson's keys, the map's time,
/// metrics against ground truth, query, map, scene, plugins and the resolved configuration.
std::string planReportJson(const Configuration& config, const PlanRun& run);
/// The resolved configuration as JSON (the same values as Configuration::toYaml()).
std::string configurationJson(const Configuration& config);

/// Writes trajectory.csv (only when a trajectory was planned), report.json,
/// plan.png and config.yaml into `dir` (created), each file atomically.
/// @throw FileError when the folder cannot be written.
void writePlanOutputs(const std::string& dir, const Configuration& config, const PlanRun& run);

/// Draws plan.png: distance slice at the start's height, obstacles, POIs,
/// search path and trajectory.
void drawPlanPicture(const std::string& png_path, const PlanRun& run);

}  // namespace poiplan::experiments
