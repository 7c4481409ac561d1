// OMPL's geometric planners behind the Searcher interface.
//
// Planning happens in a RealVectorStateSpace(3) over the map bounds. A state
// is valid when search::ClearanceChecker says its position is free (inside the
// bounds, not inflated-occupied, at least d_sear in the long-term map); motions
// are checked by OMPL's discrete validator at half a voxel. The planner
// (RRTConnect, RRTstar, InformedRRTstar or BITstar, with the path-length
// objective) runs until it has a solution (RRTConnect) or until max_iterations
// evaluations of the termination condition (about one per planner iteration)
// or the time budget, whichever comes first. The path is simplified by OMPL's
// PathSimplifier and then shortcut and time-parameterised like the grid
// searchers' (search_common). POIs: the closest occupied voxels along the final
// path, sampled every half voxel.
//
// Determinism: OMPL seeds every RNG instance from one process-wide seed
// generator. Each search calls ompl::RNG::setSeed(seed) before it creates the
// setup, planner and simplifier, so the same seed gives the same result when
// the iteration limit, not the clock, ends planning. Two threads planning with
// OMPL at the same time break this (the seed generator is global).
// Logging: OMPL's messages go to the host's logger (poiplan/log.hpp) at debug level while a
// searcher lives.
#pragma once

#include <cstdint>
#include <string>

#include "poiplan/search_common/searcher_config.hpp"
#include "poiplan/search_common/time_parameterization.hpp"
#include "poiplan/searcher.hpp"

namespace poiplan::ompl_planners {

struct OmplConfig {
  search::CommonSearchConfig common{search::kDefaultDSear, 200.0};
  std::string planner = "RRTConnect";   ///< RRTConnect, RRTstar, InformedRRTstar, BITstar
  std::int64_t max_iterations = 5000;    ///< evaluations of the termination condition
  double range = 0.0;                    ///< [m] extension length of the RRTs; 0 = OMPL's default
  bool simplify = true;                  ///< run OMPL's PathSimplifier on the solution
  search::TimeParameterizationConfig timing;

  static OmplConfig fromParams(const ParamSet& params);
  void validate(const std::string& owner) const;
};

ParamSchema omplSchema();

/// The planners this plugin offers, as `planner` accepts them.
const std::vector<std::string>& omplPlannerNames();

class OmplSearch {
 public:
  OmplSearch(OmplConfig config, const PluginContext& context);
  ~OmplSearch();
  OmplSearch(const OmplSearch&) = delete;
  OmplSearch& operator=(const OmplSearch&) = delete;
  SearchResult search(const MapQueries& map, const State& start, const State& goal,
                      const Deadline& deadline);
  const OmplConfig& config() const { return config_; }

 private:
  OmplConfig config_;
  search::DynamicLimits limits_;
  std::uint32_t seed_;
};

}  // namespace poiplan::ompl_planners
