// Small, honest components for the framework's own tests: a brute-force map
// over inserted points, a straight-line searcher and a pass-through optimizer.
// They are built into tests/plugins only and never installed.
#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "poiplan/error.hpp"
#include "poiplan/plugin.hpp"

namespace {

using namespace poiplan;

/// Occupied voxel centres in a set; distance by brute force over them.
class BruteForceMap final : public Map {
 public:
  BruteForceMap(const ParamSet& p, const PluginContext&)
      : resolution_(p.getDouble("resolution")), d_map_(p.getDouble("d_map")) {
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
    auto c = nearest(p);
    if (!c) return r;
    r.valid = true;
    r.distance = (p - *c).norm();
    if (r.distance > 1e-12) r.gradient = (p - *c) / r.distance;
    r.source = DistanceSource::kField;
    return r;
  }
  std::optional<Vec3> closestObstacle(const Vec3& p) const override { return nearest(p); }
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
  Box3 bounds_;
  std::set<Key> occupied_;
};

/// Straight line at constant speed (a minimum-jerk segment); no obstacle avoidance.
class StraightLineSearcher final : public Searcher {
 public:
  StraightLineSearcher(const ParamSet&, const PluginContext& ctx) : vehicle_(ctx.vehicle) {}
  SearchResult search(const Map& map, const State& start, const State& goal,
                      const Deadline&) override {
    SearchResult r;
    if (map.occupancy(start.p) == Occupancy::kOccupied) {
      r.status = SearchStatus::kStartInfeasible;
      return r;
    }
    const double T = std::max(0.1, 2.0 * (goal.p - start.p).norm() / vehicle_.max_vel);
    r.trajectory.append(PolySegment::minimumJerk(start, goal, T));
    r.waypoints = {start.p, goal.p};
    r.status = SearchStatus::kSuccess;
    return r;
  }

 private:
  Vehicle vehicle_;
};

class PassThroughOptimizer final : public Optimizer {
 public:
  PassThroughOptimizer(const ParamSet&, const PluginContext&) {}
  OptimizeResult optimize(const Map&, const BSplineTrajectory& initial,
                          const OptimizeRequest&) override {
    OptimizeResult r;
    r.trajectory = initial;
    r.status = OptimizeStatus::kConverged;
    r.stop_reason = "pass-through";
    return r;
  }
};

ParamSchema mapSchema() {
  return ParamSchema()
      .addDouble("resolution", 0.1, 0.01, 10.0, "m", "voxel size")
      .addDouble("d_map", 0.5, 0.0, 10.0, "m", "band width")
      .addString("label", "a", {"a", "b"}, "a choice")
      .addBool("flag", false, "a switch")
      .addInt("count", 0, 0, 100, "", "a count")
      .addVec3("offset", Vec3::Zero(), -10.0, 10.0, "m", "a vector");
}

}  // namespace

POIPLAN_PLUGINS(
    poiplan::makeMapPlugin<BruteForceMap>("test_map", "0.0.1", "brute-force test map", mapSchema()),
    poiplan::makeSearcherPlugin<StraightLineSearcher>(
        "test_line", "0.0.1", "straight-line test searcher",
        poiplan::ParamSchema().addDouble("d_sear", 0.2, 0.0, 5.0, "m", "clearance")),
    poiplan::makeOptimizerPlugin<PassThroughOptimizer>(
        "test_pass", "0.0.1", "pass-through test optimizer",
        poiplan::ParamSchema().addDouble("d_opt", 1.0, 0.0, 10.0, "m", "clearance target")))
