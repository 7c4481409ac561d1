#include "poiplan/sequential_planner.hpp"

#include <algorithm>
#include <array>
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
#include "poiplan/param_table.hpp"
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

/// planner.preferred_z: "none" -> NaN (no preferred altitude), or metres (world z).
double parsePreferredZ(const std::string& value) {
  if (value == "none") return std::numeric_limits<double>::quiet_NaN();
  const std::optional<double> metres = finiteNumber(value);
  if (!metres)
    throw ConfigError("is not allowed: 'none' (no preferred altitude) or metres (world z)");
  return *metres;
}
}  // namespace

double PoiPolicy::radiusFor(double clearance_target) const {
  switch (reach) {
    case Reach::kBand:
      return 0.0;
    case Reach::kClearanceTarget:
      return clearance_target > 0.0 ? clearance_target : 0.0;
    case Reach::kRadius:
      return radius;
  }
  return 0.0;
}

std::string PoiPolicy::text() const {
  switch (reach) {
    case Reach::kBand:
      return "band";
    case Reach::kClearanceTarget:
      return "d_opt";
    case Reach::kRadius:
      return formatValue(ParamValue(radius));
  }
  return "?";
}

void PoiPolicy::parse(const std::string& value) {
  if (value == "band") {
    reach = Reach::kBand;
    return;
  }
  if (value == "d_opt") {
    reach = Reach::kClearanceTarget;
    return;
  }
  const std::optional<double> r = finiteNumber(value);
  if (!r || *r < 0.0 || *r > 100.0)
    throw ConfigError("is not allowed: one of band (the paper's rule), d_opt (the optimizer's "
                      "clearance target), or metres in [0, 100]");
  reach = Reach::kRadius;
  radius = *r;
}

namespace {
ParamTable<PoiPolicy> poiTable() {
  ParamTable<PoiPolicy> t;
  ParamSpec radius;
  radius.name = "poi_radius";
  radius.type = ParamType::kString;
  radius.description =
      "POI rule: 'band' (the paper's: a trajectory sample contributes its closest occupied "
      "voxel only inside the map's band d_map), 'd_opt' (out to the optimizer's clearance "
      "target, for the search trajectory and every optimised one; the band's rule for an "
      "optimizer that declares none), or a radius in metres";
  t.custom(
       radius, [](const PoiPolicy& p) { return ParamValue(p.text()); },
       [](PoiPolicy& p, const ParamValue& v) { p.parse(std::get<std::string>(v)); })
      .number("poi_corridor", &PoiPolicy::corridor, 0.0, 10.0, "m",
              "with a poi_radius: points this far to the four sides of every third "
              "trajectory sample contribute their closest obstacles too, those the "
              "optimizer moves toward (fewer loops); 0: the samples only")
      .flag("poi_search_samples", &PoiPolicy::search_samples,
            "with a poi_radius: the search trajectory's samples contribute POIs before "
            "the first optimisation, beside the searcher's own (false: for the ablation)")
      .number("poi_tolerance", &PoiPolicy::tolerance, 0.0, 10.0, "m",
              "the loop runs again only while a trajectory sample's closest obstacle is "
              "nearer than the map's distance there by more than this; 0: while any new "
              "POI appears (the paper's rule)");
  return t;
}

ParamTable<SafetyOptions> safetyTable() {
  ParamTable<SafetyOptions> t;
  t.flag("check_body", &SafetyOptions::check_body,
         "also sweep the vehicle's body sphere against occupied voxels (an exact capsule-box "
         "test)");
  return t;
}

/// planner: each option stated once (param_table.hpp).
const ParamTable<PlannerOptions>& plannerTable() {
  static const ParamTable<PlannerOptions> table = [] {
    ParamTable<PlannerOptions> t;
    ParamSpec preferred;
    preferred.name = "preferred_z";
    preferred.type = ParamType::kString;
    preferred.description =
        "altitude (world z, metres) the optimizer is softly pulled toward, e.g. the flight "
        "height a drone keeps where its sensor sees; 'none': no preference";
    t.integer("max_loops", &PlannerOptions::max_loops, 1, 100, "",
              "most optimisation loops of POI refinement")
        .number("converge_tolerance", &PlannerOptions::converge_tolerance, 0.0, 10.0, "m",
                "the loop also stops when an optimisation moves no control point farther "
                "than this (the paper's 'or the trajectory converges'); 0: stop only when no "
                "new POI appears")
        .number("time_budget_ms", &PlannerOptions::time_budget_ms, 0.0, 600000.0, "ms",
                "wall-clock budget of one plan (search plus all loops); 0: no limit, so that "
                "only count limits (nodes, iterations, loops) end the work and the result does "
                "not depend on the machine's speed")
        .number("control_point_spacing", &PlannerOptions::control_point_spacing, 0.02, 5.0,
                "m", "target spacing of B-spline control points; sets the knot interval")
        .integer("safety_retries", &PlannerOptions::safety_retries, 0, 10, "",
                 "re-optimisations when the result fails the safety check")
        .number("obstacle_weight_growth", &PlannerOptions::obstacle_weight_growth, 1.0, 100.0,
                "", "factor on lambda_o at each safety retry")
        .flag("workspace_bounds", &PlannerOptions::workspace_bounds,
              "keep every control point inside the map's bounds shrunk by vehicle.radius and "
              "within z_min..z_max (so the curve stays inside too)")
        .number("z_min", &PlannerOptions::z_min, -10000.0, 10000.0, "m",
                "lowest altitude (world z) of the control points; below the map's bottom + "
                "vehicle.radius it has no effect")
        .number("z_max", &PlannerOptions::z_max, -10000.0, 10000.0, "m",
                "highest altitude (world z) of the control points; above the map's top - "
                "vehicle.radius it has no effect")
        .custom(
            preferred,
            [](const PlannerOptions& o) {
              return ParamValue(std::isnan(o.preferred_z) ? std::string("none")
                                                          : formatValue(o.preferred_z));
            },
            [](PlannerOptions& o, const ParamValue& v) {
              o.preferred_z = parsePreferredZ(std::get<std::string>(v));
            })
        .number("height_weight", &PlannerOptions::height_weight, 0.0, 1000.0, "1/m^2",
                "weight of the pull toward preferred_z (height_weight * sum of squared "
                "altitude offsets of the free control points)")
        .include(&PlannerOptions::poi, poiTable())
        .include(&PlannerOptions::safety, safetyTable());
    return t;
  }();
  return table;
}
}  // namespace

ParamSchema PlannerOptions::schema() { return plannerTable().schema(); }

std::optional<std::string> PlannerOptions::problemWith(const std::string& key,
                                                      const ParamValue& value) {
  return plannerTable().problem(key, value);
}

PlannerOptions PlannerOptions::fromParams(const ParamSet& p) {
  PlannerOptions o = plannerTable().read(p);
  o.validate();
  return o;
}

void PlannerOptions::validate() const {
  plannerTable().check(*this, "planner");
  if (!(z_min < z_max))
    throw ParamError("z_min", "planner: z_min = " + formatValue(z_min) +
                                  " is not below z_max = " + formatValue(z_max) +
                                  "; lower z_min or raise z_max");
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
      poi_radius_(0.0) {
  options_.validate();
  try {
    poi_memory_ = map_.pois();
  } catch (...) {
    throw PluginError("map '" + names_.map + "' threw in pois(): " +
                      contracts::describeCurrentException());
  }
  double target = 0.0;
  try {
    target = optimizer_.clearanceTarget();
  } catch (...) {
    throw PluginError("optimizer '" + names_.optimizer + "' threw in clearanceTarget(): " +
                      contracts::describeCurrentException());
  }
  if (!std::isfinite(target) || target < 0.0)
    throw PluginError("optimizer '" + names_.optimizer + "' declares the clearance target " +
                      formatValue(ParamValue(target)) + " m; it must be finite and >= 0 (0: none)");
  poi_radius_ = options_.poi.radiusFor(target);
}

namespace {
/// The map as the searcher sees it when the planner keeps a workspace (planner.workspace_bounds):
/// everything outside the box is out of bounds and blocked, and the bounds are the box grown to
/// the inner map's voxel faces, so that a searcher's own grid stays aligned with the map's.
/// Every searcher honours its map's bounds, so each one, a third party's too, keeps the
/// workspace without knowing of it.
class WorkspaceMap final : public MapQueries {
 public:
  WorkspaceMap(const MapQueries& inner, const Box3& box) : inner_(inner), box_(box) {
    const Box3 b = inner.bounds();
    const double h = 0.5 * inner.resolution();
    const Vec3 lo = inner.voxelCenter(box.min().cwiseMax(b.min())) - Vec3::Constant(h);
    const Vec3 hi = inner.voxelCenter(box.max().cwiseMin(b.max())) + Vec3::Constant(h);
    bounds_ = Box3(lo.cwiseMax(b.min()), hi.cwiseMin(b.max()));
  }
  Occupancy occupancy(const Vec3& p) const override {
    return box_.contains(p) ? inner_.occupancy(p) : Occupancy::kOutOfBounds;
  }
  bool isInflatedOccupied(const Vec3& p) const override {
    return !box_.contains(p) || inner_.isInflatedOccupied(p);
  }
  void inflatedOccupancyBlock(const Vec3& first, const Vec3i& size,
                              std::uint8_t* out) const override {
    inner_.inflatedOccupancyBlock(first, size, out);
    // Inside the box per axis (the same coordinates as the one-point calls', component by
    // component), then every point outside it on some axis is blocked.
    const double r = inner_.resolution();
    std::array<std::vector<char>, 3> in;
    for (int a = 0; a < 3; ++a) {
      in[a].resize(static_cast<std::size_t>(std::max(size[a], 0)));
      for (int i = 0; i < size[a]; ++i) {
        const double c = first[a] + r * static_cast<double>(i);
        in[a][i] = c >= box_.min()[a] && c <= box_.max()[a];
      }
    }
    std::size_t n = 0;
    for (int k = 0; k < size.z(); ++k)
      for (int j = 0; j < size.y(); ++j)
        for (int i = 0; i < size.x(); ++i, ++n)
          if (!(in[0][i] && in[1][j] && in[2][k])) out[n] = 1;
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
  double resolution() const override { return inner_.resolution(); }
  Box3 bounds() const override { return bounds_; }
  Vec3 voxelCenter(const Vec3& p) const override { return inner_.voxelCenter(p); }
  double bandWidth() const override { return inner_.bandWidth(); }

 private:
  const MapQueries& inner_;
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

}  // namespace

namespace {
/// How much further than asked the chains of exposeObstacles query the map [m]: the next
/// points within this of a point with nothing near are answered without a query
/// (closest_chain.hpp). Measured in docs/performance.md (issue 23).
constexpr double kChainMargin = 0.0;
}  // namespace

SequentialPlanner::Exposed SequentialPlanner::exposeObstacles(const MapQueries& map,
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
  explicit UniqueVoxels(const MapQueries& map) : map_(map), origin_(map.bounds().min()) {}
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
  const MapQueries& map_;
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

/// One plan: its result, clocks and deadline, the POIs offered so far, and one method per stage
/// of the pipeline (the header's diagram). Every plugin call goes through a checked wrapper
/// (plugin_contracts.hpp): a breach ends the plan with kPluginContract, naming the plugin.
/// A stage returns false when the plan has ended; the result then says how.
class SequentialPlanner::Run {
 public:
  Run(SequentialPlanner& planner, const State& start, const State& goal, const Deadline& host)
      : p_(planner),
        start_(start),
        goal_(goal),
        deadline_(host.tighten(planner.options_.time_budget_ms)),
        map_(planner.map_, planner.names_.map),
        searcher_(planner.searcher_, planner.names_.searcher),
        optimizer_(planner.optimizer_, planner.names_.optimizer),
        safety_(planner.options_.safety),
        offered_(planner.map_),
        // The extended rule: the trajectories' samples learn their closest obstacles out to the
        // radius, so the first optimisation already sees those beyond the band.
        extended_(planner.poi_radius_ > 0.0 && planner.poi_memory_ != nullptr),
        // The paper samples every voxel. Out to a radius, neighbouring samples mostly share
        // their closest obstacle, and each query costs more: every second voxel (measured in
        // docs/performance.md, "Planner").
        poi_spacing_(planner.map_.resolution() * (extended_ ? 2.0 : 1.0)) {}

  PlanResult plan() {
    keepWorkspace();
    if (checkEndpoints() && search() && collectSearchPois()) {
      fitSpline();
      if (refine()) validate();
    }
    finishTiming();
    return std::move(result_);
  }

 private:
  // ---- the stages ------------------------------------------------------------------------

  /// The box every trajectory of this plan stays in: the search's (WorkspaceMap), the
  /// optimizer's control points, and the safety check's samples. It is widened to hold the
  /// start and the goal, which the caller chose (a flight's reference may stray a little).
  void keepWorkspace() {
    if (!p_.options_.workspace_bounds) return;
    workspace_ = workspaceBox(p_.map_.bounds(), p_.vehicle_, p_.options_);
    workspace_->extend(start_.p);
    workspace_->extend(goal_.p);
    safety_.workspace = workspace_;
  }

  bool checkEndpoints() {
    return mapCall([&] {
      std::string broken = contracts::checkDistance(map().distance(start_.p), start_.p);
      return broken.empty() ? contracts::checkDistance(map().distance(goal_.p), goal_.p) : broken;
    });
  }

  /// 1. Search: the initial trajectory and the first POIs.
  bool search() {
    std::string broken;
    if (workspace_) {
      const WorkspaceMap view(map(), *workspace_);
      broken = searcher_.search(view, start_, goal_, deadline_, &result_.search);
    } else {
      broken = searcher_.search(map(), start_, goal_, deadline_, &result_.search);
    }
    if (!broken.empty()) {
      end(PlanStatus::kPluginContract, broken);
      finishTiming();
      result_.timing.search_ms = result_.timing.total_ms;
      result_.timing.search_cpu_ms = result_.timing.total_cpu_ms;
      return false;
    }
    result_.timing.search_ms =
        result_.search.time_ms > 0.0 ? result_.search.time_ms : total_.elapsedMs();
    result_.timing.search_cpu_ms = total_.elapsedCpuMs();
    if (result_.search.ok()) return true;
    return end(PlanStatus::kSearchFailed,
               std::string("search failed (") + toString(result_.search.status) + ")" +
                   (result_.search.message.empty() ? "" : ": " + result_.search.message));
  }

  /// The searcher's POIs, and with the extended rule those of the search trajectory's samples.
  bool collectSearchPois() {
    const StageClock sw;
    offered_.add(result_.search.pois, &result_.pois);
    if (!mapCall([&] {
          result_.pois_from_search = remember(result_.search.pois);
          return std::string();
        }))
      return false;
    if (extended_ && p_.options_.poi.search_samples &&
        !mapCall([&] {
          const Exposed e = expose(result_.search.trajectory, p_.poi_radius_);
          if (!e.broken.empty()) return e.broken;
          offer(e);
          result_.pois_from_search += remember(e.band);
          result_.pois_from_search_beyond = remember(e.beyond);
          result_.pois_from_search += result_.pois_from_search_beyond;
          return std::string();
        }))
      return false;
    result_.timing.poi_ms += sw.elapsedMs();
    result_.timing.poi_cpu_ms += sw.elapsedCpuMs();
    return true;
  }

  /// 2. The optimizer's B-spline, knots spaced for the target control point spacing.
  void fitSpline() {
    const StageClock sw;
    const PolyTrajectory& st = result_.search.trajectory;
    // Its length by chords 0.01 s apart (2 cm at 2 m/s; a chord is shorter than its arc by a
    // fraction (c / R)^2 / 24, below 10^-4 here), at least 1 mm.
    const double length = std::max(1e-3, st.chordLength(0.01));
    const double knot = std::max(0.02, st.duration() * p_.options_.control_point_spacing / length);
    current_ = fitBSpline(st, knot);
    result_.initial = std::make_shared<BSplineTrajectory>(current_);
    result_.timing.fit_ms = sw.elapsedMs();
    result_.timing.fit_cpu_ms = sw.elapsedCpuMs();
  }

  /// 3. Refinement loop: optimise until the result exposes no new POI, or until an
  ///    optimisation leaves the trajectory where it was (paper §3.1: "until no new POIs are
  ///    detected or the trajectory converges").
  bool refine() {
    const PoiPolicy& poi = p_.options_.poi;
    for (int loop = 1; loop <= p_.options_.max_loops; ++loop) {
      LoopRecord rec;
      rec.index = loop;
      StageClock sw;
      OptimizeResult opt;
      if (!optimize(request(1.0, 1.0), &opt)) return false;
      rec.optimize_ms = sw.elapsedMs();
      result_.timing.optimize_cpu_ms += sw.elapsedCpuMs();
      rec.status = opt.status;
      rec.iterations = opt.iterations;
      rec.cost = opt.final_cost;
      rec.max_displacement = maxDisplacement(current_, opt.trajectory);
      current_ = opt.trajectory;
      sw.reset();
      if (!mapCall([&] {
            const Exposed e = expose(current_, extended_ ? p_.poi_radius_ : 0.0);
            if (!e.broken.empty()) return e.broken;
            rec.new_pois_band = remember(e.band);
            rec.new_pois_beyond = remember(e.beyond);
            rec.new_pois = rec.new_pois_band + rec.new_pois_beyond;
            rec.informative = e.informative;
            if (rec.new_pois > 0) offer(e);
            return std::string();
          })) {
        result_.loops.push_back(rec);
        return false;
      }
      rec.poi_ms = sw.elapsedMs();
      result_.timing.poi_cpu_ms += sw.elapsedCpuMs();
      result_.pois_from_optimization += rec.new_pois;
      result_.timing.optimize_ms += rec.optimize_ms;
      result_.timing.poi_ms += rec.poi_ms;
      rec.converged = rec.max_displacement < p_.options_.converge_tolerance;
      result_.loops.push_back(rec);
      const bool nothing_new =
          rec.new_pois == 0 || (poi.tolerance > 0.0 && rec.informative == 0);
      if (nothing_new || rec.converged || deadline_.expired()) break;
    }
    return true;
  }

  /// 4. Safety validation against the inflated long-term occupancy, with retries; 5. the
  ///    search trajectory when the optimised one stays unsafe and it is safe itself.
  bool validate() {
    StageClock sw;
    if (!checkSafety(current_, &result_.safety)) return false;
    result_.timing.safety_ms += sw.elapsedMs();
    result_.timing.safety_cpu_ms += sw.elapsedCpuMs();
    if (!retime()) return false;
    if (!retryUnsafe()) return false;
    if (result_.safety.collision_free && !result_.safety.dynamics_ok && atRest(start_) &&
        atRest(goal_)) {
      current_ = stretchTime(current_, result_.safety, p_.vehicle_);
      result_.time_rescaled = true;
      if (!checkSafety(current_, &result_.safety)) return false;
    }
    if (!result_.safety.safe() && !retime()) return false;
    if (result_.safety.safe()) {
      result_.status = PlanStatus::kSuccess;
      if (retimed_)
        result_.trajectory = std::move(retimed_);
      else
        result_.trajectory = std::make_shared<BSplineTrajectory>(std::move(current_));
      return true;
    }
    return fallBackToSearch();
  }

  // ---- the parts of the stages ------------------------------------------------------------

  /// Limits broken on a collision-free trajectory from a moving start to rest: slow it down
  /// with a warp that keeps the start state (retime.hpp), instead of rejecting it or trading
  /// clearance for feasibility in another optimisation. The path stays the same.
  bool retime() {
    if (!result_.safety.collision_free || result_.safety.dynamics_ok || atRest(start_) ||
        !atRest(goal_))
      return true;
    const StageClock sw;
    auto warped = retimeKeepingStart(std::make_shared<BSplineTrajectory>(current_),
                                     p_.vehicle_.max_vel, p_.vehicle_.max_acc);
    if (warped) {
      auto w = std::make_shared<WarpedTrajectory>(std::move(*warped));
      SafetyReport report;
      if (!checkSafety(*w, &report)) return false;
      if (report.safe()) {
        result_.safety = report;
        result_.time_rescaled = true;
        retimed_ = std::move(w);
      }
    }
    result_.timing.safety_ms += sw.elapsedMs();
    result_.timing.safety_cpu_ms += sw.elapsedCpuMs();
    return true;
  }

  /// Up to safety_retries re-optimisations of an unsafe result, within the plan's deadline.
  bool retryUnsafe() {
    double obstacle_scale = 1.0;
    for (int retry = 0; retry < p_.options_.safety_retries && !result_.safety.safe() &&
                        !deadline_.expired();
         ++retry) {
      ++result_.safety_retries;
      if (result_.safety.collision_free && atRest(start_) && atRest(goal_)) {
        current_ = stretchTime(current_, result_.safety, p_.vehicle_);
        result_.time_rescaled = true;
      } else {
        // A collision: teach the map the obstacle it hit, then push harder. Limits broken
        // between non-resting states: weigh feasibility more.
        double feasibility_scale = 10.0;
        if (!result_.safety.collision_free) {
          if (!learnObstacleAt(result_.safety.first_unsafe_p)) return false;
          obstacle_scale *= p_.options_.obstacle_weight_growth;
          feasibility_scale = 1.0;
        }
        const StageClock sw;
        OptimizeResult retried;
        if (!optimize(request(obstacle_scale, feasibility_scale), &retried)) return false;
        current_ = retried.trajectory;
        result_.timing.optimize_ms += sw.elapsedMs();
        result_.timing.optimize_cpu_ms += sw.elapsedCpuMs();
      }
      const StageClock sw;
      if (!checkSafety(current_, &result_.safety)) return false;
      result_.timing.safety_ms += sw.elapsedMs();
      result_.timing.safety_cpu_ms += sw.elapsedCpuMs();
    }
    return true;
  }

  /// The closest obstacle to where the trajectory hit one, as a POI.
  bool learnObstacleAt(const Vec3& p) {
    return mapCall([&] {
      const auto c = map().closestObstacle(p);
      std::string broken = contracts::checkClosestObstacle(
          c, p, std::numeric_limits<double>::infinity(), slack(), map().bounds());
      if (!broken.empty() || !c) return broken;
      offered_.add({*c}, &result_.pois);
      result_.pois_from_optimization += remember({*c});
      return std::string();
    });
  }

  bool fallBackToSearch() {
    const SafetyReport optimized = result_.safety;
    SafetyReport fallback;
    if (!checkSafety(result_.search.trajectory, &fallback)) return false;
    if (fallback.safe()) {
      result_.status = PlanStatus::kSuccess;
      result_.used_search_fallback = true;
      result_.safety = fallback;
      result_.trajectory = std::make_shared<PolyTrajectory>(result_.search.trajectory);
      result_.message = "the optimised trajectory failed validation (" + optimized.reason +
                        "); returned the search trajectory";
      return true;
    }
    result_.status = PlanStatus::kUnsafe;
    result_.message =
        "no safe trajectory: optimised: " + optimized.reason + "; search: " + fallback.reason;
    result_.trajectory = std::make_shared<BSplineTrajectory>(std::move(current_));
    return false;
  }

  // ---- helpers ----------------------------------------------------------------------------

  Map& map() { return p_.map_; }
  /// Adds `pois` to the map's POI memory; how many were new (0 for a map that keeps none).
  std::size_t remember(const PointList& pois) {
    return p_.poi_memory_ ? p_.poi_memory_->addPois(pois) : 0;
  }
  double slack() const { return 0.87 * p_.map_.resolution() + 1e-9; }

  /// The closest obstacles along `traj` (exposeObstacles) with the policy's spacing,
  /// tolerance and corridor.
  Exposed expose(const Trajectory& traj, double radius) const {
    const PoiPolicy& poi = p_.options_.poi;
    return exposeObstacles(p_.map_, traj, poi_spacing_, radius, poi.tolerance, poi.corridor);
  }
  /// Keeps the voxels of `e` in the result's list of POIs offered to the map.
  void offer(const Exposed& e) {
    offered_.add(e.band, &result_.pois);
    offered_.add(e.beyond, &result_.pois);
  }

  OptimizeRequest request(double obstacle_scale, double feasibility_scale) const {
    OptimizeRequest r{deadline_, obstacle_scale, feasibility_scale, workspace_};
    r.preferred_z = p_.options_.preferred_z;
    r.height_weight = p_.options_.height_weight;
    return r;
  }

  bool optimize(const OptimizeRequest& r, OptimizeResult* out) {
    const std::string broken = optimizer_.optimize(map(), current_, r, out);
    return broken.empty() || end(PlanStatus::kPluginContract, broken);
  }

  bool checkSafety(const Trajectory& t, SafetyReport* out) {
    return mapCall([&] {
      *out = poiplan::checkSafety(t, map(), p_.vehicle_, safety_);
      return std::string();
    });
  }

  /// Map calls, checked; false (the plan ended, naming the map) on a breach.
  bool mapCall(const std::function<std::string()>& calls) {
    const std::string broken = map_.run(calls);
    return broken.empty() || end(PlanStatus::kPluginContract, broken);
  }

  /// Ends the plan with `status`; always false, for `return end(...)`.
  bool end(PlanStatus status, std::string message) {
    result_.status = status;
    result_.message = std::move(message);
    return false;
  }

  void finishTiming() {
    result_.timing.total_ms = total_.elapsedMs();
    result_.timing.total_cpu_ms = total_.elapsedCpuMs();
  }

  SequentialPlanner& p_;
  const State& start_;
  const State& goal_;
  const Deadline deadline_;
  const StageClock total_;
  PlanResult result_;
  const contracts::CheckedMap map_;
  const contracts::CheckedSearcher searcher_;
  const contracts::CheckedOptimizer optimizer_;
  std::optional<Box3> workspace_;
  SafetyOptions safety_;
  UniqueVoxels offered_;
  const bool extended_;
  const double poi_spacing_;
  BSplineTrajectory current_;                  ///< the trajectory being refined
  std::shared_ptr<const Trajectory> retimed_;  ///< its warp that keeps the start (retime())
};

PlanResult SequentialPlanner::plan(const State& start, const State& goal, const Deadline& host) {
  return Run(*this, start, goal, host).plan();
}

}  // namespace poiplan
