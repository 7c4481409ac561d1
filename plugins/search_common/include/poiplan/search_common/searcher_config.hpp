// Parameters every searcher shares, declared once so that the names, defaults
// and meanings agree across plugins (DESIGN.md "Configuration").
#pragma once

#include <optional>
#include <string>

#include "poiplan/deadline.hpp"
#include "poiplan/param_table.hpp"
#include "poiplan/params.hpp"
#include "poiplan/search_common/clearance.hpp"
#include "poiplan/search_common/coarse_distance_field.hpp"
#include "poiplan/search_common/dynamic_limits.hpp"
#include "poiplan/search_common/free_path_field.hpp"
#include "poiplan/search_common/time_parameterization.hpp"
#include "poiplan/searcher.hpp"

namespace poiplan::search {

/// Default clearance: the paper's d_sear (§4.1.2).
inline constexpr double kDefaultDSear = 0.2;

/// The common part of every searcher's Config; each searcher's struct sets its own budget.
struct CommonSearchConfig {
  double d_sear = kDefaultDSear;   ///< [m] clearance every sample keeps in the long-term map
  double time_budget_ms = 100.0;   ///< [ms] wall-clock budget of one search; 0 = no limit
};
/// d_sear and time_budget_ms (param_table.hpp): include() it in a searcher's table.
const ParamTable<CommonSearchConfig>& commonSearchTable();

/// Where a searcher takes its POIs from (`poi_source`): the closest obstacles along the path it
/// returns (`path`: the obstacles that shape the chosen trajectory), or those of every sample it
/// examined on its way (`search`: Algorithm 2 as written, thousands in a wall's face).
enum class PoiSource { kPath, kSearch };
/// Binds `poi_source` to `member` of a searcher's Config.
template <class Config>
ParamTable<Config>& bindPoiSource(ParamTable<Config>& table, PoiSource Config::*member) {
  return table.choice(
      "poi_source", member, {{"path", PoiSource::kPath}, {"search", PoiSource::kSearch}},
      "POIs of the search: the closest obstacles along the returned path (path), or of every "
      "sample examined on the way (search: Algorithm 2 as written)");
}

/// The obstacle heuristic's coarse grid: `obstacle_cell_voxels` and `obstacle_margin`.
const ParamTable<CoarseFieldConfig>& coarseFieldTable();
/// The free-path field (hybrid A*'s obstacle heuristic): `obstacle_cell_voxels` (1 or 2) and
/// `obstacle_margin`.
const ParamTable<FreePathFieldConfig>& freePathFieldTable();
/// The grid and sampling searchers' time parameterisation: `corner_speed_ratio`.
const ParamTable<TimeParameterizationConfig>& timingTable();

/// The vehicle limits, checked: @throw ConfigError naming vehicle.max_vel / vehicle.max_acc.
DynamicLimits checkedLimits(const Vehicle& vehicle, const std::string& owner);

/// The earlier of the host's deadline and the searcher's own budget.
Deadline searchDeadline(const Deadline& host, double time_budget_ms);

/// A failed result with a status and message.
SearchResult failure(SearchStatus status, std::string message);

/// Start/goal screening shared by all searchers: bounds, clearance and dynamic limits of the
/// two states. Returns a failed result, or nothing when both are acceptable.
std::optional<SearchResult> screenEndpoints(const ClearanceChecker& checker, const State& start,
                                            const State& goal, const DynamicLimits& limits);

}  // namespace poiplan::search
