#include "poiplan/experiments/sections.hpp"

#include <filesystem>

#include "poiplan/error.hpp"

#include "poiplan/sim/flight.hpp"
#include "poiplan/sim/scene.hpp"

namespace fs = std::filesystem;

namespace poiplan::experiments {

namespace {

/// scene.file and scene.generator written in the same place is ambiguous (a --set scene.file
/// on top of a generated scene is a clear request to plan in the file instead); a relative
/// scene.file written in a configuration file is relative to that file.
void finishScene(ParamSet& scene, const ConfigSource& source) {
  const std::string file = scene.getString("file");
  if (source.given("scene.file") && source.given("scene.generator") && !file.empty() &&
      source.fromOverride("scene.file") == source.fromOverride("scene.generator"))
    source.fail("scene.file", "both 'scene.file' and 'scene.generator' are given; keep one of them");
  try {
    (void)sim::sceneFileBounds(scene);
  } catch (const ConfigError& e) {
    source.fail("scene.bounds_max", e.what());
  }
  if (!file.empty() && fs::path(file).is_relative() && !source.fromOverride("scene.file")) {
    std::error_code ec;
    if (fs::exists(source.sourceName(), ec))
      scene.set("file", (fs::absolute(source.sourceName()).parent_path() / file)
                            .lexically_normal()
                            .string());
  }
}

/// Only the keys of the scene's kind: a file scene written with a generator would not load
/// again, and the other kind's keys are ignored anyway.
std::vector<std::string> sceneKeysNotUsed(const ParamSet& scene) {
  if (!scene.getString("file").empty()) return {"generator", "density", "size", "seed"};
  return {"file", "margin", "bounds_min", "bounds_max"};
}

}  // namespace

const std::vector<ConfigSection>& configSections() {
  static const std::vector<ConfigSection> sections = [] {
    ConfigSection scene;
    scene.name = "scene";
    scene.schema = &sim::sceneSchema();
    scene.summary = "what to plan in: a generated scene or a point-cloud file";
    scene.leading = true;
    scene.finish = finishScene;
    scene.omit_in_output = sceneKeysNotUsed;
    scene.context_seed_key = "seed";
    ConfigSection query;
    query.name = "query";
    query.schema = &sim::querySchema();
    query.summary = "start and goal, or random pairs";
    ConfigSection fly;
    fly.name = "fly";
    fly.schema = &sim::flySchema();
    fly.summary = "closed-loop flight (`poiplan fly`)";
    // The words and numbers the schema's types let through but the options cannot take.
    fly.finish = [](ParamSet& values, const ConfigSource& source) {
      for (const auto& [key, value] : values.values())
        if (auto problem = sim::FlightOptions::problemWith(key, value))
          source.fail("fly." + key, "= '" + formatValue(value) + "' " + *problem);
    };
    return std::vector<ConfigSection>{scene, query, fly};
  }();
  return sections;
}

Configuration loadConfiguration(const std::string& path, const std::vector<std::string>& overrides,
                                const PluginRegistry& registry) {
  return Configuration::load(path, overrides, registry, configSections());
}

Configuration parseConfiguration(const std::string& yaml_text, const std::string& source_name,
                                 const std::vector<std::string>& overrides,
                                 const PluginRegistry& registry) {
  return Configuration::parse(yaml_text, source_name, overrides, registry, configSections());
}

}  // namespace poiplan::experiments
