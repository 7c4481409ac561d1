// Browser views of a run (docs/view.md): one self-contained view.html per run folder that
// opens from disk with no server and no network.
//
// The plan and flight pages are 3-D scenes drawn with three.js r111 as Debian's libjs-three
// installs it (read at run time and inlined into the page; nothing of three.js is in this
// repository); the bench page is plain SVG. Each page embeds its data as JSON, sets
// `window.poiplanReady = {kind, counts...}` once drawn (the browser test waits for it) and
// reports script errors on the page and the console.
//
//   PlanViewData data;                                  // filled by the caller
//   data.scene_points = subsample(scene.points, data.point_budget);
//   data.occupied_voxels = occupiedVoxelsNear(map, scene.points, path, 3.0);
//   io::writeFileAtomically("out/plan/view.html", planViewHtml(data, loadThreeJs()));
//
// Thread safety: the functions are pure (loadThreeJs reads files); call them from any thread.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "poiplan/map.hpp"
#include "poiplan/types.hpp"

namespace poiplan::render {

/// three.js and its OrbitControls, as text to inline into a page.
struct ThreeJsSources {
  std::string dir;             ///< where they were read from
  std::string three;           ///< build/three.min.js
  std::string orbit_controls;  ///< examples/js/controls/OrbitControls.js
  std::string revision;        ///< REVISION of three.js ("111" on Debian 12)
};

/// Where loadThreeJs() looks: $POIPLAN_THREE_JS_DIR when set, else Debian's folder.
inline constexpr const char* kThreeJsDir = "/usr/share/javascript/three";

/// Reads three.min.js and OrbitControls.js. @throw FileError naming the files and the package
/// to install (libjs-three) when they are missing.
ThreeJsSources loadThreeJs();

/// Extra lines for a page's information panel: (label, value).
using Facts = std::vector<std::pair<std::string, std::string>>;

/// One sample of a planned trajectory, as the page shows it on a click.
struct ViewSample {
  double t = 0.0;
  Vec3 p{Vec3::Zero()}, v{Vec3::Zero()}, a{Vec3::Zero()};
  double clearance = 0.0;  ///< [m] true distance to the nearest obstacle (NaN: unknown)
};

/// map.distance() on a horizontal grid: the optional slice of the plan page.
struct DistanceSlice {
  double z = 0.0;          ///< [m] height of the slice
  double cell = 0.1;       ///< [m] cell size
  double min_x = 0.0, min_y = 0.0;
  int nx = 0, ny = 0;
  double max_distance = 2.0;   ///< [m] where the colour saturates (the band)
  std::vector<float> values;   ///< nx * ny, row-major from (min_x, min_y); NaN where invalid
};

/// What the plan page draws (everything in the world frame).
struct PlanViewData {
  std::string title;
  Box3 bounds;
  PointList scene_points;                ///< sub-sampled already (subsample)
  std::size_t scene_points_total = 0;    ///< before sub-sampling
  PointList occupied_voxels;             ///< voxel centres of the map near the path
  double voxel_size = 0.1;               ///< [m]
  double voxel_radius = 0.0;             ///< [m] how near the path occupied_voxels are
  std::optional<DistanceSlice> slice;
  PointList pois;
  std::vector<bool> poi_beyond_band;     ///< per POI: farther than the band from the paths
  PointList search_path;
  std::vector<ViewSample> samples;       ///< the trajectory, every 0.01 s (trajectory.csv)
  Vec3 start{Vec3::Zero()}, goal{Vec3::Zero()};
  Facts facts;
};

/// One control step of a flight (flight.csv's row).
struct FlightViewSample {
  double t = 0.0;
  Vec3 p{Vec3::Zero()}, v{Vec3::Zero()}, reference{Vec3::Zero()};
  double yaw = 0.0;        ///< [rad]
  double clearance = 0.0;  ///< [m] true
};

/// One replan attempt (summary.json's replan_log entry).
struct FlightViewReplan {
  double t = 0.0;
  Vec3 p{Vec3::Zero()};    ///< the reference state the plan started from
  bool success = false;
  std::string event;       ///< "replan:timer", "replan_failed:...;brake_along_path", ...
  std::string message;     ///< the planner's, when it failed
};

/// The sensor's field of view, drawn as a cone (a frustum) at the vehicle.
struct SensorCone {
  bool lidar = false;
  double fov_horizontal_deg = 87.0;
  double elevation_min_deg = -29.0, elevation_max_deg = 29.0;
  double range = 5.0;  ///< [m]
};

/// What the flight page draws.
struct FlightViewData {
  std::string title;
  Box3 bounds;
  PointList map_voxels;               ///< occupied voxel centres of the final map (sub-sampled)
  std::size_t map_voxels_total = 0;   ///< before sub-sampling
  double voxel_size = 0.1;
  PointList scene_points;             ///< the true obstacles (sub-sampled), for context
  std::size_t scene_points_total = 0;
  std::vector<FlightViewSample> samples;
  std::vector<FlightViewReplan> replans;
  Vec3 start{Vec3::Zero()}, goal{Vec3::Zero()};
  SensorCone cone;
  Facts facts;
};

/// What the bench page draws: trials.csv as written by `poiplan bench`.
struct BenchViewData {
  std::string title;
  std::string trials_csv;
  Facts facts;
};

/// The pages. @throw std::invalid_argument when data do not fit (a POI flag per POI, a
/// bounds box that is empty).
std::string planViewHtml(const PlanViewData& data, const ThreeJsSources& three);
std::string flightViewHtml(const FlightViewData& data, const ThreeJsSources& three);
std::string benchViewHtml(const BenchViewData& data);

/// Every k-th point, k = ceil(size / budget), so that at most `budget` remain (in order).
PointList subsample(const PointList& points, std::size_t budget);

/// The centres of the voxels holding `points_W` that `map` says are occupied and that lie
/// within `radius` [m] of the polyline `path_W` (all of them when the path is empty), each once.
PointList occupiedVoxelsNear(const MapQueries& map, const PointList& points_W, const PointList& path_W,
                             double radius);

/// map.distance() on cells of `cell` [m] over the map's x-y extent at height z.
DistanceSlice distanceSlice(const MapQueries& map, double z, double cell, double max_distance);

}  // namespace poiplan::render
