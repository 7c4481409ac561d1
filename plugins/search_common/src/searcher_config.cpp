#include "poiplan/search_common/searcher_config.hpp"

#include <sstream>

#include "poiplan/error.hpp"
#include "poiplan/search_common/clearance.hpp"

namespace poiplan::search {
namespace {
std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
std::string fmt(const Vec3& v) {
  std::ostringstream os;
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}
}  // namespace

const ParamTable<CommonSearchConfig>& commonSearchTable() {
  static const ParamTable<CommonSearchConfig> table = [] {
    ParamTable<CommonSearchConfig> t;
    t.number("d_sear", &CommonSearchConfig::d_sear, 0.0, 10.0, "m",
             "clearance every sample keeps in the long-term map (0: only occupied voxels are "
             "infeasible); clamped to the map's band width")
        .number("time_budget_ms", &CommonSearchConfig::time_budget_ms, 0.0, 1e7, "ms",
                "wall-clock budget of one search (0: no limit besides the host's deadline)");
    return t;
  }();
  return table;
}

const ParamTable<CoarseFieldConfig>& coarseFieldTable() {
  static const ParamTable<CoarseFieldConfig> table = [] {
    ParamTable<CoarseFieldConfig> t;
    t.integer("obstacle_cell_voxels", &CoarseFieldConfig::cell_voxels, 1, 16, "",
              "cell edge of the obstacle heuristic's coarse grid, in map voxels")
        .number("obstacle_margin", &CoarseFieldConfig::margin, 0.0, 1000.0, "m",
                "the coarse grid covers the start/goal box grown by this on each side");
    return t;
  }();
  return table;
}

const ParamTable<FreePathFieldConfig>& freePathFieldTable() {
  static const ParamTable<FreePathFieldConfig> table = [] {
    ParamTable<FreePathFieldConfig> t;
    t.integer("obstacle_cell_voxels", &FreePathFieldConfig::cell_voxels, 1, 2, "",
              "cell edge of the free-path field in map voxels: 1 is the voxels' own Dijkstra "
              "(exact), 2 has 8 times fewer cells and the same connectivity")
        .number("obstacle_margin", &FreePathFieldConfig::margin, 0.0, 1000.0, "m",
                "the field covers the start/goal box grown by this on each side");
    return t;
  }();
  return table;
}

const ParamTable<TimeParameterizationConfig>& timingTable() {
  static const ParamTable<TimeParameterizationConfig> table = [] {
    ParamTable<TimeParameterizationConfig> t;
    t.number("corner_speed_ratio", &TimeParameterizationConfig::corner_speed_ratio, 0.0, 1.0, "",
             "time parameterisation: speed at a straight-through vertex as a fraction of "
             "max_vel (0 stops at every vertex)");
    return t;
  }();
  return table;
}

DynamicLimits checkedLimits(const Vehicle& vehicle, const std::string& owner) {
  if (!(vehicle.max_vel > 0.0))
    throw ConfigError(owner + ": vehicle.max_vel = " + fmt(vehicle.max_vel) +
                      " must be > 0 m/s; set vehicle.max_vel");
  if (!(vehicle.max_acc > 0.0))
    throw ConfigError(owner + ": vehicle.max_acc = " + fmt(vehicle.max_acc) +
                      " must be > 0 m/s^2; set vehicle.max_acc");
  return DynamicLimits::of(vehicle);
}

Deadline searchDeadline(const Deadline& host, double time_budget_ms) {
  return time_budget_ms > 0.0 ? host.tighten(time_budget_ms) : host;
}

SearchResult failure(SearchStatus status, std::string message) {
  SearchResult r;
  r.status = status;
  r.message = std::move(message);
  return r;
}

std::optional<SearchResult> screenEndpoints(const ClearanceChecker& checker, const State& start,
                                            const State& goal, const DynamicLimits& limits) {
  constexpr double kSlack = 1.0 + 1e-6;
  auto check = [&](const State& s, const char* which,
                   SearchStatus status) -> std::optional<SearchResult> {
    if (!s.p.allFinite() || !s.v.allFinite() || !s.a.allFinite())
      return failure(status, std::string(which) + " state is not finite");
    if (!checker.inBounds(s.p))
      return failure(status, std::string(which) + " " + fmt(s.p) + " is outside the map bounds");
    if (!checker.isFree(s.p))
      return failure(status, std::string(which) + " " + fmt(s.p) +
                                 " is in an obstacle or closer than d_sear = " +
                                 fmt(checker.dSear()) + " m to one");
    if (s.v.norm() > limits.max_vel * kSlack)
      return failure(status, std::string(which) + " speed " + fmt(s.v.norm()) +
                                 " m/s exceeds vehicle.max_vel = " + fmt(limits.max_vel));
    if (s.a.norm() > limits.max_acc * kSlack)
      return failure(status, std::string(which) + " acceleration " + fmt(s.a.norm()) +
                                 " m/s^2 exceeds vehicle.max_acc = " + fmt(limits.max_acc));
    return std::nullopt;
  };
  if (auto r = check(start, "start", SearchStatus::kStartInfeasible)) return r;
  return check(goal, "goal", SearchStatus::kGoalInfeasible);
}

}  // namespace poiplan::search
