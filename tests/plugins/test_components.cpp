// Small, honest components for the framework's own tests: a brute-force map
// over inserted points, a straight-line searcher and a pass-through optimizer.
// They are built into tests/plugins only and never installed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <limits>
#include <set>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "poiplan/error.hpp"
#include "poiplan/plugin.hpp"

namespace {

using namespace poiplan;

/// Occupied voxel centres in a set; distance by brute force over them. `fault` makes it break
/// the Map contract on purpose: a NaN distance, a gradient of half length from the band, a
/// closest obstacle 100 m away, or an exception from distance().
class BruteForceMap final : public Map {
 public:
  BruteForceMap(const ParamSet& p, const PluginContext&)
      : resolution_(p.getDouble("resolution")), d_map_(p.getDouble("d_map")),
        fault_(p.getString("fault")) {
    if (p.getString("label") == "b" && p.getInt("count") == 0)
      throw ConfigError("label 'b' needs count > 0; set map.params.count");
  }
  void reset(const Box3& bounds) override {
    bounds_ = bounds;
    occupied_.clear();
  }
  void insertFrame(const SensorFrame& frame) override { insertObstacles(frame.points_W); }
  void insertObstacles(const PointList& points) override {
    for (const auto& p : points)
      if (bounds_.contains(p)) occupied_.insert(key(p));
  }
  Occupancy occupancy(const Vec3& p) const override {
    if (!bounds_.contains(p)) return Occupancy::kOutOfBounds;
    return occupied_.count(key(p)) ? Occupancy::kOccupied : Occupancy::kFree;
  }
  bool isInflatedOccupied(const Vec3& p) const override {
    return occupancy(p) == Occupancy::kOccupied;
  }
  DistanceResult distance(const Vec3& p) const override {
    DistanceResult r;
    if (fault_ == "throw") throw std::logic_error("test_map failed on purpose");
    if (fault_ == "nan_distance") return {std::numeric_limits<double>::quiet_NaN(), Vec3::UnitX(), true, DistanceSource::kField};
    if (fault_ == "short_gradient") return {0.3, Vec3(0.5, 0.0, 0.0), true, DistanceSource::kLongTerm};
    auto c = nearest(p);
    if (!c) return r;
    r.valid = true;
    r.distance = (p - *c).norm();
    if (r.distance > 1e-12) r.gradient = (p - *c) / r.distance;
    r.source = DistanceSource::kField;
    return r;
  }
  std::optional<Vec3> closestObstacle(const Vec3& p) const override {
    if (fault_ == "far_obstacle") return p + Vec3(100.0, 0.0, 0.0);
    return nearest(p);
  }
  double resolution() const override { return resolution_; }
  Box3 bounds() const override { return bounds_; }
  double bandWidth() const override { return d_map_; }
  MapStats stats() const override {
    MapStats s;
    s.occupied_voxels = occupied_.size();
    return s;
  }

 private:
  using Key = std::tuple<long, long, long>;
  Key key(const Vec3& p) const {
    return {std::lround(std::floor(p.x() / resolution_)), std::lround(std::floor(p.y() / resolution_)),
            std::lround(std::floor(p.z() / resolution_))};
  }
  std::optional<Vec3> nearest(const Vec3& p) const {
    std::optional<Vec3> best;
    double best_d = 0;
    for (const auto& [x, y, z] : occupied_) {
      const Vec3 c = (Vec3(double(x), double(y), double(z)) + Vec3::Constant(0.5)) * resolution_;
      const double d = (c - p).squaredNorm();
      if (!best || d < best_d) {
        best = c;
        best_d = d;
      }
    }
    return best;
  }
  double resolution_, d_map_;
  std::string fault_;
  Box3 bounds_;
  std::set<Key> occupied_;
};

/// Sleeps a second longer than the host allows after the deadline (plugin_contracts.hpp:
/// the budget it had plus the larger of 100 ms and that budget again): a plugin that ignores it.
void overrun(const Deadline& deadline) {
  const double left = deadline.hasEndTime() ? deadline.remainingMs() : 0.0;
  std::this_thread::sleep_for(
      std::chrono::duration<double, std::milli>(left + std::max(100.0, left) + 1000.0));
}

/// Straight line at constant speed (a minimum-jerk segment); no obstacle avoidance.
/// `fault` makes it break the Searcher contract on purpose (the host's checks are tested).
class StraightLineSearcher final : public Searcher {
 public:
  StraightLineSearcher(const ParamSet& p, const PluginContext& ctx)
      : vehicle_(ctx.vehicle), fault_(p.getString("fault")) {}
  SearchResult search(const MapQueries& map, const State& start, const State& goal,
                      const Deadline& deadline) override {
    SearchResult r;
    if (map.occupancy(start.p) == Occupancy::kOccupied) {
      r.status = SearchStatus::kStartInfeasible;
      return r;
    }
    if (fault_ == "throw_std") throw std::runtime_error("test_line failed on purpose");
    if (fault_ == "throw_int") throw 42;
    if (fault_ == "late") overrun(deadline);
    if (fault_ == "wait") {  // until the host's deadline or stop condition ends the search
      while (!deadline.unlimited() && !deadline.expired())
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      r.status = SearchStatus::kBudgetExceeded;
      r.message = "test_line waited for the deadline";
      return r;
    }
    if (fault_ == "segfault") std::raise(SIGSEGV);
    const State from = fault_ == "wrong_start" ? State{start.p + Vec3(0.7, 0, 0)} : start;
    const double T = std::max(0.1, 2.0 * (goal.p - from.p).norm() / vehicle_.max_vel);
    if (fault_ != "empty") r.trajectory.append(PolySegment::minimumJerk(from, goal, T));
    if (fault_ == "nan")
      r.trajectory.append(PolySegment::minimumJerk(goal, State{Vec3::Constant(NAN)}, 1.0));
    r.waypoints = {start.p, goal.p};
    r.status = SearchStatus::kSuccess;
    return r;
  }

 private:
  Vehicle vehicle_;
  std::string fault_;
};

/// Returns its input. `fault` makes it break the Optimizer contract on purpose.
class PassThroughOptimizer final : public Optimizer {
 public:
  PassThroughOptimizer(const ParamSet& p, const PluginContext&) : fault_(p.getString("fault")) {}
  OptimizeResult optimize(const MapQueries&, const BSplineTrajectory& initial,
                          const OptimizeRequest& request) override {
    if (fault_ == "throw_int") throw 42;
    if (fault_ == "late") overrun(request.deadline);
    OptimizeResult r;
    r.trajectory = initial;
    if (fault_ == "empty") r.trajectory = BSplineTrajectory();
    PointList q = initial.controlPoints();
    if (fault_ == "moved_ends" && !q.empty()) q.front() += Vec3(0.0, 0.3, 0.0);
    if (fault_ == "nan" && q.size() > 6) q[q.size() / 2] = Vec3::Constant(NAN);
    if (fault_ == "moved_ends" || fault_ == "nan")
      r.trajectory = BSplineTrajectory(q, initial.knotInterval());
    if (fault_ == "stretched_knots") r.trajectory = BSplineTrajectory(q, 2.0 * initial.knotInterval());
    r.status = OptimizeStatus::kConverged;
    r.stop_reason = "pass-through";
    return r;
  }

 private:
  std::string fault_;
};

ParamSchema mapSchema() {
  return ParamSchema()
      .addDouble("resolution", 0.1, 0.01, 10.0, "m", "voxel size")
      .addDouble("d_map", 0.5, 0.0, 10.0, "m", "band width")
      .addString("label", "a", {"a", "b"}, "a choice")
      .addBool("flag", false, "a switch")
      .addInt("count", 0, 0, 100, "", "a count")
      .addVec3("offset", Vec3::Zero(), -10.0, 10.0, "m", "a vector")
      .addString("fault", "none",
                 {"none", "nan_distance", "short_gradient", "far_obstacle", "throw"},
                 "breaks the Map contract on purpose");
}

}  // namespace

POIPLAN_PLUGINS(
    poiplan::makeMapPlugin<BruteForceMap>("test_map", "0.0.1", "brute-force test map", mapSchema()),
    poiplan::makeSearcherPlugin<StraightLineSearcher>(
        "test_line", "0.0.1", "straight-line test searcher",
        poiplan::ParamSchema()
            .addDouble("d_sear", 0.2, 0.0, 5.0, "m", "clearance")
            .addString("fault", "none",
                       {"none", "wrong_start", "empty", "nan", "throw_std", "throw_int", "late",
                        "segfault", "wait"},
                       "breaks the Searcher contract on purpose (wait: keeps to it, but "
                       "returns only when the deadline expires)")),
    poiplan::makeOptimizerPlugin<PassThroughOptimizer>(
        "test_pass", "0.0.1", "pass-through test optimizer",
        poiplan::ParamSchema()
            .addDouble("d_opt", 1.0, 0.0, 10.0, "m", "clearance target")
            .addString("fault", "none", {"none", "empty", "moved_ends", "nan", "throw_int", "late",
                        "stretched_knots"},
                       "breaks the Optimizer contract on purpose")))
