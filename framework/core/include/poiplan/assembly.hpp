// Building a configuration's components: the one place where the map, searcher and
// optimizer plugins named by a configuration are made (the plan, fly and bench jobs,
// `poiplan check`, the benchmarks and library users all call it).
#pragma once

#include "poiplan/config.hpp"
#include "poiplan/plugin_registry.hpp"
#include "poiplan/sequential_planner.hpp"

namespace poiplan {

/// Which components buildComponents() makes.
enum class Parts : unsigned { kMap = 1u, kSearcher = 2u, kOptimizer = 4u, kPlanning = 6u, kAll = 7u };

/// A configuration's components; the unrequested ones are empty.
struct Components {
  PluginPtr<Map> map;
  PluginPtr<Searcher> searcher;
  PluginPtr<Optimizer> optimizer;
  ComponentNames names;  ///< for the host's contract messages (SequentialPlanner)
};

/// Makes the requested components of `config` from `registry`, each with config.context().
/// @throw PluginError when a plugin refuses its parameters or cannot be made.
Components buildComponents(const Configuration& config, const PluginRegistry& registry,
                           Parts parts = Parts::kAll);

/// The plugin names of `config`'s components.
ComponentNames componentNames(const Configuration& config);

}  // namespace poiplan
