// The YAML configuration that assembles a planner (DESIGN.md "Configuration").
//
//   scene:     {generator: forest, density: medium, size: [40, 40, 5], seed: 7}
//   vehicle:   {max_vel: 3.0, max_acc: 2.0, radius: 0.15}
//   map:       {plugin: heuristic_map, params: {resolution: 0.1, d_map: 0.5}}
//   searcher:  {plugin: hybrid_astar,  params: {d_sear: 0.2}}
//   optimizer: {plugin: nlopt_lbfgs,   params: {d_opt: 1.0}}
//   planner:   {max_loops: 8}
//   query:     {start: [-18, 0, 1.5], goal: [18, 0, 1.5]}
//
// Every key is checked: the framework's own sections against the schemas
// below, each component's `params` against its plugin's schema. Errors name
// the file and line (or the --set that introduced the value), the key, the
// value, the allowed range and a did-you-mean for unknown keys.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "poiplan/params.hpp"
#include "poiplan/plugin.hpp"
#include "poiplan/sequential_planner.hpp"

namespace poiplan {

class PluginRegistry;

/// A `--set key.path=value` override; the value is parsed as YAML ("0.5", "[1, 2, 3]").
struct ConfigOverride {
  std::vector<std::string> path;
  std::string value;
  std::string text;  ///< as given, for messages
};
/// @throw ConfigError when `text` is not of the form `a.b.c=value`.
ConfigOverride parseOverride(const std::string& text);

/// One plugin-backed section: which plugin, and its resolved parameters.
struct ComponentConfig {
  PluginKind kind = PluginKind::kMap;
  std::string plugin;
  ParamSet params;
};

/// Schemas of the framework's own sections.
const ParamSchema& sceneSchema();
const ParamSchema& vehicleSchema();
const ParamSchema& plannerSchema();
const ParamSchema& querySchema();
/// The `fly` section (closed-loop flight, flight.hpp); defined in flight.cpp.
const ParamSchema& flySchema();

class Configuration {
 public:
  /// Reads, overrides and validates a configuration file.
  /// @throw FileError, ConfigError, PluginError.
  static Configuration load(const std::string& path, const std::vector<std::string>& overrides,
                            const PluginRegistry& registry);
  /// The same from text; `source_name` stands for the file name in messages.
  static Configuration parse(const std::string& yaml_text, const std::string& source_name,
                             const std::vector<std::string>& overrides,
                             const PluginRegistry& registry);

  const std::string& sourceName() const { return source_name_; }
  const ParamSet& scene() const { return scene_; }
  const ParamSet& vehicleParams() const { return vehicle_; }
  const ParamSet& planner() const { return planner_; }
  const ParamSet& query() const { return query_; }
  const ParamSet& fly() const { return fly_; }
  const ComponentConfig& map() const { return map_; }
  const ComponentConfig& searcher() const { return searcher_; }
  const ComponentConfig& optimizer() const { return optimizer_; }

  Vehicle vehicle() const;
  PluginContext context() const;
  /// The planner section as options, poi_radius resolved against the optimizer's d_opt.
  PlannerOptions plannerOptions() const;

  /// The fully resolved configuration (defaults filled in) as YAML, loadable again.
  std::string toYaml() const;

 private:
  std::string source_name_;
  ParamSet scene_, vehicle_, planner_, query_, fly_;
  ComponentConfig map_, searcher_, optimizer_;
};

}  // namespace poiplan
