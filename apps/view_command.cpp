// `poiplan view DIR` and --view: gathers a run's data for the pages of render/html_view.hpp.
#include "view_command.hpp"

#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "poiplan/error.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/io/trajectory_io.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/render/html_view.hpp"

namespace fs = std::filesystem;

namespace poiplan::app {

using namespace poiplan::experiments;

namespace {

std::string fixed(double x, int decimals) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << x;
  return os.str();
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot read '" + path.string() + "'");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// Lines of a CSV file after its header (no field holds a line break in the files read here).
std::size_t csvRows(const fs::path& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty();
  return n > 0 ? n - 1 : 0;
}

void writePage(const std::string& dir, const std::string& html, const std::string& what) {
  const fs::path path = fs::path(dir) / "view.html";
  io::writeFileAtomically(path.string(), html);
  std::cerr << "wrote " << path.string() << " (" << what << ", "
            << fixed(static_cast<double>(html.size()) / 1e6, 1)
            << " MB): open it in a browser\n";
}

/// Shortest distance from p to the polyline.
double polylineDistance(const Vec3& p, const PointList& line) {
  if (line.empty()) return std::numeric_limits<double>::infinity();
  double best = (p - line.front()).squaredNorm();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec3 ab = line[i + 1] - line[i];
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((p - line[i]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (line[i] + s * ab - p).squaredNorm());
  }
  return std::sqrt(best);
}

std::string plugins(const Configuration& config) {
  return config.map().plugin + " + " + config.searcher().plugin + " + " + config.optimizer().plugin;
}

}  // namespace

void writePlanView(const std::string& dir, const Configuration& config, const PlanRun& run) {
  const auto three = render::loadThreeJs();  // first: a missing package fails before any work
  const MapQueries& map = *run.prepared.map;
  const Scene& scene = run.prepared.scene;
  const PlanResult& r = run.result;
  render::PlanViewData d;
  d.title = scene.description + " | " + toString(r.status);
  d.bounds = map.bounds();
  d.scene_points = render::subsample(scene.points, kPlanPointBudget);
  d.scene_points_total = scene.points.size();
  d.voxel_size = map.resolution();
  d.voxel_radius = kVoxelRadius;
  const bool planned = r.trajectory && r.ok();
  PointList path;
  if (planned) path = r.trajectory->samplePositionsByArcLength(0.1);
  if (r.search.ok()) d.search_path = r.search.trajectory.samplePositionsByArcLength(0.1);
  // No path at all (the search failed): no voxels, rather than every one of the map.
  const PointList& near_path = path.empty() ? d.search_path : path;
  if (near_path.size() >= 2)
    d.occupied_voxels = render::occupiedVoxelsNear(map, scene.points, near_path, kVoxelRadius);
  const double band = map.bandWidth();
  const double slice_range = std::isfinite(band) && band > 0.0 ? band : 2.0;
  try {
    d.slice = render::distanceSlice(map, map.voxelCenter(run.start.p).z(),
                                    std::max(map.resolution(), 0.1), slice_range);
  } catch (const std::exception& e) {
    spdlog::warn("view.html: drawn without the distance slice: the map threw ({})", e.what());
  }
  // A POI is the closest obstacle of a sample of the search path or of a loop's trajectory;
  // the intermediate trajectories are not kept, so "within the band" is measured to the
  // nearer of the search path and the returned trajectory.
  d.pois = r.pois;
  for (const auto& p : r.pois)
    d.poi_beyond_band.push_back(std::min(polylineDistance(p, path),
                                         polylineDistance(p, d.search_path)) > band);
  if (planned) {
    for (const auto& s : r.trajectory->sampleEvery(io::kTrajectoryCsvStep)) {
      render::ViewSample v;
      v.t = s.t;
      v.p = s.p;
      v.v = s.v;
      v.a = s.a;
      v.clearance = run.prepared.truth ? run.prepared.truth->distance(s.p)
                                       : std::numeric_limits<double>::quiet_NaN();
      d.samples.push_back(v);
    }
  }
  d.start = run.start.p;
  d.goal = run.goal.p;
  d.facts = {{"status", toString(r.status)},
             {"plugins", plugins(config)},
             {"loops", std::to_string(r.loops.size())},
             {"POIs", std::to_string(r.pois.size()) + " (band " + fixed(band, 2) + " m)"},
             {"planning", fixed(r.timing.total_ms, 1) + " ms"}};
  if (!r.message.empty()) d.facts.emplace_back("message", r.message);
  if (run.metrics) {
    d.facts.emplace_back("length", fixed(run.metrics->path_length, 2) + " m");
    d.facts.emplace_back("min clearance", fixed(run.metrics->min_clearance, 2) + " m");
  }
  d.facts.emplace_back("scene points", std::to_string(scene.points.size()) + " (page: at most " +
                                           std::to_string(kPlanPointBudget) + ")");
  d.facts.emplace_back("three.js", "r" + three.revision + " (" + three.dir + ")");
  writePage(dir, render::planViewHtml(d, three), "plan");
}

void writeFlightView(const std::string& dir, const Configuration& config, const FlightRun& run) {
  const auto three = render::loadThreeJs();
  const FlightResult& r = run.result;
  const Scene& scene = run.world->scene;
  render::FlightViewData d;
  d.title = scene.description + " | flight " + (r.success() ? "reached the goal" : r.reason);
  d.bounds = scene.bounds;
  const PointList all = render::occupiedVoxelsNear(*run.map, scene.points, {}, 0.0);
  d.map_voxels = render::subsample(all, kFlightVoxelBudget);
  d.map_voxels_total = all.size();
  d.voxel_size = run.map->resolution();
  d.scene_points = render::subsample(scene.points, kFlightPointBudget);
  d.scene_points_total = scene.points.size();
  for (const auto& s : r.samples) {
    render::FlightViewSample v;
    v.t = s.t;
    v.p = s.p;
    v.v = s.v;
    v.reference = s.reference.p;
    v.yaw = s.yaw;
    v.clearance = s.clearance;
    d.samples.push_back(v);
  }
  for (const auto& rec : r.replan_log) {
    render::FlightViewReplan v;
    v.t = rec.t;
    v.p = rec.start.p;
    v.success = rec.success;
    v.event = rec.event.empty() ? std::string(toString(rec.reason)) : rec.event;
    v.message = rec.message;
    d.replans.push_back(v);
  }
  d.start = run.start;
  d.goal = run.goal;
  const auto& o = run.options;
  d.cone.lidar = o.sensor == sim::SensorKind::kLidar;
  if (d.cone.lidar) {
    d.cone.fov_horizontal_deg = o.lidar.fov_horizontal_deg;
    d.cone.elevation_min_deg = o.lidar.elevation_min_deg;
    d.cone.elevation_max_deg = o.lidar.elevation_max_deg;
    d.cone.range = o.lidar.max_range;
  } else {
    d.cone.fov_horizontal_deg = o.camera.fov_horizontal_deg;
    d.cone.elevation_min_deg = -o.camera.fov_vertical_deg / 2.0;
    d.cone.elevation_max_deg = o.camera.fov_vertical_deg / 2.0;
    d.cone.range = o.camera.max_range;
  }
  d.facts = {{"status", std::string(sim::toString(r.status)) + (r.success() ? "" : ": " + r.reason)},
             {"plugins", plugins(config)},
             {"sensor", r.sensor},
             {"flight time", fixed(r.flight_time, 2) + " s"},
             {"path length", fixed(r.path_length, 2) + " m"},
             {"min clearance", fixed(r.min_clearance, 2) + " m"},
             {"replans", std::to_string(r.replans) + " (" + std::to_string(r.failed_replans) +
                             " failed, " + std::to_string(r.brakes) + " brakes)"},
             {"final map", std::to_string(all.size()) +
                               " occupied voxels at the scene's obstacles (page: at most " +
                               std::to_string(kFlightVoxelBudget) + ")"},
             {"three.js", "r" + three.revision + " (" + three.dir + ")"}};
  writePage(dir, render::flightViewHtml(d, three), "flight");
}

void writeBenchView(const std::string& dir) {
  const fs::path d(dir);
  render::BenchViewData data;
  data.trials_csv = readFile(d / "trials.csv");
  std::string name = fs::path(dir).filename().string();
  if (name.empty()) name = fs::path(dir).parent_path().filename().string();
  if (fs::exists(d / "bench.json")) {
    try {
      const auto j = nlohmann::json::parse(readFile(d / "bench.json"));
      name = j.value("name", name);
    } catch (const nlohmann::json::exception&) {
      // the name is only a title: keep the folder's
    }
  }
  data.title = "bench " + name;
  data.facts = {{"trials.csv", std::to_string(csvRows(d / "trials.csv")) + " rows"},
                {"folder", dir}};
  writePage(dir, render::benchViewHtml(data), "bench");
}

int viewCommand(const std::vector<std::string>& plugin_paths, const std::string& dir,
                const std::string& scene_file) {
  const fs::path d(dir);
  if (!fs::is_directory(d))
    throw FileError("poiplan view '" + dir + "': no such folder; give the --out folder of a "
                    "plan, fly or bench run");
  if (fs::exists(d / "trials.csv")) {
    writeBenchView(dir);
    return 0;
  }
  const bool flight = fs::exists(d / "flight.csv");
  if (!flight && !fs::exists(d / "report.json"))
    throw FileError("poiplan view '" + dir + "': the folder has no report.json (plan), "
                    "flight.csv (fly) or trials.csv (bench); give the --out folder of such a run");
  if (!fs::exists(d / "config.yaml"))
    throw FileError("poiplan view '" + dir + "': no config.yaml to run the " +
                    (flight ? "flight" : "plan") + " again from (the map and the POIs are not "
                    "in the run's files); write the page with --view when running");
  PluginRegistry registry(defaultSearchDirs(plugin_paths));
  for (const auto& rej : registry.rejected()) spdlog::warn("{}", rej.reason);
  for (const auto& rej : registry.shadowed()) spdlog::warn("{}", rej.reason);
  const auto config = loadConfiguration((d / "config.yaml").string(), {}, registry);
  std::cerr << "poiplan view: running the " << (flight ? "flight" : "plan") << " of "
            << (d / "config.yaml").string() << " again (the map and POIs are not in the files)\n";
  if (flight) {
    const FlightRun run = runFlight(config, registry);
    const std::size_t rows = csvRows(d / "flight.csv");
    if (rows != run.result.samples.size())
      spdlog::warn("the flight flown again has {} steps, {} has {}: replanning with a time budget "
                   "depends on the machine's speed; the page shows the new flight",
                   run.result.samples.size(), (d / "flight.csv").string(), rows);
    writeFlightView(dir, config, run);
    return 0;
  }
  PlanInputs inputs;
  inputs.scene_file = scene_file;
  try {
    const auto report = nlohmann::json::parse(readFile(d / "report.json"));
    const auto& q = report.at("query");
    inputs.start = Vec3(q.at("start")[0], q.at("start")[1], q.at("start")[2]);
    inputs.goal = Vec3(q.at("goal")[0], q.at("goal")[1], q.at("goal")[2]);
  } catch (const nlohmann::json::exception& e) {
    throw FileError("'" + (d / "report.json").string() + "': no query start and goal (" +
                    e.what() + "); is it a report.json of poiplan plan?");
  }
  const PlanRun run = runPlan(config, registry, inputs);
  if (fs::exists(d / "trajectory.csv") && run.result.trajectory && run.result.ok()) {
    const auto before = io::readTrajectoryCsv((d / "trajectory.csv").string());
    const auto now = run.result.trajectory->sampleEvery(io::kTrajectoryCsvStep);
    double worst = before.size() == now.size() ? 0.0 : std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < std::min(before.size(), now.size()); ++i)
      worst = std::max(worst, (before[i].p - now[i].p).norm());
    if (worst > 1e-3)
      spdlog::warn("the plan made again differs from {} ({} samples against {}, largest gap {} m): "
                   "planning with a time budget depends on the machine's speed; the page shows "
                   "the new plan", (d / "trajectory.csv").string(), now.size(), before.size(),
                   worst);
  } else if (fs::exists(d / "trajectory.csv") != (run.result.trajectory && run.result.ok())) {
    spdlog::warn("the plan made again {} where the run's files {}", run.result.ok() ? "succeeded" : "failed",
                 fs::exists(d / "trajectory.csv") ? "hold a trajectory" : "hold none");
  }
  writePlanView(dir, config, run);
  return 0;
}

}  // namespace poiplan::app
