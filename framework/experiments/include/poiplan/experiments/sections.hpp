// The configuration sections the experiments own (DESIGN.md "Configuration"): `scene`
// (what to plan in), `query` (start and goal, or random pairs) and `fly` (closed-loop
// flight). The core reads only vehicle, map, searcher, optimizer and planner; the plan,
// fly and bench jobs load configurations through these functions, which register the
// three sections with Configuration.
#pragma once

#include <string>
#include <vector>

#include "poiplan/config.hpp"
#include "poiplan/plugin_registry.hpp"

namespace poiplan::experiments {

/// scene (leading; its seed is the plugins' PluginContext::seed), query and fly.
const std::vector<ConfigSection>& configSections();

/// Configuration::load with the experiments' sections. @throw InputError.
Configuration loadConfiguration(const std::string& path, const std::vector<std::string>& overrides,
                                const PluginRegistry& registry);
/// Configuration::parse with the experiments' sections. @throw InputError.
Configuration parseConfiguration(const std::string& yaml_text, const std::string& source_name,
                                 const std::vector<std::string>& overrides,
                                 const PluginRegistry& registry);

}  // namespace poiplan::experiments
