#include "poiplan/assembly.hpp"

namespace poiplan {

namespace {

bool has(Parts parts, Parts part) {
  return (static_cast<unsigned>(parts) & static_cast<unsigned>(part)) != 0;
}

}  // namespace

ComponentNames componentNames(const Configuration& config) {
  ComponentNames names;
  names.map = config.map().plugin;
  names.searcher = config.searcher().plugin;
  names.optimizer = config.optimizer().plugin;
  return names;
}

Components buildComponents(const Configuration& config, const PluginRegistry& registry,
                           Parts parts) {
  const PluginContext ctx = config.context();
  Components c;
  c.names = componentNames(config);
  if (has(parts, Parts::kMap)) c.map = registry.makeMap(config.map().plugin, config.map().params, ctx);
  if (has(parts, Parts::kSearcher))
    c.searcher = registry.makeSearcher(config.searcher().plugin, config.searcher().params, ctx);
  if (has(parts, Parts::kOptimizer))
    c.optimizer = registry.makeOptimizer(config.optimizer().plugin, config.optimizer().params, ctx);
  return c;
}

}  // namespace poiplan
