// What `poiplan plugins` prints: the folders searched and the plugins found, or one plugin's
// parameter table. Here so that the command line and the Python module print the same text.
#pragma once

#include <string>

#include "poiplan/plugin_registry.hpp"

namespace poiplan::experiments {

/// The folders searched, in order, then one line per plugin (kind, name, version, library;
/// sorted by kind, stable) and one per refused library with the reason.
std::string pluginListText(const PluginRegistry& registry);

/// Plugin `name`'s header, summary, library and parameter table.
/// @throw PluginError when no plugin has that name, with a did-you-mean.
std::string pluginDescriptionText(const PluginRegistry& registry, const std::string& name);

/// The registry's plugins sorted by kind (stable: search order within a kind), as listed.
std::vector<PluginInfo> pluginsByKind(const PluginRegistry& registry);

}  // namespace poiplan::experiments
