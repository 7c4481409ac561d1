#include "poiplan/experiments/plan_job.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <sstream>

#include "poiplan/assembly.hpp"
#include "poiplan/error.hpp"
#include "poiplan/render/render.hpp"
#include "poiplan/io/trajectory_io.hpp"
#include "param_json.hpp"

namespace fs = std::filesystem;

namespace poiplan::experiments {

using namespace poiplan::io;
using namespace poiplan::sim;
using namespace poiplan::render;

namespace {

// + 0.0 turns a negative zero (a box's floor at -0) into 0 for the message.
std::string formatPoint(const Vec3& p) { return formatValue(ParamValue(Vec3(p + Vec3::Zero()))); }

using param_json::toJson;

nlohmann::json toJson(const TrajectoryMetrics& m) { return nlohmann::json::parse(m.toJson()); }

}  // namespace

PreparedScene prepareScene(const Configuration& config, const PluginRegistry& registry,
                           const std::string& scene_file) {
  const SceneSection s = SceneSection::fromParams(config.section("scene"));
  Scene scene = !scene_file.empty() ? loadSceneFile(scene_file, s.generate.resolution, s.margin,
                                                    s.fileBounds())
                                    : makeScene(config.section("scene"), config.section("query"));
  auto truth = std::make_shared<GroundTruth>(scene.points);
  return prepareScene(config, registry, std::move(scene), std::move(truth));
}

PreparedScene prepareScene(const Configuration& config, const PluginRegistry& registry,
                           Scene scene, std::shared_ptr<const GroundTruth> truth) {
  PreparedScene out;
  out.scene = std::move(scene);
  out.truth = std::move(truth);
  out.map = buildComponents(config, registry, Parts::kMap).map;
  const Stopwatch sw;
  out.map->reset(out.scene.bounds);
  out.map->insertObstacles(out.scene.points);
  out.map_ms = sw.elapsedMs();
  return out;
}

void checkQueryPoint(const Box3& bounds, double clearance, double need, bool blocked, const Vec3& p,
                     const std::string& what) {
  if (!bounds.contains(p)) {
    throw InputError(what + " = " + formatPoint(p) + " is outside the map, which spans " +
                     formatPoint(bounds.min()) + " to " + formatPoint(bounds.max()) +
                     "; choose a point inside it");
  }
  if (clearance < need || blocked) {
    std::ostringstream os;
    os.precision(3);
    os << what << " = " << formatPoint(p) << " is inside or touching an obstacle (nearest obstacle "
       << clearance << " m away; the vehicle needs " << need
       << " m: its radius plus one voxel); move it into free space";
    throw InputError(os.str());
  }
}

void validateQueryPoint(const PreparedScene& prepared, const Vehicle& vehicle, const Vec3& p,
                        const std::string& what) {
  const Box3 map_box = prepared.map->bounds();
  if (!map_box.contains(p) && prepared.scene.bounds.contains(p)) {
    // In the scene but not in the map: a rolling map holds a window, centred on the scene's
    // box until a sensor frame moves it (a plan inserts the known scene, no frames).
    throw InputError(what + " = " + formatPoint(p) + " is outside the map's window, which spans " +
                     formatPoint(map_box.min()) + " to " + formatPoint(map_box.max()) +
                     " of the scene's " + formatPoint(prepared.scene.bounds.min()) + " to " +
                     formatPoint(prepared.scene.bounds.max()) +
                     ": a rolling map (map.params.rolling) keeps only that window, and a plan "
                     "centres it on the scene; choose points inside it, widen "
                     "map.params.window_xy, or set map.params.rolling: false");
  }
  checkQueryPoint(prepared.map->bounds(), prepared.truth->distance(p),
                  vehicle.radius + prepared.map->resolution(), prepared.map->isInflatedOccupied(p),
                  p, what);
}

namespace {

/// runPlan after the scene: query, validation, planning, metrics.
void planInPreparedScene(const Configuration& config, const PlanInputs& inputs, PlanRun& run) {
  const auto ctx = config.context();

  const QuerySection query = QuerySection::fromParams(config.section("query"));
  if (query.randomPairs() && !(inputs.start && inputs.goal)) {
    QueryOptions options = query.pairs;
    options.count = 1;
    const auto pairs = sampleQueryPairs(run.prepared.scene, *run.prepared.truth, options);
    run.start.p = inputs.start.value_or(pairs.front().start);
    run.goal.p = inputs.goal.value_or(pairs.front().goal);
  } else {
    run.start.p = inputs.start.value_or(query.start);
    run.goal.p = inputs.goal.value_or(query.goal);
  }
  validateQueryPoint(run.prepared, ctx.vehicle, run.start.p, inputs.start ? "--start" : "query.start");
  validateQueryPoint(run.prepared, ctx.vehicle, run.goal.p, inputs.goal ? "--goal" : "query.goal");

  SequentialPlanner planner(*run.prepared.map, *run.searcher, *run.optimizer, ctx.vehicle,
                            config.plannerOptions(), componentNames(config));
  run.result = planner.plan(run.start, run.goal);
  if (run.result.trajectory) {
    run.metrics = computeMetrics(*run.result.trajectory, *run.prepared.truth, ctx.vehicle);
  }
  if (run.result.search.ok()) {
    run.search_metrics = computeMetrics(run.result.search.trajectory, *run.prepared.truth, ctx.vehicle);
  }
}

}  // namespace

namespace {

/// Builds the searcher and optimizer first, so that a bad parameter fails before any work.
PlanRun withPlanningComponents(const Configuration& config, const PluginRegistry& registry) {
  Components c = buildComponents(config, registry, Parts::kPlanning);
  PlanRun run;
  run.searcher = std::move(c.searcher);
  run.optimizer = std::move(c.optimizer);
  return run;
}

}  // namespace

PlanRun runPlan(const Configuration& config, const PluginRegistry& registry,
                const PlanInputs& inputs) {
  PlanRun run = withPlanningComponents(config, registry);
  run.prepared = prepareScene(config, registry, inputs.scene_file);
  planInPreparedScene(config, inputs, run);
  return run;
}

PlanRun runPlan(const Configuration& config, const PluginRegistry& registry, Scene scene,
                std::shared_ptr<const GroundTruth> truth, const PlanInputs& inputs) {
  PlanRun run = withPlanningComponents(config, registry);
  run.prepared = prepareScene(config, registry, std::move(scene), std::move(truth));
  planInPreparedScene(config, inputs, run);
  return run;
}

PlanRun runPlan(const Configuration& config, const PluginRegistry& registry,
                PreparedScene prepared, const PlanInputs& inputs) {
  PlanRun run = withPlanningComponents(config, registry);
  run.prepared = std::move(prepared);
  planInPreparedScene(config, inputs, run);
  return run;
}

std::string configurationJson(const Configuration& config) {
  nlohmann::json j;
  j["scene"] = toJson(config.section("scene"));
  j["vehicle"] = toJson(config.vehicleParams());
  for (const auto* c : {&config.map(), &config.searcher(), &config.optimizer()}) {
    j[toString(c->kind)] = {{"plugin", c->plugin}, {"params", toJson(c->params)}};
  }
  j["planner"] = toJson(config.planner());
  j["query"] = toJson(config.section("query"));
  return j.dump(2);
}

namespace {

/// The planner's part of report.json: what PlanResult holds.
nlohmann::json resultJson(const PlanResult& r) {
  nlohmann::json j;
  j["status"] = toString(r.status);
  j["message"] = r.message;
  j["loops"] = r.loops.size();
  j["pois"] = r.pois_from_search + r.pois_from_optimization;
  j["pois_from_search"] = r.pois_from_search;
  j["pois_from_optimization"] = r.pois_from_optimization;
  // POIs farther from their trajectory sample than the band (planner.poi_radius > band).
  std::size_t beyond = r.pois_from_search_beyond;
  for (const auto& l : r.loops) beyond += l.new_pois_beyond;
  j["pois_beyond_band"] = beyond;
  j["pois_from_search_beyond_band"] = r.pois_from_search_beyond;
  j["timing_ms"] = {{"search", r.timing.search_ms},
                    {"fit", r.timing.fit_ms},
                    {"optimize", r.timing.optimize_ms},
                    {"poi", r.timing.poi_ms},
                    {"safety", r.timing.safety_ms},
                    {"total", r.timing.total_ms}};
  j["search"] = {{"status", toString(r.search.status)},
                 {"message", r.search.message},
                 {"expanded_nodes", r.search.expanded_nodes},
                 {"generated_nodes", r.search.generated_nodes},
                 {"cost", r.search.cost}};
  nlohmann::json loops = nlohmann::json::array();
  for (const auto& l : r.loops) {
    loops.push_back({{"index", l.index},
                     {"status", toString(l.status)},
                     {"iterations", l.iterations},
                     {"new_pois", l.new_pois},
                     {"new_pois_band", l.new_pois_band},
                     {"new_pois_beyond_band", l.new_pois_beyond},
                     {"informative_samples", l.informative},
                     {"max_displacement", l.max_displacement},
                     {"converged", l.converged},
                     {"optimize_ms", l.optimize_ms},
                     {"poi_ms", l.poi_ms},
                     {"cost", {{"smoothness", l.cost.smoothness},
                               {"obstacle", l.cost.obstacle},
                               {"feasibility", l.cost.feasibility}}}});
  }
  j["loop_details"] = loops;
  j["safety"] = {{"collision_free", r.safety.collision_free},
                 {"dynamics_ok", r.safety.dynamics_ok},
                 {"reason", r.safety.reason},
                 {"retries", r.safety_retries},
                 {"time_rescaled", r.time_rescaled},
                 {"used_search_fallback", r.used_search_fallback}};
  return j;
}

}  // namespace

std::string planResultJson(const PlanResult& result) { return resultJson(result).dump(2) + "\n"; }

std::string planReportJson(const Configuration& config, const PlanRun& run) {
  nlohmann::json j = resultJson(run.result);
  j["timing_ms"]["map"] = run.prepared.map_ms;
  j["metrics"] = run.metrics ? toJson(*run.metrics) : nlohmann::json(nullptr);
  j["search_metrics"] = run.search_metrics ? toJson(*run.search_metrics) : nlohmann::json(nullptr);
  j["query"] = {{"start", {run.start.p.x(), run.start.p.y(), run.start.p.z()}},
                {"goal", {run.goal.p.x(), run.goal.p.y(), run.goal.p.z()}}};
  nlohmann::json& map = j["map"];
  forEachField(run.prepared.map->stats(), [&](const char* key, auto value) { map[key] = value; });
  j["scene"] = {{"description", run.prepared.scene.description},
                {"points", run.prepared.scene.points.size()}};
  j["plugins"] = {{"map", config.map().plugin},
                  {"searcher", config.searcher().plugin},
                  {"optimizer", config.optimizer().plugin}};
  j["config"] = nlohmann::json::parse(configurationJson(config));
  return j.dump(2) + "\n";
}

void drawPlanPicture(const std::string& png_path, const PlanRun& run) {
  const MapQueries& map = *run.prepared.map;
  const double z = map.voxelCenter(run.start.p).z();  // one voxel layer, not the boundary of two
  TopView view(map.bounds(), run.prepared.scene.description + " | " +
                                 std::string(toString(run.result.status)));
  // A map that broke its contract may throw here too: the picture goes without its slice.
  try {
    view.drawDistanceSlice(map, z);
  } catch (...) {
    spdlog::warn("plan.png: drawn without the distance slice: the map threw while drawing it");
  }
  view.drawObstacles(run.prepared.scene.points, z, 0.0, map.resolution());
  if (!run.result.pois.empty()) view.drawPois(run.result.pois);
  if (run.result.search.ok())
    view.drawSearchPath(run.result.search.trajectory.samplePositionsByArcLength(0.05));
  if (run.result.trajectory && run.result.ok())
    view.drawTrajectory(run.result.trajectory->samplePositionsByArcLength(0.05));
  view.drawStartGoal(run.start.p, run.goal.p);
  view.save(png_path);
}

void writePlanOutputs(const std::string& dir, const Configuration& config, const PlanRun& run) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FileError("cannot create output folder '" + dir + "': " + ec.message());
  const fs::path d(dir);
  if (run.result.ok() && run.result.trajectory) {
    writeTrajectoryCsv((d / "trajectory.csv").string(), *run.result.trajectory);
  } else {
    fs::remove(d / "trajectory.csv", ec);  // never leave a stale trajectory beside a failure
  }
  writeFileAtomically((d / "report.json").string(), planReportJson(config, run));
  writeFileAtomically((d / "config.yaml").string(), config.toYaml());
  const std::string png = (d / "plan.png").string();
  const std::string tmp = png + ".tmp.png";
  drawPlanPicture(tmp, run);
  fs::rename(tmp, png, ec);
  if (ec) throw FileError("cannot write '" + png + "': " + ec.message());
}

}  // namespace poiplan::experiments
