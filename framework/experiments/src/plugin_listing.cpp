#include "poiplan/experiments/plugin_listing.hpp"

#include <algorithm>
#include <sstream>

#include "poiplan/error.hpp"
#include "poiplan/params.hpp"

namespace poiplan::experiments {

namespace {

std::string pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

}  // namespace

std::vector<PluginInfo> pluginsByKind(const PluginRegistry& registry) {
  auto plugins = registry.plugins();
  std::stable_sort(plugins.begin(), plugins.end(), [](const auto& a, const auto& b) {
    return a.descriptor.kind < b.descriptor.kind;
  });
  return plugins;
}

std::string pluginListText(const PluginRegistry& registry) {
  std::ostringstream os;
  os << "plugin folders searched, in order:\n";
  for (const auto& d : registry.searchDirs()) os << "  " << d.path << "  (" << d.origin << ")\n";
  os << "\n" << pad("KIND", 10) << pad("NAME", 18) << pad("VERSION", 9) << "LIBRARY\n";
  const auto plugins = pluginsByKind(registry);
  for (const auto& p : plugins) {
    os << pad(toString(p.descriptor.kind), 10) << pad(p.descriptor.name, 18)
       << pad(p.descriptor.version, 9) << p.library_path << "\n";
  }
  if (plugins.empty()) os << "(no plugins found; add a folder with --plugin-path)\n";
  for (const auto& r : registry.rejected()) os << "refused: " << r.reason << "\n";
  for (const auto& r : registry.shadowed()) os << "hidden: " << r.reason << "\n";
  return os.str();
}

std::string pluginDescriptionText(const PluginRegistry& registry, const std::string& name) {
  std::vector<std::string> names;
  for (const auto& p : registry.plugins()) {
    names.push_back(p.descriptor.name);
    if (p.descriptor.name != name) continue;
    const auto& d = p.descriptor;
    std::ostringstream os;
    os << d.name << " (" << toString(d.kind) << " plugin, version " << d.version << ")\n  "
       << d.summary << "\n  library: " << p.library_path << "\n\n";
    os << pad("PARAMETER", 18) << pad("TYPE", 8) << pad("DEFAULT", 16) << pad("UNIT", 7)
       << pad("RANGE", 22) << "MEANING\n";
    for (const auto& s : d.schema.specs()) {
      os << pad(s.name, 18) << pad(toString(s.type), 8) << pad(formatValue(s.default_value), 16)
         << pad(s.unit, 7) << pad(s.rangeText(), 22) << s.description << "\n";
    }
    if (d.schema.specs().empty()) os << "(no parameters)\n";
    os << "\nset one with: --set " << toString(d.kind) << ".params.NAME=VALUE\n";
    return os.str();
  }
  std::string msg = "no plugin named '" + name + "'";
  if (auto guess = didYouMean(name, names)) msg += "; did you mean '" + *guess + "'?";
  msg += "; `poiplan plugins` lists the plugins found";
  throw PluginError(msg);
}

}  // namespace poiplan::experiments
