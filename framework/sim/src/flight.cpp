#include "poiplan/sim/flight.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "poiplan/cpu_clock.hpp"
#include "poiplan/deadline.hpp"
#include "poiplan/error.hpp"
#include "poiplan/safety.hpp"

namespace poiplan::sim {


namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kYawSpeed = 0.1;         // [m/s] below this the heading is held
constexpr double kTimeEpsilon = 1e-9;     // [s] for comparing simulated times
constexpr double kPathSampleStep = 0.05;  // [s] sampling of the remaining path's length
constexpr int kLocalGoalDirections = 16;
constexpr double kLimitSlack = 1e-3;  // relative, as the safety check's tolerance
constexpr int kBrakingSteps = 200;
constexpr double kStopMargin = 0.2;   // [s] of trajectory time kept between a stop and danger
constexpr double kEscapeSpeed = 0.3;  // [m/s] below this a refused start escapes

/// The part of a trajectory from t0 on, as a trajectory of its own (a view).
class TrajectoryTail final : public Trajectory {
 public:
  TrajectoryTail(const Trajectory& base, double t0)
      : base_(base), t0_(std::clamp(t0, 0.0, base.duration())) {}
  double duration() const override { return base_.duration() - t0_; }
  TrajectorySample sample(double t) const override {
    TrajectorySample s = base_.sample(t0_ + std::clamp(t, 0.0, duration()));
    s.t = t;
    return s;
  }

 private:
  const Trajectory& base_;
  double t0_;
};

/// A trajectory slowed to a stop along its own path from t0 on: its time runs at the rate
/// sigma(t) = 1 - 3u^2 + 2u^3, u = t / T, which keeps position, velocity and acceleration
/// continuous at the start and comes to rest at T, after T / 2 of the original's time.
class RetimedStop final : public Trajectory {
 public:
  RetimedStop(std::shared_ptr<const Trajectory> base, double t0, double T)
      : base_(std::move(base)), t0_(t0), T_(T) {}
  double duration() const override { return T_; }
  TrajectorySample sample(double t) const override {
    t = std::clamp(t, 0.0, T_);
    const double u = t / T_;
    const double sigma = 1.0 - 3.0 * u * u + 2.0 * u * u * u;
    const double dsigma = (-6.0 * u + 6.0 * u * u) / T_;
    const double ddsigma = (-6.0 + 12.0 * u) / (T_ * T_);
    const double tau = T_ * (u - u * u * u + 0.5 * u * u * u * u);  // integral of sigma
    const TrajectorySample b = base_->sample(t0_ + tau);
    TrajectorySample s;
    s.t = t;
    s.p = b.p;
    s.v = b.v * sigma;
    s.a = b.a * (sigma * sigma) + b.v * dsigma;
    s.j = b.j * (sigma * sigma * sigma) + b.a * (3.0 * sigma * dsigma) + b.v * ddsigma;
    return s;
  }
  /// Original time at which the stop is reached, from t0.
  double stopOffset() const { return 0.5 * T_; }

 private:
  std::shared_ptr<const Trajectory> base_;
  double t0_, T_;
};

/// The quickest RetimedStop of `base` from t0 (by steps of 10 %) whose sampled
/// acceleration keeps the limit (speed only falls).
std::shared_ptr<RetimedStop> stopAlong(const std::shared_ptr<const Trajectory>& base, double t0,
                                       const Vehicle& vehicle) {
  const TrajectorySample s0 = base->sample(t0);
  const double a_cap = std::max(vehicle.max_acc, s0.a.norm()) * (1.0 + kLimitSlack);
  double T = std::max(0.2, 2.0 * s0.v.norm() / vehicle.max_acc);
  std::shared_ptr<RetimedStop> stop;
  for (int i = 0; i < kBrakingSteps; ++i, T *= 1.1) {
    stop = std::make_shared<RetimedStop>(base, t0, T);
    bool ok = true;
    for (int k = 0; k <= 100 && ok; ++k) ok = stop->sample(T * k / 100.0).a.norm() <= a_cap;
    if (ok) break;
  }
  return stop;
}

double pathLength(const Trajectory& traj) {
  double length = 0.0;
  Vec3 prev = traj.sample(0.0).p;
  const double T = traj.duration();
  for (double t = kPathSampleStep; t < T + kPathSampleStep; t += kPathSampleStep) {
    const Vec3 p = traj.sample(std::min(t, T)).p;
    length += (p - prev).norm();
    prev = p;
  }
  return length;
}

/// Scales v and a onto the limits when they exceed them (by the sampling slack of a
/// validated trajectory at most), so that the searcher accepts the start state.
State withinLimits(State s, const Vehicle& vehicle) {
  const double speed = s.v.norm(), acc = s.a.norm();
  if (speed > vehicle.max_vel) s.v *= vehicle.max_vel / speed;
  if (acc > vehicle.max_acc) s.a *= vehicle.max_acc / acc;
  return s;
}

}  // namespace

// ------------------------------------------------------------------ schema ---

const ParamSchema& flySchema() {
  static const ParamSchema schema = [] {
    const FlightOptions d;
    const DepthCameraConfig c;
    const LidarConfig l;
    return ParamSchema()
        .addString("sensor", "depth", {"depth", "lidar"},
                   "simulated sensor: a pinhole depth camera (RealSense D455-like) or a "
                   "360-degree LiDAR (Livox MID-360-like)")
        .addDouble("rate", d.sensor_rate_hz, 1.0, 100.0, "Hz", "sensor frames per second")
        .addInt("seed", static_cast<std::int64_t>(d.seed), 0, std::nullopt, "",
                "seed of the range noise and of the LiDAR's pattern shifts")
        .addDouble("camera_fov_horizontal", c.fov_horizontal_deg, 1.0, 179.0, "deg",
                   "depth camera: horizontal field of view")
        .addDouble("camera_fov_vertical", c.fov_vertical_deg, 1.0, 179.0, "deg",
                   "depth camera: vertical field of view")
        .addInt("camera_width", c.width, 1, 4096, "px", "depth camera: pixels across")
        .addInt("camera_height", c.height, 1, 4096, "px", "depth camera: pixels down")
        .addDouble("camera_range", c.max_range, 0.1, 100.0, "m",
                   "depth camera: range along each ray; farther is no return")
        .addDouble("lidar_fov_horizontal", l.fov_horizontal_deg, 1.0, 360.0, "deg",
                   "LiDAR: horizontal field of view, centred ahead")
        .addDouble("lidar_elevation_min", l.elevation_min_deg, -90.0, 90.0, "deg",
                   "LiDAR: lowest elevation of its rays")
        .addDouble("lidar_elevation_max", l.elevation_max_deg, -90.0, 90.0, "deg",
                   "LiDAR: highest elevation of its rays")
        .addInt("lidar_rays_horizontal", l.rays_horizontal, 1, 100000, "",
                "LiDAR: rays per revolution")
        .addInt("lidar_rays_vertical", l.rays_vertical, 1, 1000, "", "LiDAR: rays per column")
        .addDouble("lidar_range", l.max_range, 0.1, 200.0, "m", "LiDAR: range")
        .addBool("lidar_shift_pattern", l.shift_pattern,
                 "LiDAR: shift the ray grid by a fraction of its spacing every frame "
                 "(fills the gaps like a non-repetitive scan)")
        .addDouble("noise_stddev", c.noise.stddev, 0.0, 10.0, "m",
                   "range noise: constant part of the standard deviation")
        .addDouble("noise_quadratic", c.noise.quadratic, 0.0, 10.0, "1/m",
                   "range noise: part growing with range^2 (stereo depth; D455 about 0.005)")
        .addDouble("horizon", d.horizon, 0.1, 1000.0, "m",
                   "planning horizon: distance to the local goal")
        .addDouble("replan_interval", d.replan_interval, 0.01, 1000.0, "s",
                   "replan on a timer at least this often (unless the trajectory ends at the goal)")
        .addDouble("replan_distance", d.replan_distance, 0.0, 1000.0, "m",
                   "replan when less than this path is left on a trajectory that does not end "
                   "at the goal")
        .addDouble("goal_tolerance", d.goal_tolerance, 0.001, 100.0, "m",
                   "the flight ends when the vehicle is this close to the goal")
        .addDouble("time_limit", d.time_limit, 0.1, 100000.0, "s",
                   "simulated time after which the flight is given up")
        .addDouble("step", d.step, 0.0001, 1.0, "s", "control and log step")
        .addString("tracking", "perfect", {"perfect", "lag"},
                   "how the vehicle follows the reference: exactly, or with a first-order lag")
        .addDouble("lag_time_constant", d.lag_time_constant, 0.001, 10.0, "s",
                   "time constant of the first-order lag")
        .addBool("keep_pois", d.keep_pois,
                 "keep POIs from one replan to the next (default: clear them before each)")
        .addDouble("local_goal_search", d.local_goal_search, 0.0, 100.0, "m",
                   "farthest a blocked local goal is moved to free space")
        .addDouble("stall_time", d.stall_time, 0.0, 100000.0, "s",
                   "the flight ends as 'stalled' when for this long the vehicle has not come "
                   "stall_progress nearer the goal than ever before; 0: never")
        .addDouble("stall_progress", d.stall_progress, 0.001, 100.0, "m",
                   "what counts as progress toward the goal for stall_time");
  }();
  return schema;
}

FlightOptions FlightOptions::fromParams(const ParamSet& p) {
  FlightOptions o;
  o.sensor = p.getString("sensor") == "lidar" ? SensorKind::kLidar : SensorKind::kDepthCamera;
  o.sensor_rate_hz = p.getDouble("rate");
  o.seed = static_cast<std::uint64_t>(p.getInt("seed"));
  o.camera.fov_horizontal_deg = p.getDouble("camera_fov_horizontal");
  o.camera.fov_vertical_deg = p.getDouble("camera_fov_vertical");
  o.camera.width = static_cast<int>(p.getInt("camera_width"));
  o.camera.height = static_cast<int>(p.getInt("camera_height"));
  o.camera.max_range = p.getDouble("camera_range");
  o.lidar.fov_horizontal_deg = p.getDouble("lidar_fov_horizontal");
  o.lidar.elevation_min_deg = p.getDouble("lidar_elevation_min");
  o.lidar.elevation_max_deg = p.getDouble("lidar_elevation_max");
  o.lidar.rays_horizontal = static_cast<int>(p.getInt("lidar_rays_horizontal"));
  o.lidar.rays_vertical = static_cast<int>(p.getInt("lidar_rays_vertical"));
  o.lidar.max_range = p.getDouble("lidar_range");
  o.lidar.shift_pattern = p.getBool("lidar_shift_pattern");
  const RangeNoise noise{p.getDouble("noise_stddev"), p.getDouble("noise_quadratic")};
  o.camera.noise = noise;
  o.lidar.noise = noise;
  o.horizon = p.getDouble("horizon");
  o.replan_interval = p.getDouble("replan_interval");
  o.replan_distance = p.getDouble("replan_distance");
  o.goal_tolerance = p.getDouble("goal_tolerance");
  o.time_limit = p.getDouble("time_limit");
  o.step = p.getDouble("step");
  o.tracking = p.getString("tracking") == "lag" ? TrackingMode::kLag : TrackingMode::kPerfect;
  o.lag_time_constant = p.getDouble("lag_time_constant");
  o.keep_pois = p.getBool("keep_pois");
  o.local_goal_search = p.getDouble("local_goal_search");
  o.stall_time = p.getDouble("stall_time");
  o.stall_progress = p.getDouble("stall_progress");
  if (o.step * o.sensor_rate_hz > 1.0 + 1e-9)
    throw ConfigError(
        fmt::format("fly.step = {:g} s is longer than a sensor period (fly.rate = "
                    "{:g} Hz); use a step of at most {:g} s",
                    o.step, o.sensor_rate_hz, 1.0 / o.sensor_rate_hz));
  if (o.lidar.elevation_min_deg >= o.lidar.elevation_max_deg)
    throw ConfigError(
        fmt::format("fly.lidar_elevation_min = {:g} deg must be below "
                    "fly.lidar_elevation_max = {:g} deg",
                    o.lidar.elevation_min_deg, o.lidar.elevation_max_deg));
  (void)o.makeSensor();  // the sensor's own checks
  return o;
}

SimulatedSensor FlightOptions::makeSensor() const {
  return sensor == SensorKind::kLidar ? SimulatedSensor::lidar(lidar, seed)
                                      : SimulatedSensor::depthCamera(camera, seed);
}

// ------------------------------------------------------------------- world ---

FlightWorld::FlightWorld(Scene s) : scene(std::move(s)), truth(scene.points), raycast(scene) {}

double FlightWorld::clearance(const Vec3& p) const {
  return scene.hasPrimitives() ? scene.primitiveDistance(p) : truth.distance(p);
}

const char* FlightWorld::clearanceReference() const {
  return scene.hasPrimitives() ? "primitives" : "points";
}

// ------------------------------------------------------------------ names ---

const char* toString(ReplanReason reason) {
  switch (reason) {
    case ReplanReason::kInitial:
      return "initial";
    case ReplanReason::kTimer:
      return "timer";
    case ReplanReason::kHorizonEnd:
      return "horizon_end";
    case ReplanReason::kCollisionAhead:
      return "collision_ahead";
  }
  return "?";
}

const char* toString(FlightStatus status) {
  switch (status) {
    case FlightStatus::kFlying:
      return "flying";
    case FlightStatus::kReachedGoal:
      return "reached_goal";
    case FlightStatus::kTimeLimit:
      return "time_limit";
    case FlightStatus::kStalled:
      return "stalled";
  }
  return "?";
}

TimingStats timingStats(std::vector<double> v) {
  TimingStats s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  // The nearest-rank 90th percentile: the smallest value at least 90 % of them do not exceed.
  s.p90 = v[std::min(n - 1, static_cast<std::size_t>(std::ceil(0.9 * static_cast<double>(n))) - 1)];
  s.max = v.back();
  return s;
}

// --------------------------------------------------------------- simulator ---

FlightSimulator::FlightSimulator(Map& map, Searcher& searcher, Optimizer& optimizer,
                                 const Vehicle& vehicle, PlannerOptions planner,
                                 FlightOptions options, ComponentNames names)
    : map_(map),
      vehicle_(vehicle),
      options_(std::move(options)),
      safety_(planner.safety),
      planner_options_(planner),
      planner_(map, searcher, optimizer, vehicle, std::move(planner), std::move(names)) {}

FlightSimulator::~FlightSimulator() = default;

Vec3 FlightSimulator::localGoal(const Map& map, const Vec3& p, const Vec3& goal, double horizon,
                                double clearance, double search_radius, bool* moved) {
  if (moved) *moved = false;
  const Vec3 to_goal = goal - p;
  const double distance = to_goal.norm();
  const Vec3 nominal = distance <= horizon ? goal : Vec3(p + to_goal * (horizon / distance));
  const Box3 bounds = map.bounds();
  const auto free = [&](const Vec3& c) {
    if (!bounds.contains(c) || map.isInflatedOccupied(c)) return false;
    const DistanceResult d = map.longTermDistance(c);
    return !(d.valid && d.distance < clearance);
  };
  if (free(nominal)) return nominal;
  if (moved) *moved = true;
  const double r0 = map.resolution();
  for (double r = r0; r <= search_radius + 1e-9; r += r0) {
    double best = kInf;
    Vec3 best_c = nominal;
    const auto consider = [&](const Vec3& c) {
      const double d = (c - goal).norm();
      if (d < best && free(c)) {
        best = d;
        best_c = c;
      }
    };
    for (int k = 0; k < kLocalGoalDirections; ++k) {
      const double a = 2.0 * kPi * k / kLocalGoalDirections;
      consider(nominal + r * Vec3(std::cos(a), std::sin(a), 0.0));
    }
    consider(nominal + r * Vec3::UnitZ());
    consider(nominal - r * Vec3::UnitZ());
    if (std::isfinite(best)) return best_c;
  }
  // Nothing free around it: the first free point on the way back to the vehicle.
  const double back = (nominal - p).norm();
  for (double s = r0; s < back; s += r0) {
    const Vec3 c = nominal + (p - nominal) * (s / back);
    if (free(c)) return c;
  }
  if (moved) *moved = false;
  return nominal;
}

PolyTrajectory FlightSimulator::brakingTrajectory(const State& s, const Vehicle& vehicle) {
  const double speed = s.v.norm();
  double T = std::max(0.1, speed / vehicle.max_acc);
  const double v_cap = std::max(vehicle.max_vel, speed) * (1.0 + kLimitSlack);
  const double a_cap = std::max(vehicle.max_acc, s.a.norm()) * (1.0 + kLimitSlack);
  PolySegment seg;
  for (int i = 0; i < kBrakingSteps; ++i, T *= 1.1) {
    State stop;
    // Where a smooth stop from (v, a) comes to rest; any point works, this one keeps the
    // profile monotone for a start at constant velocity.
    stop.p = s.p + s.v * (0.5 * T) + s.a * (T * T / 12.0);
    seg = PolySegment::minimumJerk(s, stop, T);
    bool ok = true;
    for (int k = 0; k <= 50 && ok; ++k) {
      const TrajectorySample x = seg.sample(T * k / 50.0);
      ok = x.v.norm() <= v_cap && x.a.norm() <= a_cap;
    }
    if (ok) break;
  }
  return PolyTrajectory({seg});
}

double FlightSimulator::firstUnsafeTime(const Trajectory& traj, double t0) const {
  const TrajectoryTail rest(traj, t0);
  if (rest.duration() < 1e-6) return map_.isInflatedOccupied(rest.sample(0.0).p) ? 0.0 : kInf;
  const SafetyReport report = checkSafety(rest, map_, vehicle_, safety_);
  return report.collision_free ? kInf : std::max(0.0, report.first_unsafe_t);
}

std::optional<PolyTrajectory> FlightSimulator::escapeTrajectory(const Map& map, const State& s,
                                                                const Vehicle& vehicle,
                                                                double clearance) {
  const DistanceResult d = map.longTermDistance(s.p);
  if (!d.valid) return std::nullopt;
  const auto clear = [&](const Vec3& p) {
    if (!map.bounds().contains(p) || map.isInflatedOccupied(p)) return false;
    const DistanceResult e = map.longTermDistance(p);
    return !(e.valid && e.distance < clearance);
  };
  // The shortest minimum-jerk move to rest at `target` within the limits that never comes
  // closer to an obstacle than the start is.
  const auto moveTo = [&](const Vec3& target) -> std::optional<PolyTrajectory> {
    const double length = (target - s.p).norm();
    for (double T = std::max(0.3, 2.0 * std::sqrt(length / vehicle.max_acc)); T < 30.0; T *= 1.1) {
      const PolySegment seg = PolySegment::minimumJerk(s, State{target}, T);
      bool ok = true;
      for (int k = 0; k <= 50 && ok; ++k) {
        const TrajectorySample x = seg.sample(T * k / 50.0);
        ok = x.v.norm() <= vehicle.max_vel && x.a.norm() <= vehicle.max_acc * (1.0 + kLimitSlack);
        const DistanceResult e = map.longTermDistance(x.p);
        ok = ok && (!e.valid || e.distance >= d.distance - 1e-3);
      }
      if (ok) return PolyTrajectory({seg});
    }
    return std::nullopt;
  };
  // Directions to try, best first: straight away from the nearest obstacle (the distance
  // gradient), then that direction turned about the vertical by 30, 60 and 90 degrees either
  // way, then up and down. Between two obstacles the gradient can point at the other one;
  // a turned direction then finds the gap. Each goes far enough to reach `clearance` in free
  // space, and the first whose end is clear and whose move keeps the start's distance wins.
  Vec3 away = d.gradient.norm() > 0.5 ? Vec3(d.gradient.normalized()) : Vec3::UnitX();
  std::vector<Vec3> directions{away};
  const Vec3 flat(away.x(), away.y(), 0.0);
  const Vec3 base = flat.norm() > 1e-6 ? Vec3(flat.normalized()) : Vec3::UnitX();
  for (int deg : {30, -30, 60, -60, 90, -90, 120, -120, 180}) {
    const double a = deg * kPi / 180.0;
    directions.emplace_back(std::cos(a) * base.x() - std::sin(a) * base.y(),
                            std::sin(a) * base.x() + std::cos(a) * base.y(), 0.0);
  }
  directions.push_back(Vec3::UnitZ());
  directions.push_back(-Vec3::UnitZ());
  const double step = clearance - d.distance + map.resolution();
  for (const Vec3& dir : directions) {
    for (const double length : {step, step + clearance}) {
      const Vec3 target = s.p + dir * length;
      if (!clear(target)) continue;
      if (auto move = moveTo(target)) return move;
    }
  }
  return std::nullopt;
}

bool FlightSimulator::restIsSafe() const {
  return !trajectory_ || !std::isfinite(firstUnsafeTime(*trajectory_, t_ - trajectory_t0_));
}

void FlightSimulator::keepOrBrake(ReplanRecord* rec, FlightSample* sample) {
  const double t_rel = t_ - trajectory_t0_;
  const double unsafe_at = firstUnsafeTime(*trajectory_, t_rel);
  if (!std::isfinite(unsafe_at)) return;  // still safe: keep flying it
  if (trajectory_is_stop_) {
    // Already braking: a new stop from here would be the same stop, and nesting stops
    // along stops would make every sample of the trajectory dearer.
    sample->event += ";braking";
    return;
  }
  // A stop along the trajectory's own path reaches rest after stopOffset() of its time.
  const auto along = stopAlong(trajectory_, t_rel, vehicle_);
  const double period = 1.0 / options_.sensor_rate_hz;
  // Started one frame later, the stop would still end before the danger: keep flying
  // and try again then, with one more frame in the map.
  const auto later = stopAlong(trajectory_, t_rel + period, vehicle_);
  if (period + later->stopOffset() + kStopMargin < unsafe_at) {
    sample->event += ";unsafe_ahead";
    return;
  }
  // Brake: along the path, unless that stop is unsafe and a straight one is safe. The path
  // was planned inside the workspace, so its stop stays there; a straight stop is only taken
  // when it does too.
  std::shared_ptr<const Trajectory> straight =
      std::make_shared<PolyTrajectory>(brakingTrajectory(reference_, vehicle_));
  const auto insideWorkspace = [&](const Trajectory& traj) {
    if (!workspace_) return true;
    const Vec3 tol = Vec3::Constant(SafetyOptions::kWorkspaceTolerance);
    const Box3 box(workspace_->min() - tol, workspace_->max() + tol);
    for (const auto& x : traj.sampleEvery(kPathSampleStep))
      if (!box.contains(x.p)) return false;
    return true;
  };
  // A straight stop is taken only when it is safe to its end: one that only meets the danger
  // later may just be slower (a long stop from a state it cannot brake hard from), and it
  // leaves the path that was planned and checked.
  const double along_unsafe = firstUnsafeTime(*along, 0.0);
  std::shared_ptr<const Trajectory> brake = along;
  if (std::isfinite(along_unsafe) && !std::isfinite(firstUnsafeTime(*straight, 0.0)) &&
      insideWorkspace(*straight))
    brake = straight;
  trajectory_ = brake;
  trajectory_t0_ = t_;
  trajectory_to_goal_ = false;
  trajectory_is_stop_ = true;
  rec->braked = true;
  ++result_.brakes;
  sample->event += brake == along ? ";brake_along_path" : ";brake_straight";
}

void FlightSimulator::finish(FlightStatus status, const std::string& reason) {
  result_.status = status;
  result_.reason = reason;
  result_.flight_time = t_;
  result_.final_goal_distance = (p_ - goal_).norm();
}

void FlightSimulator::begin(std::shared_ptr<const FlightWorld> world, const Vec3& start,
                            const Vec3& goal) {
  sensor_ = std::make_unique<SimulatedSensor>(options_.makeSensor());
  world_ = std::move(world);
  map_.reset(world_->scene.bounds);
  result_ = FlightResult{};
  result_.start = start;
  result_.goal = goal;
  result_.sensor = sensor_->description();
  result_.clearance_reference = world_->clearanceReference();
  result_.min_clearance = kInf;
  workspace_.reset();
  if (planner_options_.workspace_bounds)
    workspace_ = SequentialPlanner::workspaceBox(world_->scene.bounds, vehicle_, planner_options_);
  goal_ = goal;
  t_ = 0.0;
  step_index_ = 0;
  next_frame_t_ = 0.0;
  last_attempt_t_ = -kInf;
  reference_ = State{start};
  p_ = start;
  v_ = Vec3::Zero();
  const Vec3 heading = goal - start;
  yaw_ = std::atan2(heading.y(), heading.x());
  in_collision_ = false;
  best_goal_distance_ = (start - goal).norm();
  last_progress_t_ = 0.0;
  trajectory_.reset();
  trajectory_t0_ = 0.0;
  trajectory_to_goal_ = false;
  trajectory_is_stop_ = false;

  FlightSample sample;
  sample.t = 0.0;
  sample.p = p_;
  sample.reference = reference_;
  sample.clearance = world_->clearance(p_);
  result_.min_clearance = sample.clearance;
  if (sample.clearance < vehicle_.radius) {
    in_collision_ = true;
    ++result_.collisions;
  }
  takeFrame(&sample);
  replan(ReplanReason::kInitial, &sample);
  sample.yaw = yaw_;
  sample.replans = result_.replans;
  result_.samples.push_back(sample);
  if ((p_ - goal_).norm() <= options_.goal_tolerance)
    finish(FlightStatus::kReachedGoal, "the start is within the goal tolerance");
}

void FlightSimulator::setWorld(std::shared_ptr<const FlightWorld> world) {
  world_ = std::move(world);
}

void FlightSimulator::takeFrame(FlightSample* sample) {
  const SensorScan scan = sensor_->capture(world_->raycast, sensorPose(p_, yaw_));
  const Stopwatch watch;
  const double cpu0 = threadCpuMs();
  map_.insertFrame(scan.frame);
  FrameRecord f;
  f.t = t_;
  f.update_ms = watch.elapsedMs();
  f.update_cpu_ms = threadCpuMs() - cpu0;
  f.cast_ms = scan.cast_ms;
  const MapStats stats = map_.stats();
  f.occupancy_ms = stats.last_occupancy_ms;
  f.distance_ms = stats.last_distance_ms;
  f.changed_voxels = stats.last_changed_voxels;
  f.move_ms = stats.last_move_ms;
  f.memory_bytes = stats.memory_bytes;
  f.rays = scan.ranges.size();
  f.hits = scan.hits;
  f.trajectory_unsafe = !restIsSafe();
  result_.frames.push_back(f);
  sample->map_ms = f.update_ms;
  sample->map_cpu_ms = f.update_cpu_ms;
  sample->event = "frame";
  next_frame_t_ += 1.0 / options_.sensor_rate_hz;
}

void FlightSimulator::replan(ReplanReason reason, FlightSample* sample) {
  last_attempt_t_ = t_;
  if (!options_.keep_pois) map_.clearPois();
  ReplanRecord rec;
  rec.t = t_;
  rec.reason = reason;
  rec.start = reference_;
  const double clearance =
      std::max(options_.local_goal_clearance, vehicle_.radius + map_.resolution());
  const Stopwatch goal_watch;
  const double goal_cpu0 = threadCpuMs();
  rec.local_goal = localGoal(map_, reference_.p, goal_, options_.horizon, clearance,
                             options_.local_goal_search, &rec.local_goal_moved);
  rec.to_goal = (rec.local_goal - goal_).norm() < 1e-9;
  rec.local_goal_ms = goal_watch.elapsedMs();
  rec.local_goal_cpu_ms = threadCpuMs() - goal_cpu0;
  const Stopwatch watch;
  const double cpu0 = threadCpuMs();
  const PlanResult plan = planner_.plan(withinLimits(reference_, vehicle_), State{rec.local_goal});
  rec.plan_ms = watch.elapsedMs();
  rec.plan_cpu_ms = threadCpuMs() - cpu0;
  rec.pois = plan.pois.size();
  rec.timing = plan.timing;
  rec.success = plan.ok() && plan.trajectory;
  rec.used_search_fallback = rec.success && plan.used_search_fallback;
  sample->plan_ms = rec.plan_ms;
  sample->plan_cpu_ms = rec.plan_cpu_ms;
  sample->event = std::string(rec.success ? "replan:" : "replan_failed:") + toString(reason);
  if (rec.success) {
    trajectory_ = plan.trajectory;
    trajectory_t0_ = t_;
    trajectory_to_goal_ = rec.to_goal;
    trajectory_is_stop_ = false;
    rec.planned_start = trajectory_->sample(0.0).state();
    result_.max_position_jump =
        std::max(result_.max_position_jump, (rec.planned_start.p - rec.start.p).norm());
    result_.max_velocity_jump =
        std::max(result_.max_velocity_jump, (rec.planned_start.v - rec.start.v).norm());
    ++result_.replans;
  } else {
    rec.message = plan.message;
    ++result_.failed_replans;
    if (plan.search.status == SearchStatus::kStartInfeasible &&
        reference_.v.norm() < kEscapeSpeed) {
      // Too close to an obstacle for the searcher to start: step away from it first.
      if (auto escape = escapeTrajectory(map_, reference_, vehicle_, clearance)) {
        trajectory_ = std::make_shared<PolyTrajectory>(std::move(*escape));
        trajectory_t0_ = t_;
        trajectory_to_goal_ = false;
        trajectory_is_stop_ = false;
        rec.escaped = true;
        ++result_.escapes;
        sample->event += ";escape";
      }
    } else if (trajectory_) {
      keepOrBrake(&rec, sample);
    }
  }
  result_.replan_log.push_back(rec);
}

void FlightSimulator::step() {
  if (finished()) return;
  ++step_index_;
  t_ = static_cast<double>(step_index_) * options_.step;
  const double dt = options_.step;

  // Reference and vehicle.
  if (trajectory_) reference_ = trajectory_->sample(t_ - trajectory_t0_).state();
  const Vec3 p_prev = p_;
  if (options_.tracking == TrackingMode::kLag) {
    p_ += (reference_.p - p_) * (1.0 - std::exp(-dt / options_.lag_time_constant));
    v_ = (p_ - p_prev) / dt;
  } else {
    p_ = reference_.p;
    v_ = reference_.v;
  }
  if (reference_.v.norm() > kYawSpeed) yaw_ = std::atan2(reference_.v.y(), reference_.v.x());
  result_.path_length += (p_ - p_prev).norm();
  result_.max_speed = std::max(result_.max_speed, v_.norm());

  FlightSample sample;
  sample.t = t_;
  sample.p = p_;
  sample.v = v_;
  sample.reference = reference_;
  sample.clearance = world_->clearance(p_);
  result_.min_clearance = std::min(result_.min_clearance, sample.clearance);
  const bool colliding = sample.clearance < vehicle_.radius;
  if (colliding && !in_collision_) ++result_.collisions;
  if (colliding) result_.collision_time += dt;
  in_collision_ = colliding;
  const double to_goal = (p_ - goal_).norm();
  if (to_goal <= best_goal_distance_ - options_.stall_progress) {
    best_goal_distance_ = to_goal;
    last_progress_t_ = t_;
  }
  if (workspace_ && !workspace_->contains(p_)) ++result_.samples_outside_workspace;

  const bool at_goal = (p_ - goal_).norm() <= options_.goal_tolerance;
  if (!at_goal && t_ + kTimeEpsilon >= next_frame_t_) {
    // Replanning happens at frames, after the map update, as an onboard planner would.
    takeFrame(&sample);
    const bool unsafe = result_.frames.back().trajectory_unsafe;
    double left = 0.0;
    if (trajectory_) left = pathLength(TrajectoryTail(*trajectory_, t_ - trajectory_t0_));
    // After a failed attempt only the timer retries (or new danger): a failing search
    // tends to fail again until the map changes, and each one costs its whole budget.
    const bool timer_due = t_ - last_attempt_t_ + kTimeEpsilon >= options_.replan_interval;
    const bool last_failed = !result_.replan_log.empty() && !result_.replan_log.back().success;
    if (unsafe) {
      replan(ReplanReason::kCollisionAhead, &sample);
    } else if (!trajectory_to_goal_ && left < options_.replan_distance &&
               (!last_failed || timer_due)) {
      replan(ReplanReason::kHorizonEnd, &sample);
    } else if (!trajectory_to_goal_ && timer_due) {
      replan(ReplanReason::kTimer, &sample);
    }
  }
  sample.yaw = yaw_;
  sample.replans = result_.replans;
  result_.samples.push_back(sample);

  if (at_goal) {
    finish(FlightStatus::kReachedGoal,
           result_.collisions == 0
               ? "reached the goal"
               : fmt::format("reached the goal, but collided {} time(s): true clearance {:.3f} m "
                             "< vehicle radius {:g} m",
                             result_.collisions, result_.min_clearance, vehicle_.radius));
  } else if (t_ + kTimeEpsilon >= options_.time_limit) {
    std::string why = fmt::format("time limit of {:g} s reached {:.2f} m from the goal",
                                  options_.time_limit, (p_ - goal_).norm());
    if (!result_.replan_log.empty() && !result_.replan_log.back().success)
      why += "; last replan failed: " + result_.replan_log.back().message;
    if (result_.collisions > 0) why += fmt::format("; collided {} time(s)", result_.collisions);
    finish(FlightStatus::kTimeLimit, why);
  } else if (options_.stall_time > 0.0 && t_ - last_progress_t_ >= options_.stall_time) {
    std::string why = fmt::format(
        "stalled: in {:g} s the vehicle came less than {:g} m nearer the goal ({:.2f} m from it "
        "then, {:.2f} m now; fly.stall_time, fly.stall_progress)",
        options_.stall_time, options_.stall_progress, best_goal_distance_, (p_ - goal_).norm());
    if (!result_.replan_log.empty() && !result_.replan_log.back().success)
      why += "; last replan failed: " + result_.replan_log.back().message;
    finish(FlightStatus::kStalled, why);
  }
}

const FlightResult& FlightSimulator::fly(std::shared_ptr<const FlightWorld> world,
                                         const Vec3& start, const Vec3& goal) {
  begin(std::move(world), start, goal);
  while (!finished()) step();
  return result_;
}

}  // namespace poiplan::sim
