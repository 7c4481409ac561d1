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

void CommonSearchConfig::read(const ParamSet& params) {
  d_sear = params.getDouble("d_sear");
  time_budget_ms = params.getDouble("time_budget_ms");
}

void CommonSearchConfig::validate(const std::string& owner) const {
  if (!(d_sear >= 0.0))
    throw ConfigError(owner + ": d_sear = " + fmt(d_sear) +
                      " must be >= 0 m; use 0 to reject only occupied voxels");
  if (!(time_budget_ms >= 0.0))
    throw ConfigError(owner + ": time_budget_ms = " + fmt(time_budget_ms) +
                      " must be >= 0; use 0 for no limit");
}

ParamSchema& addCommonSearchParams(ParamSchema& schema, double default_budget_ms) {
  return schema
      .addDouble("d_sear", kDefaultDSear, 0.0, 10.0, "m",
                 "clearance every sample keeps in the long-term map (0: only occupied voxels "
                 "are infeasible); clamped to the map's band width")
      .addDouble("time_budget_ms", default_budget_ms, 0.0, 1e7, "ms",
                 "wall-clock budget of one search (0: no limit besides the host's deadline)");
}

ParamSchema& addCoarseFieldParams(ParamSchema& schema, const CoarseFieldConfig& d) {
  return schema
      .addInt("obstacle_cell_voxels", d.cell_voxels, 1, 16, "",
              "cell edge of the obstacle heuristic's coarse grid, in map voxels")
      .addDouble("obstacle_margin", d.margin, 0.0, 1000.0, "m",
                 "the coarse grid covers the start/goal box grown by this on each side");
}

ParamSchema& addPoiSourceParam(ParamSchema& schema, PoiSource d) {
  return schema.addString(
      "poi_source", d == PoiSource::kPath ? "path" : "search", {"path", "search"},
      "POIs of the search: the closest obstacles along the returned path (path), or of every "
      "sample examined on the way (search: Algorithm 2 as written)");
}

PoiSource poiSource(const ParamSet& params) {
  const std::string& v = params.getString("poi_source");
  if (v == "path") return PoiSource::kPath;
  if (v == "search") return PoiSource::kSearch;
  throw ConfigError("poi_source: '" + v + "' is neither path nor search");
}

CoarseFieldConfig coarseFieldConfig(const ParamSet& p) {
  CoarseFieldConfig c;
  c.cell_voxels = static_cast<int>(p.getInt("obstacle_cell_voxels"));
  c.margin = p.getDouble("obstacle_margin");
  return c;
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
