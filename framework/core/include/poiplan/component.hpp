// Common base of Map, Searcher and Optimizer: non-copyable, virtual
// destructor, and the context every plugin object is built with.
#pragma once

#include <cstdint>
#include <string>

#include "poiplan/types.hpp"

namespace poiplan {

/// What the host tells every plugin object it builds, besides its parameters.
struct PluginContext {
  Vehicle vehicle;         ///< the configuration's `vehicle` section
  std::uint64_t seed = 0;  ///< seed for any randomness (OMPL sampling, tie breaking)
};

class Component {
 public:
  Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;
  virtual ~Component();
};

}  // namespace poiplan
