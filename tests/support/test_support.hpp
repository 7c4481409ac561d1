// Helpers shared by the test executables.
#pragma once

#include <memory>
#include <string>

#include "poiplan/plugin_registry.hpp"

namespace poiplan::test {

/// A registry over the test plugins only (no environment, no build tree plugins).
inline std::unique_ptr<PluginRegistry> testRegistry() {
  return std::make_unique<PluginRegistry>(
      std::vector<SearchDir>{{POIPLAN_TEST_PLUGIN_DIR, "test"}});
}

/// A registry over the bundled plugins of the build tree only.
inline std::unique_ptr<PluginRegistry> bundledRegistry() {
  return std::make_unique<PluginRegistry>(
      std::vector<SearchDir>{{POIPLAN_BUILD_PLUGIN_DIR, "build tree"}});
}

}  // namespace poiplan::test
