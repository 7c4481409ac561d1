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
// The core reads vehicle, map, searcher, optimizer and planner; the other sections
// (scene, query, fly) belong to the experiments library, which registers them
// (ConfigSection; experiments/sections.hpp). Every key is checked: each section
// against its schema, each component's `params` against its plugin's schema. Errors name
// the file and line (or the --set that introduced the value), the key, the
// value, the allowed range and a did-you-mean for unknown keys.
#pragma once

#include <functional>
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

/// Schemas of the core's own sections.
const ParamSchema& vehicleSchema();
const ParamSchema& plannerSchema();

/// Where the values of a configuration came from, for the checks of a section.
class ConfigSource {
 public:
  virtual ~ConfigSource();
  /// The configuration file's name (or the source name given to parse()).
  virtual const std::string& sourceName() const = 0;
  /// True when the text or a --set gives `key` (dotted: "scene.file").
  virtual bool given(const std::string& key) const = 0;
  /// True when the value at `key` came from a --set.
  virtual bool fromOverride(const std::string& key) const = 0;
  /// "file.yaml:12" or "--set scene.file=x.pcd": where `key`'s value was written.
  virtual std::string where(const std::string& key) const = 0;
  /// @throw ConfigError "WHERE: KEY: PROBLEM".
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
};

/// A section that a library above the core owns (the experiments' scene, query and fly),
/// registered with the configuration that reads it. The core knows only its own sections:
/// vehicle, map, searcher, optimizer and planner.
struct ConfigSection {
  std::string name;
  const ParamSchema* schema = nullptr;  ///< lives as long as the program
  std::string summary;                  ///< one line, for the reference
  bool leading = false;  ///< written before the core's sections (toYaml, messages), else after
  /// After the keys are resolved: cross-key rules and path resolution. Throws ConfigError
  /// (ConfigSource::fail names the place).
  std::function<void(ParamSet& values, const ConfigSource& source)> finish;
  /// Keys toYaml() leaves out for these values (those a loader would refuse together).
  std::function<std::vector<std::string>(const ParamSet& values)> omit_in_output;
  /// When not empty, PluginContext::seed is this section's value of this (integer) key.
  std::string context_seed_key;
};

class Configuration {
 public:
  /// Reads, overrides and validates a configuration file.
  /// @throw FileError, ConfigError, PluginError.
  /// `sections`: the sections beyond the core's that the file may have.
  /// @throw FileError, ConfigError, PluginError.
  static Configuration load(const std::string& path, const std::vector<std::string>& overrides,
                            const PluginRegistry& registry,
                            const std::vector<ConfigSection>& sections = {});
  /// The same from text; `source_name` stands for the file name in messages.
  static Configuration parse(const std::string& yaml_text, const std::string& source_name,
                             const std::vector<std::string>& overrides,
                             const PluginRegistry& registry,
                             const std::vector<ConfigSection>& sections = {});

  const std::string& sourceName() const { return source_name_; }
  const ParamSet& vehicleParams() const { return vehicle_; }
  const ParamSet& planner() const { return planner_; }
  /// A registered section's values. @throw std::logic_error when `name` was not registered.
  const ParamSet& section(const std::string& name) const;
  bool hasSection(const std::string& name) const;
  const ComponentConfig& map() const { return map_; }
  const ComponentConfig& searcher() const { return searcher_; }
  const ComponentConfig& optimizer() const { return optimizer_; }

  Vehicle vehicle() const;
  PluginContext context() const;
  /// The planner section as options (PlannerOptions::fromParams).
  PlannerOptions plannerOptions() const;

  /// The fully resolved configuration (defaults filled in) as YAML, loadable again.
  std::string toYaml() const;

 private:
  std::string source_name_;
  ParamSet vehicle_, planner_;
  std::vector<ConfigSection> section_specs_;
  std::vector<ParamSet> sections_;  ///< in the order of section_specs_
  ComponentConfig map_, searcher_, optimizer_;
};

}  // namespace poiplan
