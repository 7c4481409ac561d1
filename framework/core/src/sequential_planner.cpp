#include "poiplan/sequential_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <unordered_set>

#include "poiplan/bspline_fit.hpp"
#include "poiplan/cpu_clock.hpp"
#include "poiplan/deadline.hpp"
#include "poiplan/error.hpp"
#include "poiplan/plugin_contracts.hpp"
#include "poiplan/retime.hpp"
#include "closest_chain.hpp"

namespace poiplan {

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kSearchFailed:
      return "search_failed";
    case PlanStatus::kUnsafe:
      return "unsafe";
    case PlanStatus::kPluginContract:
      return "plugin_contract";
  }
  return "?";
}

namespace {
/// `value` as a finite number, written whole; nothing otherwise.
std::optional<double> finiteNumber(const std::string& value) {
  char* end = nullptr;
  const double x = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(x))
    return std::nullopt;
  return x;
}
}  // namespace

double parsePoiRadius(const std::string& value, double d_opt) {
  if (value == "band") return 0.0;
  if (value == "d_opt") {
    if (!(d_opt > 0.0))
      throw ConfigError("= d_opt, but the optimizer declares no d_opt > 0; give the radius in "
                        "metres, or 'band'");
    return d_opt;
  }
  const std::optional<double> r = finiteNumber(value);
  if (!r || *r < 0.0 || *r > 100.0)
    throw ConfigError("= '" + value +
                      "' is not allowed: one of band (the paper's rule), d_opt (the "
                      "optimizer's clearance target), or metres in [0, 100]");
  return *r;
}

double parsePreferredZ(const std::string& value) {
  if (value == "none") return std::numeric_limits<double>::quiet_NaN();
  const std::optional<double> metres = finiteNumber(value);
  if (!metres)
    throw ConfigError("= '" + value +
                      "' is not allowed: 'none' (no preferred altitude) or metres (world z)");
  return *metres;
}

PlannerOptions PlannerOptions::fromParams(const ParamSet& p, double d_opt) {
  PlannerOptions o;
  o.poi_radius = p.getString("poi_radius");
  o.d_opt = d_opt;
  try {
    (void)parsePoiRadius(o.poi_radius, d_opt);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("planner.poi_radius: ") + e.what());
  }
  o.poi_tolerance = p.getDouble("poi_tolerance");
  o.poi_corridor = p.getDouble("poi_corridor");
  o.poi_search_samples = p.getBool("poi_search_samples");
  o.max_loops = static_cast<int>(p.getInt("max_loops"));
  o.converge_tolerance = p.getDouble("converge_tolerance");
  o.time_budget_ms = p.getDouble("time_budget_ms");
  o.control_point_spacing = p.getDouble("control_point_spacing");
  o.safety_retries = static_cast<int>(p.getInt("safety_retries"));
  o.obstacle_weight_growth = p.getDouble("obstacle_weight_growth");
  o.workspace_bounds = p.getBool("workspace_bounds");
  o.z_min = p.getDouble("z_min");
  o.z_max = p.getDouble("z_max");
  try {
    o.preferred_z = parsePreferredZ(p.getString("preferred_z"));
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("planner.preferred_z: ") + e.what());
  }
  o.height_weight = p.getDouble("height_weight");
  o.safety.check_body = p.getBool("check_body");
  return o;
}

double PlannerOptions::resolvedPoiRadius() const {
  if (poi_radius == "d_opt" && !(d_opt > 0.0)) return 0.0;
  return parsePoiRadius(poi_radius, d_opt);
}

Box3 SequentialPlanner::workspaceBox(const Box3& map_bounds, const Vehicle& vehicle,
                                     const PlannerOptions& options) {
  Vec3 lo = map_bounds.min() + Vec3::Constant(vehicle.radius);
  Vec3 hi = map_bounds.max() - Vec3::Constant(vehicle.radius);
  lo.z() = std::max(lo.z(), options.z_min);
  hi.z() = std::min(hi.z(), options.z_max);
  for (int k = 0; k < 3; ++k) {
    if (lo[k] <= hi[k]) continue;
    // Nothing left on this axis: the middle of what the map and the limits allow,
    // or of the map alone when the limits miss it.
    double a = map_bounds.min()[k], b = map_bounds.max()[k];
    if (k == 2 && std::max(a, options.z_min) <= std::min(b, options.z_max)) {
      a = std::max(a, options.z_min);
      b = std::min(b, options.z_max);
    }
    lo[k] = hi[k] = 0.5 * (a + b);
  }
  return Box3(lo, hi);
}

SequentialPlanner::SequentialPlanner(Map& map, Searcher& searcher, Optimizer& optimizer,
                                     const Vehicle& vehicle, PlannerOptions options,
                                     ComponentNames names)
    : map_(map),
      searcher_(searcher),
      optimizer_(optimizer),
      vehicle_(vehicle),
      options_(std::move(options)),
      names_(std::move(names)),
      poi_radius_(options_.resolvedPoiRadius()) {}

namespace {
/// The map as the searcher sees it when the planner keeps a workspace (planner.workspace_bounds):
/// everything outside the box is out of bounds and blocked, and the bounds are the box grown to
/// the inner map's voxel faces, so that a searcher's own grid stays aligned with the map's.
/// Every searcher honours its map's bounds, so each one, a third party's too, keeps the
/// workspace without knowing of it.
class WorkspaceMap final : public Map {
 public:
  WorkspaceMap(const Map& inner, const Box3& box) : inner_(inner), box_(box) {
    const Box3 b = inner.bounds();
    const double h = 0.5 * inner.resolution();
    const Vec3 lo = inner.voxelCenter(box.min().cwiseMax(b.min())) - Vec3::Constant(h);
    const Vec3 hi = inner.voxelCenter(box.max().cwiseMin(b.max())) + Vec3::Constant(h);
    bounds_ = Box3(lo.cwiseMax(b.min()), hi.cwiseMin(b.max()));
  }
  void reset(const Box3&) override { blocked(); }
  void insertFrame(const SensorFrame&) override { blocked(); }
  void insertObstacles(const PointList&) override { blocked(); }
  Occupancy occupancy(const Vec3& p) const override {
    return box_.contains(p) ? inner_.occupancy(p) : Occupancy::kOutOfBounds;
  }
  bool isInflatedOccupied(const Vec3& p) const override {
    return !box_.contains(p) || inner_.isInflatedOccupied(p);
  }
  DistanceResult distance(const Vec3& p) const override { return inner_.distance(p); }
  DistanceResult longTermDistance(const Vec3& p) const override {
    return inner_.longTermDistance(p);
  }
  std::optional<Vec3> closestObstacle(const Vec3& p) const override {
    return inner_.closestObstacle(p);
  }
  std::optional<Vec3> closestObstacleWithin(const Vec3& p, double r) const override {
    return inner_.closestObstacleWithin(p, r);
  }
  bool keepsPois() const override { return inner_.keepsPois(); }
  double resolution() const override { return inner_.resolution(); }
  Box3 bounds() const override { return bounds_; }
  Vec3 voxelCenter(const Vec3& p) const override { return inner_.voxelCenter(p); }
  double bandWidth() const override { return inner_.bandWidth(); }
  MapStats stats() const override { return inner_.stats(); }

 private:
  [[noreturn]] static void blocked() {
    throw std::logic_error("a searcher may not change the map it searches");
  }
  const Map& inner_;
  Box3 box_, bounds_;
};

/// Wall clock and the calling thread's CPU time since construction or reset().
class StageClock {
 public:
  StageClock() { reset(); }
  void reset() {
    wall_.reset();
    cpu0_ = threadCpuMs();
  }
  double elapsedMs() const { return wall_.elapsedMs(); }
  double elapsedCpuMs() const { return threadCpuMs() - cpu0_; }

 private:
  Stopwatch wall_;
  double cpu0_ = 0.0;
};

/// What an exception of any type says, for a message that names the plugin.
std::string describeCurrentException() {
  try {
    throw;
  } catch (const std::exception& e) {
    return std::string("an exception: ") + e.what();
  } catch (...) {
    return "an exception of a type that is not std::exception";
  }
}
}  // namespace

std::optional<OptimizeResult> SequentialPlanner::optimizeChecked(const BSplineTrajectory& input,
                                                                 const OptimizeRequest& request,
                                                                 PlanResult* result) {
  const std::string who = "optimizer '" + names_.optimizer + "'";
  const double budget_ms = request.deadline.remainingMs();
  const Stopwatch sw;
  std::string broken;
  std::optional<OptimizeResult> out;
  try {
    const contracts::PluginCallScope scope(who + " in optimize()");
    out = optimizer_.optimize(map_, input, request);
  } catch (...) {
    broken = "threw " + describeCurrentException();
  }
  if (broken.empty()) broken = contracts::checkOptimizeResult(*out, input);
  if (broken.empty()) broken = contracts::checkPunctuality(sw.elapsedMs(), budget_ms);
  if (broken.empty()) return out;
  result->status = PlanStatus::kPluginContract;
  result->message = who + " broke its contract: " + broken;
  return std::nullopt;
}

namespace {
/// How much further than asked the chains of exposeObstacles query the map [m]: the next
/// points within this of a point with nothing near are answered without a query
/// (closest_chain.hpp). Measured in docs/performance.md (issue 23).
constexpr double kChainMargin = 0.0;
}  // namespace

SequentialPlanner::Exposed SequentialPlanner::exposeObstacles(const Map& map,
                                                              const Trajectory& traj,
                                                              double spacing, double radius,
                                                              double tolerance, double corridor) {
  Exposed out;
  const double width = map.bandWidth();
  const auto keep = [&](const Vec3& c, const Vec3& from) {
    ((c - from).norm() <= width ? out.band : out.beyond).push_back(c);
  };
  const double r = std::isfinite(width) ? std::max(radius, width) : radius;
  const PointList samples = traj.samplePositionsByArcLength(spacing);
  // The host checks every answer it uses (plugin_contracts.hpp); the first breach ends the scan.
  const double slack = 0.87 * map.resolution() + 1e-9;
  const Box3 bounds = map.bounds();
  const auto breach = [&](std::string broken) {
    if (out.broken.empty()) out.broken = std::move(broken);
  };
  // Each chain of nearby points (the samples, and the corridor points on each side) asks the
  // map less often and within smaller radii than one query per point, with the same answers
  // (closest_chain.hpp). The host checks what the map answered, within what it was asked.
  detail::ClosestChain along(kChainMargin);
  const auto ask = [&](detail::ClosestChain& chain, const Vec3& q) {
    detail::ClosestChain::Asked asked;
    const auto c = chain.within(map, q, r, &asked);
    if (asked.map)
      breach(contracts::checkClosestObstacle(asked.answer, q, asked.radius, slack, bounds));
    return c;
  };
  for (const Vec3& p : samples) {
    std::optional<Vec3> c;
    if (radius > 0.0) {
      c = ask(along, p);
    } else {
      c = map.closestObstacle(p);
      // closestObstacle() answers where the map knows it (the band, or everywhere for a full
      // field): only its finiteness and the map's bounds are checked.
      breach(contracts::checkClosestObstacle(c, p, std::numeric_limits<double>::infinity(), slack,
                                             bounds));
    }
    if (!out.broken.empty()) return out;
    if (!c) continue;
    const double d = (*c - p).norm();
    keep(*c, p);
    const DistanceResult known = map.distance(p);
    breach(contracts::checkDistance(known, p));
    if (!out.broken.empty()) return out;
    if (!known.valid || known.distance > d + tolerance) ++out.informative;
  }
  // The corridor: points `corridor` to the four sides of every third sample also contribute
  // their closest obstacles, those the optimizer will push the trajectory toward. Without
  // them each loop's move exposes the next ones, and the loop runs on (docs/results-poi.md).
  if (radius > 0.0 && corridor > 0.0) {
    detail::ClosestChain side[4] = {detail::ClosestChain(kChainMargin),
                                    detail::ClosestChain(kChainMargin),
                                    detail::ClosestChain(kChainMargin),
                                    detail::ClosestChain(kChainMargin)};
    for (std::size_t i = 0; i < samples.size(); i += 3) {
      const Vec3 t = (samples[std::min(i + 1, samples.size() - 1)] - samples[i > 0 ? i - 1 : 0]);
      if (t.norm() < 1e-9) continue;
      const Vec3 u = t.normalized();
      Vec3 n1 = u.cross(Vec3::UnitZ());
      if (n1.norm() < 1e-6) n1 = u.cross(Vec3::UnitX());
      n1.normalize();
      const Vec3 n2 = u.cross(n1);
      const Vec3 offsets[4] = {n1, -n1, n2, -n2};
      for (int k = 0; k < 4; ++k) {
        const Vec3 q = samples[i] + corridor * offsets[k];
        const Occupancy o = map.occupancy(q);
        if (o == Occupancy::kOccupied || o == Occupancy::kOutOfBounds) {
          side[k].forget();
          continue;
        }
        const auto c = ask(side[k], q);
        if (!out.broken.empty()) return out;
        if (c) keep(*c, samples[i]);
      }
    }
  }
  return out;
}

namespace {
/// The voxel centres offered to the map, each once (POIs are voxels).
class UniqueVoxels {
 public:
  explicit UniqueVoxels(const Map& map) : map_(map), origin_(map.bounds().min()) {}
  void add(const PointList& points, PointList* out) {
    const double r = map_.resolution();
    for (const Vec3& p : points) {
      const Vec3 c = map_.voxelCenter(p);
      const Eigen::Array3d k = ((c - origin_) / r).array().floor();
      const auto key =
          (static_cast<std::int64_t>(k.x()) * 1000003 + static_cast<std::int64_t>(k.y())) *
              1000003 +
          static_cast<std::int64_t>(k.z());
      if (seen_.insert(key).second) out->push_back(c);
    }
  }

 private:
  const Map& map_;
  Vec3 origin_;
  std::unordered_set<std::int64_t> seen_;
};

bool atRest(const State& s) {
  return s.v.norm() < 1e-9 && s.a.norm() < 1e-9;
}

/// Stretches time so that the sampled limits hold; only for rest-to-rest
/// trajectories, whose boundary states a uniform time scaling leaves unchanged.
BSplineTrajectory stretchTime(const BSplineTrajectory& traj, const SafetyReport& report,
                              const Vehicle& vehicle) {
  const double ratio = std::max(
      {1.0, report.max_speed / vehicle.max_vel, std::sqrt(report.max_acc / vehicle.max_acc)});
  return BSplineTrajectory(traj.controlPoints(), traj.knotInterval() * ratio * 1.01);
}
}  // namespace

namespace {
/// Largest distance between corresponding control points [m]; infinite when the two
/// trajectories do not have the same control points.
double maxDisplacement(const BSplineTrajectory& a, const BSplineTrajectory& b) {
  const PointList& p = a.controlPoints();
  const PointList& q = b.controlPoints();
  if (p.size() != q.size()) return std::numeric_limits<double>::infinity();
  double d = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) d = std::max(d, (p[i] - q[i]).norm());
  return d;
}
}  // namespace

PlanResult SequentialPlanner::plan(const State& start, const State& goal, const Deadline& host) {
  PlanResult result;
  const StageClock total;
  const auto finishTiming = [&] {
    result.timing.total_ms = total.elapsedMs();
    result.timing.total_cpu_ms = total.elapsedCpuMs();
  };
  const Deadline deadline = host.tighten(options_.time_budget_ms);
  // Every map call the host makes: an exception or an answer that breaks the map's contract
  // (plugin_contracts.hpp) ends the plan with kPluginContract, naming the map.
  const auto mapBroke = [&](const std::function<std::string()>& call) {
    std::string broken;
    try {
      const contracts::PluginCallScope scope("map '" + names_.map + "'");
      broken = call();
    } catch (...) {
      broken = "threw " + describeCurrentException();
    }
    if (broken.empty()) return false;
    result.status = PlanStatus::kPluginContract;
    result.message = "map '" + names_.map + "' broke its contract: " + broken;
    finishTiming();
    return true;
  };
  // The box every trajectory of this plan stays in: the search's (WorkspaceMap), the
  // optimizer's control points, and the safety check's samples. It is widened to hold the
  // start and the goal, which the caller chose (a flight's reference may stray a little).
  std::optional<Box3> workspace;
  SafetyOptions safety = options_.safety;
  if (options_.workspace_bounds) {
    workspace = workspaceBox(map_.bounds(), vehicle_, options_);
    workspace->extend(start.p);
    workspace->extend(goal.p);
    safety.workspace = workspace;
  }
  if (mapBroke([&] {
        std::string broken = contracts::checkDistance(map_.distance(start.p), start.p);
        return broken.empty() ? contracts::checkDistance(map_.distance(goal.p), goal.p) : broken;
      }))
    return result;

  // 1. Search: the initial trajectory and the first POIs. What the searcher returns is
  //    checked before anything uses it (plugin_contracts.hpp).
  {
    const double budget_ms = deadline.remainingMs();
    std::string broken;
    try {
      const contracts::PluginCallScope scope("searcher '" + names_.searcher + "' in search()");
      if (workspace) {
        const WorkspaceMap view(map_, *workspace);
        result.search = searcher_.search(view, start, goal, deadline);
      } else {
        result.search = searcher_.search(map_, start, goal, deadline);
      }
    } catch (...) {
      broken = "threw " + describeCurrentException();
    }
    if (broken.empty() && result.search.ok())
      broken = contracts::checkSearchResult(result.search, start, goal);
    if (broken.empty()) broken = contracts::checkPunctuality(total.elapsedMs(), budget_ms);
    if (!broken.empty()) {
      result.search.trajectory = PolyTrajectory();  // not to be drawn or judged
      result.status = PlanStatus::kPluginContract;
      result.message = "searcher '" + names_.searcher + "' broke its contract: " + broken;
      finishTiming();
      result.timing.search_ms = result.timing.total_ms;
      result.timing.search_cpu_ms = result.timing.total_cpu_ms;
      return result;
    }
  }
  result.timing.search_ms = result.search.time_ms > 0.0 ? result.search.time_ms : total.elapsedMs();
  result.timing.search_cpu_ms = total.elapsedCpuMs();
  if (!result.search.ok()) {
    result.status = PlanStatus::kSearchFailed;
    result.message = std::string("search failed (") + toString(result.search.status) + ")" +
                     (result.search.message.empty() ? "" : ": " + result.search.message);
    finishTiming();
    return result;
  }
  StageClock sw;
  UniqueVoxels offered(map_);
  offered.add(result.search.pois, &result.pois);
  if (mapBroke([&] {
        result.pois_from_search = map_.addPois(result.search.pois);
        return std::string();
      }))
    return result;
  // The extended rule: the search trajectory's samples also learn their closest obstacles
  // out to poi_radius, so the first optimisation already sees those beyond the band.
  const bool extended = poi_radius_ > 0.0 && map_.keepsPois();
  // The paper samples every voxel. Out to a radius, neighbouring samples mostly share their
  // closest obstacle, and each query costs more: every second voxel (measured in
  // docs/performance.md, "Planner").
  const double poi_spacing = map_.resolution() * (extended ? 2.0 : 1.0);
  if (extended && options_.poi_search_samples &&
      mapBroke([&] {
        const Exposed e = exposeObstacles(map_, result.search.trajectory, poi_spacing,
                                          poi_radius_, options_.poi_tolerance,
                                          options_.poi_corridor);
        if (!e.broken.empty()) return e.broken;
        offered.add(e.band, &result.pois);
        offered.add(e.beyond, &result.pois);
        result.pois_from_search += map_.addPois(e.band);
        result.pois_from_search_beyond = map_.addPois(e.beyond);
        result.pois_from_search += result.pois_from_search_beyond;
        return std::string();
      }))
    return result;
  result.timing.poi_ms += sw.elapsedMs();
  result.timing.poi_cpu_ms += sw.elapsedCpuMs();

  // 2. Fit the optimizer's B-spline; knots spaced for the target control point spacing.
  sw.reset();
  const auto& st = result.search.trajectory;
  // Its length by chords 0.01 s apart (2 cm at 2 m/s; a chord is shorter than its arc by a
  // fraction (c / R)^2 / 24, below 10^-4 here).
  const double length = std::max(1e-3, [&] {
    double l = 0.0;
    Vec3 prev = st.sample(0.0).p;
    const double T = st.duration();
    const int n = std::max(1, static_cast<int>(std::ceil(T / 0.01)));
    for (int k = 1; k <= n; ++k) {
      const Vec3 p = st.sample(T * k / n).p;
      l += (p - prev).norm();
      prev = p;
    }
    return l;
  }());
  const double knot = std::max(0.02, st.duration() * options_.control_point_spacing / length);
  BSplineTrajectory current = fitBSpline(st, knot);
  result.initial = std::make_shared<BSplineTrajectory>(current);
  result.timing.fit_ms = sw.elapsedMs();
  result.timing.fit_cpu_ms = sw.elapsedCpuMs();

  // 3. Refinement loop: optimise until the result exposes no new POI, or until an
  //    optimisation leaves the trajectory where it was (paper §3.1: "until no new POIs
  //    are detected or the trajectory converges").
  const auto request = [&](double obstacle_scale, double feasibility_scale) {
    OptimizeRequest r{deadline, obstacle_scale, feasibility_scale, workspace};
    r.preferred_z = options_.preferred_z;
    r.height_weight = options_.height_weight;
    return r;
  };
  for (int loop = 1; loop <= options_.max_loops; ++loop) {
    LoopRecord rec;
    rec.index = loop;
    sw.reset();
    std::optional<OptimizeResult> checked = optimizeChecked(current, request(1.0, 1.0), &result);
    if (!checked) {
      finishTiming();
      return result;
    }
    OptimizeResult& opt = *checked;
    rec.optimize_ms = sw.elapsedMs();
    result.timing.optimize_cpu_ms += sw.elapsedCpuMs();
    rec.status = opt.status;
    rec.iterations = opt.iterations;
    rec.cost = opt.final_cost;
    rec.max_displacement = maxDisplacement(current, opt.trajectory);
    current = opt.trajectory;
    sw.reset();
    if (mapBroke([&] {
          const Exposed e = exposeObstacles(map_, current, poi_spacing,
                                            extended ? poi_radius_ : 0.0,
                                            options_.poi_tolerance, options_.poi_corridor);
          if (!e.broken.empty()) return e.broken;
          rec.new_pois_band = map_.addPois(e.band);
          rec.new_pois_beyond = map_.addPois(e.beyond);
          rec.new_pois = rec.new_pois_band + rec.new_pois_beyond;
          rec.informative = e.informative;
          if (rec.new_pois > 0) {
            offered.add(e.band, &result.pois);
            offered.add(e.beyond, &result.pois);
          }
          return std::string();
        })) {
      result.loops.push_back(rec);
      return result;
    }
    rec.poi_ms = sw.elapsedMs();
    result.timing.poi_cpu_ms += sw.elapsedCpuMs();
    result.pois_from_optimization += rec.new_pois;
    result.timing.optimize_ms += rec.optimize_ms;
    result.timing.poi_ms += rec.poi_ms;
    rec.converged = rec.max_displacement < options_.converge_tolerance;
    result.loops.push_back(rec);
    const bool nothing_new =
        rec.new_pois == 0 || (options_.poi_tolerance > 0.0 && rec.informative == 0);
    if (nothing_new || rec.converged || deadline.expired()) break;
  }

  // 4. Safety validation against the inflated long-term occupancy, with retries.
  sw.reset();
  const auto checkedSafety = [&](const Trajectory& t, SafetyReport* out) {
    return !mapBroke([&] {
      *out = checkSafety(t, map_, vehicle_, safety);
      return std::string();
    });
  };
  if (!checkedSafety(current, &result.safety)) return result;
  result.timing.safety_ms += sw.elapsedMs();
  result.timing.safety_cpu_ms += sw.elapsedCpuMs();
  // Limits broken on a collision-free trajectory from a moving start to rest: slow it down
  // with a warp that keeps the start state (retime.hpp), instead of rejecting it or trading
  // clearance for feasibility in another optimisation. The path stays the same.
  std::shared_ptr<const Trajectory> retimed;
  const auto tryRetime = [&] {
    if (!result.safety.collision_free || result.safety.dynamics_ok || atRest(start) ||
        !atRest(goal))
      return true;
    sw.reset();
    auto warped = retimeKeepingStart(std::make_shared<BSplineTrajectory>(current),
                                     vehicle_.max_vel, vehicle_.max_acc);
    if (warped) {
      auto w = std::make_shared<WarpedTrajectory>(std::move(*warped));
      SafetyReport report;
      if (!checkedSafety(*w, &report)) return false;
      if (report.safe()) {
        result.safety = report;
        result.time_rescaled = true;
        retimed = std::move(w);
      }
    }
    result.timing.safety_ms += sw.elapsedMs();
    result.timing.safety_cpu_ms += sw.elapsedCpuMs();
    return true;
  };
  if (!tryRetime()) return result;
  double obstacle_scale = 1.0;
  // The retries honour the plan's deadline too.
  for (int retry = 0;
       retry < options_.safety_retries && !result.safety.safe() && !deadline.expired(); ++retry) {
    ++result.safety_retries;
    if (result.safety.collision_free && atRest(start) && atRest(goal)) {
      current = stretchTime(current, result.safety, vehicle_);
      result.time_rescaled = true;
    } else {
      // A collision: teach the map the obstacle it hit, then push harder. Limits broken
      // between non-resting states: weigh feasibility more.
      double feasibility_scale = 10.0;
      if (!result.safety.collision_free) {
        if (mapBroke([&] {
              const Vec3 p = result.safety.first_unsafe_p;
              const auto c = map_.closestObstacle(p);
              std::string broken = contracts::checkClosestObstacle(
                  c, p, std::numeric_limits<double>::infinity(), 0.87 * map_.resolution() + 1e-9,
                  map_.bounds());
              if (!broken.empty() || !c) return broken;
              offered.add({*c}, &result.pois);
              result.pois_from_optimization += map_.addPois({*c});
              return std::string();
            }))
          return result;
        obstacle_scale *= options_.obstacle_weight_growth;
        feasibility_scale = 1.0;
      }
      sw.reset();
      auto retried = optimizeChecked(current, request(obstacle_scale, feasibility_scale), &result);
      if (!retried) {
        finishTiming();
        return result;
      }
      current = retried->trajectory;
      result.timing.optimize_ms += sw.elapsedMs();
      result.timing.optimize_cpu_ms += sw.elapsedCpuMs();
    }
    sw.reset();
    if (!checkedSafety(current, &result.safety)) return result;
    result.timing.safety_ms += sw.elapsedMs();
    result.timing.safety_cpu_ms += sw.elapsedCpuMs();
  }
  if (result.safety.collision_free && !result.safety.dynamics_ok && atRest(start) && atRest(goal)) {
    current = stretchTime(current, result.safety, vehicle_);
    result.time_rescaled = true;
    if (!checkedSafety(current, &result.safety)) return result;
  }
  if (!result.safety.safe() && !tryRetime()) return result;

  if (result.safety.safe()) {
    result.status = PlanStatus::kSuccess;
    if (retimed)
      result.trajectory = std::move(retimed);
    else
      result.trajectory = std::make_shared<BSplineTrajectory>(std::move(current));
  } else {
    // 5. Fall back to the search trajectory when it is safe itself.
    const SafetyReport optimized = result.safety;
    SafetyReport fallback;
    if (!checkedSafety(result.search.trajectory, &fallback)) return result;
    if (fallback.safe()) {
      result.status = PlanStatus::kSuccess;
      result.used_search_fallback = true;
      result.safety = fallback;
      result.trajectory = std::make_shared<PolyTrajectory>(result.search.trajectory);
      result.message = "the optimised trajectory failed validation (" + optimized.reason +
                       "); returned the search trajectory";
    } else {
      result.status = PlanStatus::kUnsafe;
      result.message =
          "no safe trajectory: optimised: " + optimized.reason + "; search: " + fallback.reason;
      result.trajectory = std::make_shared<BSplineTrajectory>(std::move(current));
    }
  }
  finishTiming();
  return result;
}

}  // namespace poiplan
