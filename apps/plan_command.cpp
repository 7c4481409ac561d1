#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "poiplan/error.hpp"
#include "view_command.hpp"

namespace poiplan::app {

Vec3 parsePoint(const std::string& text, const std::string& flag) {
  std::string s = text;
  for (char& c : s)
    if (c == '[' || c == ']' || c == ',') c = ' ';
  std::istringstream is(s);
  Vec3 p;
  std::string rest;
  if (!(is >> p.x() >> p.y() >> p.z()) || (is >> rest) || !p.allFinite()) {
    throw InputError(flag + " '" + text + "': expected three finite numbers X,Y,Z, e.g. " + flag +
                     " -18,0,1.5");
  }
  return p;
}

int planCommand(const std::vector<std::string>& plugin_paths, const std::string& config_path,
                const std::vector<std::string>& sets, const PlanInputs& inputs,
                const std::string& out_dir, bool view) {
  PluginRegistry registry(defaultSearchDirs(plugin_paths));
  for (const auto& r : registry.rejected()) spdlog::warn("{}", r.reason);
  for (const auto& r : registry.shadowed()) spdlog::warn("{}", r.reason);
  const auto config = poiplan::experiments::loadConfiguration(config_path, sets, registry);
  const PlanRun run = runPlan(config, registry, inputs);
  writePlanOutputs(out_dir, config, run);
  if (view) writePlanView(out_dir, config, run);  // a failed plan too: it shows why

  const PlanResult& r = run.result;
  std::ostringstream os;
  os << std::fixed << std::setprecision(2);
  if (r.ok()) {
    os << "planned " << config.map().plugin << " + " << config.searcher().plugin << " + "
       << config.optimizer().plugin << ": " << r.loops.size() << " loop(s), "
       << (r.pois_from_search + r.pois_from_optimization) << " POIs, ";
    if (run.metrics)
      os << "length " << run.metrics->path_length << " m, min clearance "
         << run.metrics->min_clearance << " m, ";
    os << "planning " << r.timing.total_ms << " ms (map " << run.prepared.map_ms << " ms)";
    if (r.used_search_fallback) os << "; " << r.message;
    std::cerr << os.str() << "\nwrote " << out_dir << "/{trajectory.csv, report.json, plan.png, config.yaml}\n";
    return 0;
  }
  spdlog::error("no trajectory: {} (see {}/report.json and plan.png)", r.message, out_dir);
  return 1;
}

}  // namespace poiplan::app
