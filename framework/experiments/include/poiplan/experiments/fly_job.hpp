// `poiplan fly` (docs/flight.md): builds the scene, the plugins and the options from a
// configuration, flies the closed loop (sim/flight.hpp) and writes the outputs.
#pragma once

#include <memory>
#include <string>

#include "poiplan/config.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/sim/flight.hpp"

namespace poiplan::experiments {

using sim::FlightOptions;
using sim::FlightResult;
using sim::FlightWorld;

// ------------------------------------------------------------- `poiplan fly` ---

/// Everything one `poiplan fly` run builds and produces.
struct FlightRun {
  std::shared_ptr<const FlightWorld> world;
  PluginPtr<Map> map;
  PluginPtr<Searcher> searcher;
  PluginPtr<Optimizer> optimizer;
  FlightOptions options;
  Vec3 start{Vec3::Zero()}, goal{Vec3::Zero()};
  FlightResult result;
};

/// The `fly` section's options with the local goal's clearance the searcher needs: a searcher
/// refuses a goal closer than its clearance() to an obstacle, so a local goal keeps that plus
/// one voxel of the map's resolution. `poiplan fly` and the ROS node.
/// @throw PluginError when the searcher's clearance() is not finite and >= 0.
FlightOptions flightOptions(const Configuration& config, const Map& map, const Searcher& searcher);

/// Builds the scene, the plugins and the options from a configuration (the `fly`
/// section for the flight, query.start/goal or the first random pair) and flies.
/// Bad input throws InputError before anything flies (a start or goal outside the
/// map or closer to an obstacle than the vehicle's radius plus one voxel).
FlightRun runFlight(const Configuration& config, const PluginRegistry& registry);

/// flight.csv: header `t,x,y,z,vx,vy,vz,replans,plan_ms,map_ms,plan_cpu_ms,map_cpu_ms,`
/// `ref_x,ref_y,ref_z,yaw,clearance,event`, one row per step; the timing columns are
/// empty in steps without a replan attempt or frame.
std::string flightCsv(const FlightResult& result);
/// summary.json (docs/flight.md "Outputs").
std::string flightSummaryJson(const Configuration& config, const FlightRun& run);
/// flight.png: the final long-term map at the start's height (distance band; seen free
/// space; grey where never seen), the true obstacles, the flown path, replan points and
/// start/goal (the paper's Fig. 11).
void drawFlightPicture(const std::string& png_path, const FlightRun& run);
/// Writes flight.csv, summary.json, flight.png and config.yaml into `dir` (created).
/// @throw FileError when the folder cannot be written.
void writeFlightOutputs(const std::string& dir, const Configuration& config, const FlightRun& run);

}  // namespace poiplan::experiments
