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

}  // namespace poiplan::test
