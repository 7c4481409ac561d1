// Closed-loop flights through the bundled plugins, judged against ground truth.
#include <gtest/gtest.h>

#include <cmath>

#include "poiplan/assembly.hpp"
#include "poiplan/config.hpp"
#include "poiplan/error.hpp"
#include "poiplan/sim/flight.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::sim;

namespace {

/// The paper's planner (§4.2 settings) through the bundled plugins.
struct Stack {
  std::unique_ptr<PluginRegistry> registry = test::bundledRegistry();
  Vehicle vehicle{2.0, 1.0, 0.15};
  PluginPtr<Map> map;
  PluginPtr<Searcher> searcher;
  PluginPtr<Optimizer> optimizer;
  PlannerOptions planner;

  // No wall-clock budget (node and iteration counts end the work), so that no flight's
  // outcome depends on how fast the machine is.
  /// `max_nodes` > 0 replaces the searcher's node budget (failing searches end sooner).
  explicit Stack(std::int64_t max_nodes = 0) {
    PluginContext ctx;
    ctx.vehicle = vehicle;
    const auto params = [&](PluginKind kind, const char* name) {
      return ParamSet::defaults(registry->find(kind, name).descriptor.schema, name);
    };
    ParamSet m = params(PluginKind::kMap, "heuristic_map");
    m.set("resolution", 0.1);
    m.set("d_map", 0.5);
    map = registry->makeMap("heuristic_map", m, ctx);
    ParamSet s = params(PluginKind::kSearcher, "hybrid_astar");
    s.set("d_sear", 0.2);
    s.set("time_budget_ms", 0.0);
    if (max_nodes > 0) s.set("max_nodes", max_nodes);
    searcher = registry->makeSearcher("hybrid_astar", s, ctx);
    ParamSet o = params(PluginKind::kOptimizer, "nlopt_lbfgs");
    o.set("d_opt", 1.0);
    optimizer = registry->makeOptimizer("nlopt_lbfgs", o, ctx);
    planner.time_budget_ms = 0.0;
    // Every flight here is at 1.5 m: stay near it, where the sensor looks (issue 22).
    planner.preferred_z = 1.5;
  }
  FlightSimulator simulator(const FlightOptions& options) {
    return FlightSimulator(*map, *searcher, *optimizer, vehicle, planner, options);
  }
};

/// A low-resolution camera keeps the tests fast.
FlightOptions testOptions() {
  FlightOptions o;
  o.camera.width = 48;
  o.camera.height = 36;
  o.sensor_rate_hz = 15.0;
  o.time_limit = 25.0;
  o.loop.local_goal_clearance = 0.3;
  return o;
}

Scene smallForest() {
  SceneOptions o;
  o.generator = "trees";
  o.density = Density::kHigh;
  o.size = Vec3(12, 8, 3);
  o.seed = 3;
  o.keep_out = {Vec3(-5, 0, 1.5), Vec3(5, 0, 1.5)};
  Scene s = generateScene(o);
  // One trunk right on the straight line, so the flight has to go around something.
  Cylinder c;
  c.axis = Vec3(0.0, 0.05, 0.0);
  c.radius = 0.2;
  c.z_max = 3.0;
  s.cylinders.push_back(c);
  return s;
}

Scene emptyScene(const Vec3& size) {
  SceneOptions o;
  o.generator = "empty";
  o.size = size;
  return generateScene(o);
}

void expectContinuousReplans(const FlightResult& r, const Vehicle& vehicle, double dt) {
  for (const ReplanRecord& rec : r.replan_log) {
    if (!rec.success) continue;
    EXPECT_LT((rec.planned_start.p - rec.start.p).norm(), 1e-6) << "replan at t = " << rec.t;
    EXPECT_LT((rec.planned_start.v - rec.start.v).norm(), 5e-3) << "replan at t = " << rec.t;
  }
  EXPECT_LT(r.max_position_jump, 1e-6);
  EXPECT_LT(r.max_velocity_jump, 5e-3);
  // And the logged reference never jumps between steps.
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const State& a = r.samples[i - 1].reference;
    const State& b = r.samples[i].reference;
    ASSERT_LE((b.p - a.p).norm(), vehicle.max_vel * 1.01 * dt + 1e-9) << "step " << i;
    ASSERT_LE((b.v - a.v).norm(), vehicle.max_acc * 1.01 * dt + 5e-3) << "step " << i;
  }
}

}  // namespace

TEST(FlightScenes, PillarsAndTreesAreThePapersOnboardScenes) {
  SceneOptions o;
  o.generator = "pillars";
  o.size = Vec3(12, 12, 6);
  o.seed = 2;
  const Scene pillars = generateScene(o);
  ASSERT_EQ(pillars.cylinders.size(), 9u);
  for (const auto& c : pillars.cylinders) {
    EXPECT_DOUBLE_EQ(c.radius, 0.1);
    EXPECT_DOUBLE_EQ(c.z_max, 6.0);
    EXPECT_TRUE(pillars.bounds.contains(c.axis));
  }
  EXPECT_FALSE(pillars.points.empty());
  o.generator = "trees";
  o.density = Density::kMedium;
  const Scene trees = generateScene(o);
  EXPECT_EQ(trees.cylinders.size(), obstacleCounts("trees", Density::kMedium, o.size).cylinders);
  EXPECT_EQ(trees.cylinders.size(), 14u);  // 160 per 40 m x 40 m
  for (const auto& c : trees.cylinders) EXPECT_LE(c.radius, 0.25);
  EXPECT_TRUE(trees.rings.empty());
  o.seed = 3;
  EXPECT_NE(generateScene(o).cylinders[0].axis, trees.cylinders[0].axis);
}

TEST(Flight, ShortFlightThroughASmallForestReachesTheGoalWithoutCollision) {
  Stack stack;
  auto sim = stack.simulator(testOptions());
  auto world = std::make_shared<FlightWorld>(smallForest());
  const Vec3 start(-5, 0, 1.5), goal(5, 0, 1.5);
  const FlightResult& r = sim.fly(world, start, goal);
  ASSERT_TRUE(r.reachedGoal()) << r.reason;
  EXPECT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_GE(r.min_clearance, stack.vehicle.radius);
  // Clearance judged independently along the logged path.
  for (const auto& s : r.samples) ASSERT_GE(world->scene.primitiveDistance(s.p), 0.15) << s.t;
  EXPECT_LE((r.samples.back().p - goal).norm(), testOptions().goal_tolerance);
  EXPECT_GT(r.path_length, 10.0);
  EXPECT_GE(r.replans, 3u);  // the initial plan, then receding-horizon replans
  EXPECT_LE(r.max_speed, stack.vehicle.max_vel * 1.01);
  EXPECT_GT(r.frames.size(), 15u);
  EXPECT_GT(stack.map->stats().occupied_voxels, 0u);  // the map was built from frames
  // The map started unknown: a far corner it never saw stays unknown. Behind the start: the
  // goal's corners are in view of the last approach, depending on its heading.
  EXPECT_EQ(stack.map->occupancy(Vec3(-5.9, 3.9, 2.9)), Occupancy::kUnknown);
  expectContinuousReplans(r, stack.vehicle, testOptions().step);
}

TEST(Flight, ObstacleAppearingAheadIsSeenAvoidedAndTriggersAReplan) {
  Stack stack;
  FlightOptions options = testOptions();
  auto sim = stack.simulator(options);
  const Scene empty = emptyScene(Vec3(14, 8, 3));
  const Vec3 start(-6, 0, 1.5), goal(6, 0, 1.5);
  sim.begin(std::make_shared<FlightWorld>(empty), start, goal);
  while (!sim.finished() && sim.position().x() < -2.5) sim.step();
  ASSERT_FALSE(sim.finished()) << sim.result().reason;
  const double speed = sim.reference().v.norm();
  ASSERT_GT(speed, 1.0) << "the vehicle should be cruising";
  // A trunk appears 4 m ahead, right on the straight path: inside the camera's 5 m, and
  // far enough to swerve at 2 m/s and 1 m/s^2 after the two hits a voxel needs to turn
  // occupied (at 2.5 m, neither swerving nor braking would avoid it).
  Scene changed = empty;
  Cylinder trunk;
  const Vec3 ahead = sim.position() + 4.0 * sim.reference().v.normalized();
  trunk.axis = Vec3(ahead.x(), ahead.y(), 0.0);
  trunk.radius = 0.3;
  trunk.z_max = 3.0;
  changed.cylinders.push_back(trunk);
  const auto world = std::make_shared<FlightWorld>(changed);
  // Without a replan the current trajectory would hit it.
  ASSERT_TRUE(sim.trajectory());
  double closest = 1e9;
  for (double t = sim.time() - sim.trajectoryStart(); t <= sim.trajectory()->duration(); t += 0.01)
    closest = std::min(closest, trunk.distance(sim.trajectory()->sample(t).p));
  ASSERT_LT(closest, stack.vehicle.radius);
  const double t_appear = sim.time();
  const std::size_t frames_before = sim.result().frames.size();
  sim.setWorld(world);
  while (!sim.finished()) sim.step();
  const FlightResult& r = sim.result();
  ASSERT_TRUE(r.success()) << r.reason;
  // Seen: the first frame afterwards has hits, and the map marks the trunk occupied.
  ASSERT_GT(r.frames.size(), frames_before);
  EXPECT_GT(r.frames[frames_before].hits, 0u);
  EXPECT_GT(stack.map->stats().occupied_voxels, 0u);  // the world had nothing else
  // Triggered a replan for the collision ahead within five frames (a voxel turns occupied
  // at its second hit, and the test camera's rays are 13 cm apart at 4 m, so they do not
  // land in the same voxel every frame); when that plan failed, the vehicle braked.
  const ReplanRecord* trigger = nullptr;
  for (const auto& rec : r.replan_log)
    if (!trigger && rec.reason == ReplanReason::kCollisionAhead && rec.t >= t_appear)
      trigger = &rec;
  ASSERT_TRUE(trigger) << "no replan for the trunk";
  EXPECT_LE(trigger->t, t_appear + 5.0 / options.sensor_rate_hz + 1e-9);
  EXPECT_TRUE(trigger->success || trigger->braked);
  // Avoided, against the truth.
  for (const auto& s : r.samples) {
    if (s.t >= t_appear) {
      ASSERT_GE(trunk.distance(s.p), stack.vehicle.radius) << s.t;
    }
  }
  expectContinuousReplans(r, stack.vehicle, options.step);
}

TEST(Flight, UnreachableGoalEndsAtTheTimeLimitWithoutCollision) {
  Stack stack(5000);  // each failed replan ends after 5,000 nodes
  FlightOptions options = testOptions();
  options.time_limit = 8.0;
  auto sim = stack.simulator(options);
  Scene scene = emptyScene(Vec3(10, 6, 3));
  Wall wall;  // across the whole map, floor to ceiling
  wall.base = Vec3(1.0, 0.0, 0.0);
  wall.yaw = 0.5 * 3.14159265358979323846;
  wall.length = 8.0;
  wall.thickness = 0.3;
  wall.height = 3.0;
  scene.walls.push_back(wall);
  const auto world = std::make_shared<FlightWorld>(scene);
  const FlightResult& r = sim.fly(world, Vec3(-4, 0, 1.5), Vec3(4, 0, 1.5));
  EXPECT_EQ(r.status, FlightStatus::kTimeLimit);
  EXPECT_FALSE(r.success());
  EXPECT_NE(r.reason.find("time limit"), std::string::npos) << r.reason;
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_GE(r.min_clearance, stack.vehicle.radius);
  EXPECT_GT(r.failed_replans, 0u);
  expectContinuousReplans(r, stack.vehicle, options.step);
}

TEST(Flight, LagTrackingAndLidarReachTheGoal) {
  Stack stack;
  FlightOptions options = testOptions();
  options.sensor = SensorKind::kLidar;
  options.lidar.rays_horizontal = 120;
  options.lidar.rays_vertical = 8;
  options.lidar.max_range = 6.0;
  options.tracking = TrackingMode::kLag;
  options.lag_time_constant = 0.1;
  auto sim = stack.simulator(options);
  const auto world = std::make_shared<FlightWorld>(smallForest());
  const FlightResult& r = sim.fly(world, Vec3(-5, 0, 1.5), Vec3(5, 0, 1.5));
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_NE(r.sensor.find("lidar"), std::string::npos);
  // The vehicle lags its reference, but by no more than v * tau and some.
  double lag = 0.0;
  for (const auto& s : r.samples) lag = std::max(lag, (s.p - s.reference.p).norm());
  EXPECT_GT(lag, 0.01);
  EXPECT_LT(lag, stack.vehicle.max_vel * options.lag_time_constant * 1.5);
}

/// configs/fly/forest_40m.yaml's flight: 40 m diagonally through the paper's medium forest with
/// its camera (perfect tracking).
const FlightResult& flyForest40(FlightSimulator* sim, std::uint64_t seed) {
  SceneOptions o;
  o.generator = "forest";
  o.density = Density::kMedium;
  o.size = Vec3(40, 40, 5);
  o.seed = seed;
  const Vec3 start(-14.14, -14.14, 1.5), goal(14.14, 14.14, 1.5);
  o.keep_out = {start, goal};
  const auto world = std::make_shared<FlightWorld>(generateScene(o));
  return sim->fly(world, start, goal);
}

FlightOptions forest40Options() {
  FlightOptions options = testOptions();
  options.camera.width = 160;
  options.camera.height = 120;
  options.camera.max_range = 5.0;
  options.camera.noise.quadratic = 0.005;
  options.time_limit = 120.0;
  return options;
}

// Issue 22: replans from a moving start whose optimised trajectory breaks a limit by a margin
// of a per cent or two were rejected, and the flight flew the search's trajectory (d_sear's
// clearance only). forest_40m's flight (before issue 22, in this test: 8 of 45 attempts flew
// the search's trajectory): no attempt may fail on the limits, none may fly the search's
// trajectory.
TEST(Flight, NoReplanFailsOnALimitMarginInTheMediumForest) {
  Stack stack;
  auto sim = stack.simulator(forest40Options());
  const FlightResult& r = flyForest40(&sim, 7);
  ASSERT_TRUE(r.success()) << r.reason;
  std::size_t on_limits = 0, fallbacks = 0;
  for (const ReplanRecord& rec : r.replan_log) {
    if (rec.message.find("dynamic limits exceeded") != std::string::npos) ++on_limits;
    if (rec.used_search_fallback) ++fallbacks;
  }
  EXPECT_EQ(on_limits, 0u) << "of " << r.replan_log.size() << " attempts";
  EXPECT_EQ(fallbacks, 0u) << "of " << r.replan_log.size() << " attempts";
  EXPECT_GE(r.replan_log.size(), 10u);
  // Limits held by the flown reference (perfect tracking: the vehicle is the reference).
  EXPECT_LE(r.max_speed, stack.vehicle.max_vel * 1.01);
}

// Issue 22: flights drifted down toward space no frame had shown. forest_40m's flight with scene
// seed 3 went down to 0.77 m and spent 10 % of its time below 1.0 m before planner.preferred_z
// (1.33 m and none after, with the pull toward 1.5 m of Stack).
TEST(Flight, KeepsNearItsHeightWhereTheSensorLooks) {
  Stack stack;
  auto sim = stack.simulator(forest40Options());
  const FlightResult& r = flyForest40(&sim, 3);
  ASSERT_TRUE(r.success()) << r.reason;
  std::size_t below = 0;
  double z_min = 1e9;
  for (const FlightSample& s : r.samples) {
    below += s.p.z() < 1.0 ? 1 : 0;
    z_min = std::min(z_min, s.p.z());
  }
  EXPECT_GT(z_min, 1.0);
  EXPECT_LT(static_cast<double>(below) / static_cast<double>(r.samples.size()), 0.02);
}

// Issue 22: the heading reference stepped (the velocity's heading at once), and a controller
// answered with a climb and a fall. The quadrotor model, started facing 2.15 rad away from the
// goal as in the report, leaves its altitude on the old rule and keeps it on the filtered one,
// whose yaw never turns faster than its limit.
TEST(Flight, AQuadrotorLeavesItsAltitudeOnASteppedHeadingAndKeepsItOnTheFilteredOne) {
  for (const bool stepped : {true, false}) {
    SCOPED_TRACE(stepped ? "stepped heading" : "filtered heading");
    Stack stack;
    FlightOptions options = testOptions();
    options.tracking = TrackingMode::kQuadrotor;
    options.start_yaw = 2.15;  // the goal lies along +x
    if (stepped) options.yaw.max_rate = 0.0;
    auto sim = stack.simulator(options);
    const auto world = std::make_shared<FlightWorld>(emptyScene(Vec3(12, 8, 3)));
    const FlightResult& r = sim.fly(world, Vec3(-5, 0, 1.5), Vec3(5, 0, 1.5));
    double dz = 0.0, tracking_error = 0.0;
    for (const FlightSample& s : r.samples) {
      dz = std::max(dz, std::abs(s.p.z() - 1.5));
      tracking_error = std::max(tracking_error, (s.p - s.reference.p).norm());
    }
    if (stepped) {
      EXPECT_GT(dz, 0.3);
      EXPECT_GT(r.max_yaw_rate, 10.0);  // one step of 2.15 rad in 10 ms
    } else {
      EXPECT_TRUE(r.success()) << r.reason;
      EXPECT_LT(dz, 0.1);
      EXPECT_LT(tracking_error, 0.2);  // tracks its reference
      EXPECT_LE(r.max_yaw_rate, options.yaw.max_rate * 1.001);
      EXPECT_EQ(r.samples_outside_workspace, 0u);
    }
  }
}

TEST(Flight, BrakingTrajectoryStopsWithinTheLimits) {
  const Vehicle vehicle{2.0, 1.0, 0.15};
  State s;
  s.p = Vec3(1, 2, 1.5);
  s.v = Vec3(2.0, 0.0, 0.0);
  s.a = Vec3(0.0, 0.5, 0.0);
  const PolyTrajectory brake = FlightSimulator::brakingTrajectory(s, vehicle);
  const TrajectorySample first = brake.sample(0.0), last = brake.sample(brake.duration());
  EXPECT_LT((first.p - s.p).norm(), 1e-9);
  EXPECT_LT((first.v - s.v).norm(), 1e-9);
  EXPECT_LT((first.a - s.a).norm(), 1e-9);
  EXPECT_LT(last.v.norm(), 1e-9);
  EXPECT_LT(last.a.norm(), 1e-9);
  for (double t = 0; t <= brake.duration(); t += 0.01) {
    const TrajectorySample x = brake.sample(t);
    EXPECT_LE(x.a.norm(), vehicle.max_acc * 1.002) << t;
    EXPECT_LE(x.v.norm(), vehicle.max_vel * 1.002) << t;
  }
  // Not much longer than the ideal stop v / a_max.
  EXPECT_LT(brake.duration(), 2.0 * 2.0 / vehicle.max_acc);
}

TEST(Flight, LocalGoalIsOnTheLineAndMovedOutOfObstacles) {
  Stack stack;
  Map& map = *stack.map;
  map.reset(Box3(Vec3(-6, -6, 0), Vec3(6, 6, 3)));
  const Vec3 p(-5, 0, 1.5), goal(5, 0, 1.5);
  bool moved = true;
  const Vec3 g = FlightSimulator::localGoal(map, p, goal, 5.0, 0.3, 2.0, &moved);
  EXPECT_LT((g - Vec3(0, 0, 1.5)).norm(), 1e-12);
  EXPECT_FALSE(moved);
  EXPECT_LT((FlightSimulator::localGoal(map, Vec3(3, 0, 1.5), goal, 5.0, 0.3, 2.0) - goal).norm(),
            1e-12);
  // A block of obstacles around the nominal local goal.
  PointList block;
  for (double x = -0.35; x <= 0.36; x += 0.1)
    for (double y = -0.35; y <= 0.36; y += 0.1)
      for (double z = 1.15; z <= 1.86; z += 0.1) block.emplace_back(x, y, z);
  map.insertObstacles(block);
  const Vec3 h = FlightSimulator::localGoal(map, p, goal, 5.0, 0.3, 2.0, &moved);
  EXPECT_TRUE(moved);
  EXPECT_FALSE(map.isInflatedOccupied(h));
  const DistanceResult d = map.longTermDistance(h);
  EXPECT_TRUE(!d.valid || d.distance >= 0.3) << d.distance;
  EXPECT_LT((h - Vec3(0, 0, 1.5)).norm(), 1.0);
}

TEST(FlightOptions, FromTheFlySection) {
  ParamSet p = ParamSet::defaults(flySchema(), "section 'fly'");
  FlightOptions o = FlightOptions::fromParams(p);
  EXPECT_EQ(o.sensor, SensorKind::kDepthCamera);
  EXPECT_DOUBLE_EQ(o.loop.horizon, 5.0);
  EXPECT_EQ(o.camera.width, 160);
  EXPECT_DOUBLE_EQ(o.lidar.elevation_max_deg, 52.0);
  p.set("sensor", std::string("lidar"));
  p.set("tracking", std::string("lag"));
  o = FlightOptions::fromParams(p);
  EXPECT_EQ(o.sensor, SensorKind::kLidar);
  EXPECT_EQ(o.tracking, TrackingMode::kLag);
  EXPECT_EQ(o.makeSensor().rayCount(), 360u * 32u);
  p.set("step", 0.2);  // longer than a frame at 15 Hz
  EXPECT_THROW(FlightOptions::fromParams(p), ConfigError);
  p.set("step", 0.01);
  p.set("lidar_elevation_min", 60.0);
  EXPECT_THROW(FlightOptions::fromParams(p), ConfigError);
}

TEST(TimingStats, MedianAndNearestRankPercentile) {
  const TimingStats s = timingStats({5, 1, 4, 2, 3, 10, 9, 8, 7, 6});
  EXPECT_EQ(s.count, 10u);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  EXPECT_DOUBLE_EQ(s.p90, 9.0);  // 9 of the 10 values are at most 9
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  EXPECT_DOUBLE_EQ(timingStats({3}).p90, 3.0);
  EXPECT_EQ(timingStats({}).count, 0u);
}

// ------------------------------------------------------------------ escape ---
// Issue 17, fault 4: a vehicle closer than d_sear to an obstacle (the searchers refuse that
// start) always escapes, within the limits and never nearer the obstacle, and every searcher
// can plan from where it ends.

namespace {

enum class Obstacle { kWall, kPole, kPolePair };

/// Voxel centres (0.1 m map from the origin) of the obstacle, and a start `delta` from it:
/// a wall x = 0.05; a pole along z at (0.05, 1.05); a pole with a second one behind the
/// start, so that straight away from the first leads into the second.
PointList obstacleAndStart(Obstacle kind, double delta, Vec3* start) {
  PointList pts;
  const double z0 = 1.05;
  if (kind == Obstacle::kWall) {
    for (double y = 0.05; y < 2.1; y += 0.1)
      for (double z = 0.05; z < 2.1; z += 0.1) pts.emplace_back(0.05, y, z);
  } else {
    for (double z = 0.05; z < 2.1; z += 0.1) pts.emplace_back(0.05, 1.05, z);
    if (kind == Obstacle::kPolePair)
      for (double z = 0.05; z < 2.1; z += 0.1) pts.emplace_back(0.05 + delta + 0.25, 1.05, z);
  }
  *start = Vec3(0.05 + delta, 1.05, z0);
  return pts;
}

}  // namespace

TEST(Escape, FromCloserThanDsearToAWallAPoleAndBetweenTwoPoles) {
  Stack stack;
  const double clearance = 0.2 + 0.1;  // d_sear plus a voxel, as `poiplan fly` sets it
  for (const Obstacle kind : {Obstacle::kWall, Obstacle::kPole, Obstacle::kPolePair}) {
    for (const double delta : {0.05, 0.1, 0.19}) {
      SCOPED_TRACE(::testing::Message() << "obstacle " << int(kind) << ", delta " << delta);
      Vec3 start;
      const PointList pts = obstacleAndStart(kind, delta, &start);
      stack.map->reset(Box3(Vec3(-2, -1, 0), Vec3(3, 3, 2.1)));
      stack.map->insertObstacles(pts);
      const DistanceResult d0 = stack.map->longTermDistance(start);
      ASSERT_TRUE(d0.valid);
      ASSERT_NEAR(d0.distance, delta, 1e-9);
      // The searcher refuses it.
      const SearchResult refused = stack.searcher->search(*stack.map, State{start},
                                                         State{start + Vec3(1.5, 0, 0)},
                                                         Deadline());
      EXPECT_EQ(refused.status, SearchStatus::kStartInfeasible);
      const auto escape =
          FlightSimulator::escapeTrajectory(*stack.map, State{start}, stack.vehicle, clearance);
      ASSERT_TRUE(escape) << "no escape";
      double nearest = 1e9, vmax = 0, amax = 0;
      for (const auto& x : escape->sampleEvery(0.005)) {
        const DistanceResult e = stack.map->longTermDistance(x.p);
        if (e.valid) nearest = std::min(nearest, e.distance);
        vmax = std::max(vmax, x.v.norm());
        amax = std::max(amax, x.a.norm());
      }
      EXPECT_GE(nearest, delta - 2e-3);  // never nearer than it started
      EXPECT_LE(vmax, stack.vehicle.max_vel * 1.001);
      EXPECT_LE(amax, stack.vehicle.max_acc * 1.002);
      const auto end = escape->sample(escape->duration());
      EXPECT_LT(end.v.norm(), 1e-9);
      const DistanceResult e = stack.map->longTermDistance(end.p);
      EXPECT_TRUE(!e.valid || e.distance >= clearance - 1e-9) << e.distance;
      // Every searcher plans from there.
      for (const char* name : {"hybrid_astar", "astar", "jps", "ompl"}) {
        bool built = false;
        for (const auto& info : stack.registry->plugins()) built |= info.descriptor.name == name;
        if (!built) continue;
        ParamSet p = ParamSet::defaults(stack.registry->find(PluginKind::kSearcher, name)
                                            .descriptor.schema, name);
        p.set("d_sear", 0.2);
        p.set("time_budget_ms", 0.0);
        if (std::string(name) == "ompl") p.set("max_iterations", std::int64_t{2000});
        PluginContext ctx;
        ctx.vehicle = stack.vehicle;
        auto searcher = stack.registry->makeSearcher(name, p, ctx);
        const Vec3 goal = end.p + (end.p - start).normalized() * 1.0;
        const SearchResult r = searcher->search(*stack.map, State{end.p}, State{goal}, Deadline());
        EXPECT_NE(r.status, SearchStatus::kStartInfeasible) << name << ": " << r.message;
      }
    }
  }
}
