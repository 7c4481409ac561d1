// Out-of-line destructors (key functions: they anchor vtables and type
// information in libpoiplan, so exceptions and dynamic types work across
// plugin boundaries) and the names of enums.
#include "poiplan/error.hpp"
#include "poiplan/map.hpp"
#include "poiplan/optimizer.hpp"
#include "poiplan/plugin.hpp"
#include "poiplan/searcher.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan {

Error::Error(const std::string& what) : std::runtime_error(what) {}
Error::~Error() = default;
InputError::~InputError() = default;
ConfigError::~ConfigError() = default;
ParamError::~ParamError() = default;
PluginError::~PluginError() = default;
FileError::~FileError() = default;
PlanningError::~PlanningError() = default;

Component::~Component() = default;
MapQueries::~MapQueries() = default;

void MapQueries::inflatedOccupancyBlock(const Vec3& first_W, const Vec3i& size,
                                        std::uint8_t* out) const {
  const double r = resolution();
  std::size_t n = 0;
  for (int k = 0; k < size.z(); ++k)
    for (int j = 0; j < size.y(); ++j)
      for (int i = 0; i < size.x(); ++i)
        out[n++] = isInflatedOccupied(first_W + r * Vec3(i, j, k)) ? 1 : 0;
}
MapUpdates::~MapUpdates() = default;
PoiMemory::~PoiMemory() = default;
Map::~Map() = default;
Searcher::~Searcher() = default;
Optimizer::~Optimizer() = default;
Trajectory::~Trajectory() = default;

const char* toString(Occupancy occupancy) {
  switch (occupancy) {
    case Occupancy::kUnknown: return "unknown";
    case Occupancy::kFree: return "free";
    case Occupancy::kOccupied: return "occupied";
    case Occupancy::kOutOfBounds: return "out_of_bounds";
  }
  return "?";
}

const char* toString(DistanceSource source) {
  switch (source) {
    case DistanceSource::kNone: return "none";
    case DistanceSource::kLongTerm: return "long_term";
    case DistanceSource::kBlended: return "blended";
    case DistanceSource::kShortTerm: return "short_term";
    case DistanceSource::kField: return "field";
  }
  return "?";
}

const char* toString(SearchStatus status) {
  switch (status) {
    case SearchStatus::kSuccess: return "success";
    case SearchStatus::kStartInfeasible: return "start_infeasible";
    case SearchStatus::kGoalInfeasible: return "goal_infeasible";
    case SearchStatus::kNoPath: return "no_path";
    case SearchStatus::kBudgetExceeded: return "budget_exceeded";
  }
  return "?";
}

const char* toString(OptimizeStatus status) {
  switch (status) {
    case OptimizeStatus::kConverged: return "converged";
    case OptimizeStatus::kMaxIterations: return "max_iterations";
    case OptimizeStatus::kBudgetExceeded: return "budget_exceeded";
    case OptimizeStatus::kFailed: return "failed";
  }
  return "?";
}

const char* toString(PluginKind kind) {
  switch (kind) {
    case PluginKind::kMap: return "map";
    case PluginKind::kSearcher: return "searcher";
    case PluginKind::kOptimizer: return "optimizer";
  }
  return "?";
}

}  // namespace poiplan
