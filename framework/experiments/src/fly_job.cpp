// `poiplan fly`: a configuration's flight run end to end, and its outputs.
#include "poiplan/experiments/fly_job.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <nlohmann/json.hpp>

#include "poiplan/assembly.hpp"
#include "poiplan/error.hpp"
#include "poiplan/experiments/plan_job.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/io/trajectory_io.hpp"
#include "poiplan/plugin_contracts.hpp"
#include "poiplan/render/render.hpp"
#include "param_json.hpp"

namespace fs = std::filesystem;

namespace poiplan::experiments {

using namespace poiplan::io;
using namespace poiplan::sim;
using namespace poiplan::render;

// ------------------------------------------------------------- `poiplan fly` ---

namespace {

/// A flight's start or goal against the world's true clearance (checkQueryPoint).
void checkEndpoint(const FlightWorld& world, const Vehicle& vehicle, double resolution,
                   const Vec3& p, const std::string& what) {
  checkQueryPoint(world.scene.bounds, std::min(world.clearance(p), world.truth.distance(p)),
                  vehicle.radius + resolution, false, p, what);
}

nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nullptr;
}

using param_json::toJson;

nlohmann::json toJson(const TimingStats& s) {
  return {{"count", s.count}, {"mean", s.mean}, {"median", s.median}, {"p90", s.p90},
          {"max", s.max}};
}

/// Every replan attempt's stages (failed attempts included), wall and CPU time (docs/flight.md).
nlohmann::json replanStagesJson(const std::vector<ReplanRecord>& log) {
  struct Stage {
    const char* name;
    double PlanTiming::*wall;
    double PlanTiming::*cpu;
  };
  const Stage stages[] = {{"search", &PlanTiming::search_ms, &PlanTiming::search_cpu_ms},
                          {"fit", &PlanTiming::fit_ms, &PlanTiming::fit_cpu_ms},
                          {"optimize", &PlanTiming::optimize_ms, &PlanTiming::optimize_cpu_ms},
                          {"poi", &PlanTiming::poi_ms, &PlanTiming::poi_cpu_ms},
                          {"safety", &PlanTiming::safety_ms, &PlanTiming::safety_cpu_ms},
                          {"plan_total", &PlanTiming::total_ms, &PlanTiming::total_cpu_ms}};
  nlohmann::json j = nlohmann::json::object();
  for (const Stage& st : stages) {
    std::vector<double> wall, cpu;
    for (const auto& rec : log) {
      wall.push_back(rec.timing.*st.wall);
      cpu.push_back(rec.timing.*st.cpu);
    }
    j[st.name] = {{"wall_ms", toJson(timingStats(wall))}, {"cpu_ms", toJson(timingStats(cpu))}};
  }
  std::vector<double> wall, cpu;
  for (const auto& rec : log) {
    wall.push_back(rec.local_goal_ms);
    cpu.push_back(rec.local_goal_cpu_ms);
  }
  j["local_goal"] = {{"wall_ms", toJson(timingStats(wall))}, {"cpu_ms", toJson(timingStats(cpu))}};
  return j;
}

nlohmann::json toJson(const Vec3& p) {
  return nlohmann::json::array({p.x(), p.y(), p.z()});
}

void appendNumber(std::string& out, double v, int decimals) {
  out += std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : std::string("inf");
}

}  // namespace

FlightOptions flightOptions(const Configuration& config, const Map& map, const Searcher& searcher) {
  FlightOptions options = FlightOptions::fromParams(config.section("fly"));
  const std::string name = "searcher '" + config.searcher().plugin + "'";
  double clearance = 0.0;
  try {
    clearance = searcher.clearance();
  } catch (...) {
    throw PluginError(name + " threw in clearance(): " + contracts::describeCurrentException());
  }
  if (!std::isfinite(clearance) || clearance < 0.0)
    throw PluginError(name + " declares the clearance " + formatValue(ParamValue(clearance)) +
                      " m; it must be finite and >= 0 (0: none)");
  if (clearance > 0.0) options.loop.local_goal_clearance = clearance + map.resolution();
  return options;
}

FlightRun runFlight(const Configuration& config, const PluginRegistry& registry) {
  FlightRun run;
  const auto ctx = config.context();
  const Vehicle vehicle = ctx.vehicle;
  // Build every plugin first: a bad parameter fails before any work is done.
  Components components = buildComponents(config, registry);
  run.map = std::move(components.map);
  run.searcher = std::move(components.searcher);
  run.optimizer = std::move(components.optimizer);
  const double resolution = run.map->resolution();
  run.options = flightOptions(config, *run.map, *run.searcher);

  run.world = std::make_shared<FlightWorld>(makeScene(config.section("scene"), config.section("query")));
  const FlightWorld& world = *run.world;
  const QuerySection query = QuerySection::fromParams(config.section("query"));
  if (query.randomPairs()) {
    QueryOptions q = query.pairs;
    q.count = 1;
    const auto pairs = sampleQueryPairs(world.scene, world.truth, q);
    run.start = pairs.front().start;
    run.goal = pairs.front().goal;
  } else {
    run.start = query.start;
    run.goal = query.goal;
  }
  checkEndpoint(world, vehicle, resolution, run.start, "query.start");
  checkEndpoint(world, vehicle, resolution, run.goal, "query.goal");

  FlightSimulator sim(*run.map, *run.searcher, *run.optimizer, vehicle,
                      config.plannerOptions(), run.options,
                      {config.map().plugin, config.searcher().plugin, config.optimizer().plugin});
  run.result = sim.fly(run.world, run.start, run.goal);
  return run;
}

std::string flightCsv(const FlightResult& r) {
  std::string out =
      "t,x,y,z,vx,vy,vz,replans,plan_ms,map_ms,plan_cpu_ms,map_cpu_ms,ref_x,ref_y,ref_z,yaw,"
      "clearance,event\n";
  out.reserve(out.size() + r.samples.size() * 140);
  for (const FlightSample& s : r.samples) {
    appendNumber(out, s.t, 6);
    for (const Vec3* v : {&s.p, &s.v})
      for (int i = 0; i < 3; ++i) {
        out += ',';
        appendNumber(out, (*v)[i], 6);
      }
    out += ',' + std::to_string(s.replans) + ',';
    if (s.plan_ms >= 0.0) appendNumber(out, s.plan_ms, 4);
    out += ',';
    if (s.map_ms >= 0.0) appendNumber(out, s.map_ms, 4);
    out += ',';
    if (s.plan_ms >= 0.0) appendNumber(out, s.plan_cpu_ms, 4);
    out += ',';
    if (s.map_ms >= 0.0) appendNumber(out, s.map_cpu_ms, 4);
    for (int i = 0; i < 3; ++i) {
      out += ',';
      appendNumber(out, s.reference.p[i], 6);
    }
    out += ',';
    appendNumber(out, s.yaw, 6);
    out += ',';
    appendNumber(out, s.clearance, 6);
    out += ',' + s.event + '\n';
  }
  return out;
}

std::string flightSummaryJson(const Configuration& config, const FlightRun& run) {
  const FlightResult& r = run.result;
  std::vector<double> plan_ms, plan_cpu_ms, map_ms, map_cpu_ms, cast_ms;
  std::map<std::string, std::size_t> reasons;
  for (const auto& rec : r.replan_log) {
    plan_ms.push_back(rec.plan_ms);
    plan_cpu_ms.push_back(rec.plan_cpu_ms);
    ++reasons[toString(rec.reason)];
  }
  for (const auto& f : r.frames) {
    map_ms.push_back(f.update_ms);
    map_cpu_ms.push_back(f.update_cpu_ms);
    cast_ms.push_back(f.cast_ms);
  }
  nlohmann::json j;
  j["success"] = r.success();
  j["status"] = toString(r.status);
  j["reason"] = r.reason;
  j["flight_time"] = r.flight_time;
  j["path_length"] = r.path_length;
  j["min_clearance"] = finiteOrNull(r.min_clearance);
  j["clearance_reference"] = r.clearance_reference;
  j["collisions"] = r.collisions;
  j["collision_time"] = r.collision_time;
  j["final_goal_distance"] = r.final_goal_distance;
  j["max_speed"] = r.max_speed;
  j["max_acc"] = r.max_acc;
  j["max_reference_speed"] = r.max_reference_speed;
  j["max_reference_acc"] = r.max_reference_acc;
  j["max_yaw_rate"] = r.max_yaw_rate;
  j["ground_strikes"] = r.ground_strikes;
  j["min_altitude"] = r.min_altitude;
  j["samples_outside_workspace"] = r.samples_outside_workspace;
  j["samples"] = r.samples.size();
  j["replans"] = r.replans;
  j["failed_replans"] = r.failed_replans;
  j["brakes"] = r.brakes;
  j["escapes"] = r.escapes;
  std::size_t fallbacks = 0, kept = 0;
  for (const auto& rec : r.replan_log) {
    fallbacks += rec.used_search_fallback ? 1 : 0;
    kept += rec.kept_current ? 1 : 0;
  }
  j["search_fallbacks"] = fallbacks;
  j["kept_current"] = kept;
  j["replan_attempts_by_reason"] = reasons;
  j["continuity"] = {{"max_position_jump", r.max_position_jump},
                     {"max_velocity_jump", r.max_velocity_jump}};
  nlohmann::json log = nlohmann::json::array();
  for (const auto& rec : r.replan_log) {
    nlohmann::json e = {{"t", rec.t},
                        {"reason", toString(rec.reason)},
                        {"success", rec.success},
                        {"plan_ms", rec.plan_ms},
                        {"plan_cpu_ms", rec.plan_cpu_ms},
                        {"start", toJson(rec.start.p)},
                        {"speed", rec.start.v.norm()},
                        {"local_goal", toJson(rec.local_goal)},
                        {"local_goal_moved", rec.local_goal_moved},
                        {"pois", rec.pois}};
    if (!rec.success) e["message"] = rec.message;
    if (rec.braked) e["braked"] = true;
    if (rec.escaped) e["escaped"] = true;
    if (rec.used_search_fallback) e["used_search_fallback"] = true;
    if (rec.kept_current) e["kept_current"] = true;
    log.push_back(e);
  }
  j["replan_log"] = log;
  j["planning_ms"] = toJson(timingStats(plan_ms));
  j["replan_stages"] = replanStagesJson(r.replan_log);
  {
    // The map update per frame split as the map reports it: raycasting and the distance
    // layer's upkeep, and how many voxels changed (the upkeep should follow them).
    std::vector<double> occupancy, distance, changed, per_change, moves, memory;
    for (const auto& f : r.frames) {
      occupancy.push_back(f.occupancy_ms);
      distance.push_back(f.distance_ms);
      if (f.move_ms > 0.0) moves.push_back(f.move_ms);
      memory.push_back(static_cast<double>(f.memory_bytes) / (1024.0 * 1024.0));
      changed.push_back(static_cast<double>(f.changed_voxels));
      if (f.changed_voxels > 0)
        per_change.push_back(1e3 * f.distance_ms / static_cast<double>(f.changed_voxels));
    }
    j["map_update_stages"] = {{"occupancy_ms", toJson(timingStats(occupancy))},
                              {"distance_ms", toJson(timingStats(distance))},
                              {"changed_voxels", toJson(timingStats(changed))},
                              {"distance_us_per_changed_voxel", toJson(timingStats(per_change))},
                              // A rolling map's window moves (frames that moved it) and the
                              // map's memory over the flight (flat for a rolling map).
                              {"window_move_ms", toJson(timingStats(moves))},
                              {"memory_mb", toJson(timingStats(memory))}};
  }
  j["map_update_ms"] = toJson(timingStats(map_ms));
  j["planning_cpu_ms"] = toJson(timingStats(plan_cpu_ms));
  j["map_update_cpu_ms"] = toJson(timingStats(map_cpu_ms));
  j["sensor_cast_ms"] = toJson(timingStats(cast_ms));
  j["frames"] = r.frames.size();
  j["sensor"] = r.sensor;
  j["start"] = toJson(r.start);
  j["goal"] = toJson(r.goal);
  j["scene"] = {{"description", run.world->scene.description},
                {"raycast", run.world->raycast.usesPrimitives() ? "primitives" : "voxels"}};
  nlohmann::json& map = j["map"];
  forEachField(run.map->stats(), [&](const char* key, auto value) { map[key] = value; });
  map["bounds_min"] = toJson(Vec3(run.map->bounds().min()));
  map["bounds_max"] = toJson(Vec3(run.map->bounds().max()));
  j["plugins"] = {{"map", config.map().plugin},
                  {"searcher", config.searcher().plugin},
                  {"optimizer", config.optimizer().plugin}};
  nlohmann::json c = nlohmann::json::parse(configurationJson(config));
  c["fly"] = toJson(config.section("fly"));
  j["config"] = c;
  return j.dump(2) + "\n";
}

void drawFlightPicture(const std::string& png_path, const FlightRun& run) {
  const MapQueries& map = *run.map;
  const FlightResult& r = run.result;
  const double z = run.start.z();
  // The scene's description up to its point count (the title must fit the picture).
  std::string scene = run.world->scene.description;
  if (const auto cut = scene.find(';', scene.find(';') + 1); cut != std::string::npos)
    scene.resize(cut);
  const std::string verdict =
      r.success() ? "reached the goal"
                  : std::string(toString(r.status)) + (r.collisions ? ", collided" : "");
  // The scene's box: a rolling map holds only the window around the vehicle's last position.
  const Box3 world = run.world->scene.bounds;
  TopView view(world, fmt::format("{} | {} | {:.1f} s, {:.1f} m", scene, verdict,
                                         r.flight_time, r.path_length));
  // The long-term map, as in Fig. 11: its distance band, free space seen beyond the band
  // at the top of the scale, and grey ("no value") where the sensor never looked.
  const double band =
      std::isfinite(map.bandWidth()) && map.bandWidth() > 0.0 ? map.bandWidth() : 2.0;
  view.drawField(
      [&map, band](const Vec3& p) -> std::optional<double> {
        const DistanceResult d = map.longTermDistance(p);
        if (d.valid) return std::min(d.distance, band);
        const Occupancy o = map.occupancy(p);
        if (o == Occupancy::kUnknown || o == Occupancy::kOutOfBounds) return std::nullopt;
        return band;
      },
      z, 0.0, band, map.resolution(), fmt::format("distance [m] at z = {:g} m", z),
      ColourRamp::kDistance);
  view.drawObstacles(run.world->scene.points, z, 0.0, run.world->scene.resolution);
  PointList path;
  path.reserve(r.samples.size());
  for (const auto& s : r.samples) path.push_back(s.p);
  view.drawPath(path, Rgb{0.10, 0.75, 0.25}, "flown path", 2.5);
  // Replan points as small crosses of a fixed size on screen, over the path.
  const Box3& b = world;
  const double arm = 5.0 * std::max(b.sizes().x(), b.sizes().y()) / 800.0;
  std::size_t ok = 0, failed = 0;
  for (const auto& rec : r.replan_log) (rec.success ? ok : failed) += 1;
  const std::string ok_label = fmt::format("replans ({})", ok);
  const std::string failed_label = fmt::format("failed replans ({})", failed);
  // On a long flight the crosses would hide the path: a successful replan within two arms of
  // the last one drawn is left out (failed ones are always drawn; the legend counts all).
  std::optional<Vec3> last_drawn;
  for (const auto& rec : r.replan_log) {
    const Vec3& c = rec.start.p;
    if (rec.success) {
      if (last_drawn && (c - *last_drawn).head<2>().norm() < 4.0 * arm) continue;
      last_drawn = c;
    }
    const Rgb colour = rec.success ? Rgb{0.85, 0.10, 0.75} : Rgb{1.0, 0.55, 0.0};
    const std::string& label = rec.success ? ok_label : failed_label;
    view.drawPath({c + Vec3(-arm, -arm, 0), c + Vec3(arm, arm, 0)}, colour, label, 1.5);
    view.drawPath({c + Vec3(-arm, arm, 0), c + Vec3(arm, -arm, 0)}, colour, label, 1.5);
  }
  view.drawStartGoal(run.start, run.goal);
  view.save(png_path);
}

void writeFlightOutputs(const std::string& dir, const Configuration& config, const FlightRun& run) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FileError("cannot create output folder '" + dir + "': " + ec.message());
  const fs::path d(dir);
  writeFileAtomically((d / "flight.csv").string(), flightCsv(run.result));
  writeFileAtomically((d / "summary.json").string(), flightSummaryJson(config, run));
  writeFileAtomically((d / "config.yaml").string(), config.toYaml());
  const std::string png = (d / "flight.png").string();
  const std::string tmp = png + ".tmp.png";
  drawFlightPicture(tmp, run);
  fs::rename(tmp, png, ec);
  if (ec) throw FileError("cannot write '" + png + "': " + ec.message());
}

}  // namespace poiplan::experiments
