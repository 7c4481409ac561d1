#include "fly_command.hpp"

#include <spdlog/spdlog.h>

#include <iomanip>
#include <iostream>
#include <sstream>

#include "poiplan/config.hpp"
#include "poiplan/experiments/fly_job.hpp"
#include "poiplan/experiments/sections.hpp"
#include "poiplan/plugin_registry.hpp"
#include "view_command.hpp"

namespace poiplan::app {

using namespace poiplan::sim;
using namespace poiplan::experiments;

int flyCommand(const std::vector<std::string>& plugin_paths, const std::string& config_path,
               const std::vector<std::string>& sets, const std::string& out_dir, bool view) {
  PluginRegistry registry(defaultSearchDirs(plugin_paths));
  for (const auto& r : registry.rejected()) spdlog::warn("{}", r.reason);
  for (const auto& r : registry.shadowed()) spdlog::warn("{}", r.reason);
  const auto config = poiplan::experiments::loadConfiguration(config_path, sets, registry);
  const FlightRun run = runFlight(config, registry);
  writeFlightOutputs(out_dir, config, run);
  if (view) writeFlightView(out_dir, config, run);

  const FlightResult& r = run.result;
  std::vector<double> plan_ms, map_ms;
  for (const auto& rec : r.replan_log) plan_ms.push_back(rec.plan_ms);
  for (const auto& f : r.frames) map_ms.push_back(f.update_ms);
  const TimingStats plan = timingStats(plan_ms), update = timingStats(map_ms);
  std::ostringstream os;
  os << std::fixed << std::setprecision(2) << r.flight_time << " s, " << r.path_length
     << " m, min clearance " << r.min_clearance << " m, " << r.replans << " replans ("
     << r.failed_replans << " failed, " << r.brakes << " brakes), planning median " << plan.median
     << " ms (max " << plan.max << "), map update median " << update.median << " ms (max "
     << update.max << ") over " << r.frames.size() << " frames";
  if (r.success()) {
    std::cerr << "flew " << config.map().plugin << " + " << config.searcher().plugin << " + "
              << config.optimizer().plugin << " with a " << r.sensor << ": reached the goal in "
              << os.str() << "\nwrote " << out_dir
              << "/{flight.csv, summary.json, flight.png, config.yaml}\n";
    return 0;
  }
  spdlog::error("flight failed: {} ({}; see {}/summary.json and flight.png)", r.reason, os.str(),
                out_dir);
  return 1;
}

}  // namespace poiplan::app
