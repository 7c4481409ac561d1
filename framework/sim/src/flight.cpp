#include "poiplan/sim/flight.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>

#include "poiplan/cpu_clock.hpp"
#include "poiplan/deadline.hpp"
#include "poiplan/param_table.hpp"
#include "poiplan/error.hpp"
#include "poiplan/safety.hpp"

namespace poiplan::sim {


namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTimeEpsilon = 1e-9;  // [s] for comparing simulated times

}  // namespace

// ------------------------------------------------------------------ schema ---

namespace {
/// fly.start_yaw: "goal" -> NaN (facing the goal), or degrees in [-360, 360] -> radians.
double parseStartYawText(const std::string& value) {
  if (value == "goal") return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double deg = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(deg) ||
      std::abs(deg) > 360.0)
    throw ConfigError("is not allowed: 'goal' (facing the goal) or degrees in [-360, 360]");
  return deg * 3.14159265358979323846 / 180.0;
}

ParamSpec spec(const char* name, ParamType type, std::optional<double> min,
               std::optional<double> max, const char* unit, const char* meaning) {
  ParamSpec s;
  s.name = name;
  s.type = type;
  s.min = min;
  s.max = max;
  s.unit = unit;
  s.description = meaning;
  return s;
}

/// fly: each option stated once (param_table.hpp).
const ParamTable<FlightOptions>& flyTable() {
  static const ParamTable<FlightOptions> table = [] {
    ParamTable<DepthCameraConfig> camera;
    camera
        .number("camera_fov_horizontal", &DepthCameraConfig::fov_horizontal_deg, 1.0, 179.0,
                "deg", "depth camera: horizontal field of view")
        .number("camera_fov_vertical", &DepthCameraConfig::fov_vertical_deg, 1.0, 179.0, "deg",
                "depth camera: vertical field of view")
        .integer("camera_width", &DepthCameraConfig::width, 1, 4096, "px",
                 "depth camera: pixels across")
        .integer("camera_height", &DepthCameraConfig::height, 1, 4096, "px",
                 "depth camera: pixels down")
        .number("camera_range", &DepthCameraConfig::max_range, 0.1, 100.0, "m",
                "depth camera: range along each ray; farther is no return");
    ParamTable<LidarConfig> lidar;
    lidar
        .number("lidar_fov_horizontal", &LidarConfig::fov_horizontal_deg, 1.0, 360.0, "deg",
                "LiDAR: horizontal field of view, centred ahead")
        .number("lidar_elevation_min", &LidarConfig::elevation_min_deg, -90.0, 90.0, "deg",
                "LiDAR: lowest elevation of its rays")
        .number("lidar_elevation_max", &LidarConfig::elevation_max_deg, -90.0, 90.0, "deg",
                "LiDAR: highest elevation of its rays")
        .integer("lidar_rays_horizontal", &LidarConfig::rays_horizontal, 1, 100000, "",
                 "LiDAR: rays per revolution")
        .integer("lidar_rays_vertical", &LidarConfig::rays_vertical, 1, 1000, "",
                 "LiDAR: rays per column")
        .number("lidar_range", &LidarConfig::max_range, 0.1, 200.0, "m", "LiDAR: range")
        .flag("lidar_shift_pattern", &LidarConfig::shift_pattern,
              "LiDAR: shift the ray grid by a fraction of its spacing every frame (fills the "
              "gaps like a non-repetitive scan)");
    ParamTable<QuadrotorParams> quadrotor;
    quadrotor
        .number("quadrotor_thrust_to_weight", &QuadrotorParams::thrust_to_weight, 1.05, 10.0, "",
                "quadrotor: all rotors' full thrust over the weight")
        .number("quadrotor_motor_time_constant", &QuadrotorParams::motor_time_constant, 0.001,
                1.0, "s", "quadrotor: lag of a rotor's thrust behind its command");
    ParamTable<YawLimits> yaw;
    yaw.number("max_yaw_rate", &YawLimits::max_rate, 0.0, 100.0, "rad/s",
               "heading reference: fastest turn (EGO-Planner's trajectory server: pi); 0: the "
               "velocity's heading at once, unfiltered (steps)")
        .number("max_yaw_acc", &YawLimits::max_acc, 0.01, 1000.0, "rad/s^2",
                "heading reference: largest change of the turn rate");

    using O = FlightOptions;
    ParamTable<O> t;
    // The range noise is one model for whichever sensor flies: both configs get it.
    const auto noise = [&t](const char* name, double RangeNoise::*part, const char* unit,
                            const char* meaning) {
      t.custom(
          spec(name, ParamType::kDouble, 0.0, 10.0, unit, meaning),
          [part](const O& o) { return ParamValue(o.camera.noise.*part); },
          [part](O& o, const ParamValue& v) {
            const double x = std::holds_alternative<std::int64_t>(v)
                                 ? static_cast<double>(std::get<std::int64_t>(v))
                                 : std::get<double>(v);
            o.camera.noise.*part = x;
            o.lidar.noise.*part = x;
          });
    };
    t.choice("sensor", &O::sensor,
             {{"depth", SensorKind::kDepthCamera}, {"lidar", SensorKind::kLidar}},
             "simulated sensor: a pinhole depth camera (RealSense D455-like) or a 360-degree "
             "LiDAR (Livox MID-360-like)")
        .number("rate", &O::sensor_rate_hz, 1.0, 100.0, "Hz", "sensor frames per second")
        .integer("seed", &O::seed, 0, std::nullopt, "",
                 "seed of the range noise and of the LiDAR's pattern shifts")
        .include(&O::camera, camera)
        .include(&O::lidar, lidar);
    noise("noise_stddev", &RangeNoise::stddev, "m",
          "range noise: constant part of the standard deviation");
    noise("noise_quadratic", &RangeNoise::quadratic, "1/m",
          "range noise: part growing with range^2 (stereo depth; D455 about 0.005)");
    t.include(&O::loop, RecedingHorizonOptions::table())
        .number("goal_tolerance", &O::goal_tolerance, 0.001, 100.0, "m",
                "the flight ends when the vehicle is this close to the goal")
        .number("time_limit", &O::time_limit, 0.1, 100000.0, "s",
                "simulated time after which the flight is given up")
        .number("step", &O::step, 0.0001, 1.0, "s", "control and log step")
        .choice("tracking", &O::tracking,
                {{"perfect", TrackingMode::kPerfect},
                 {"lag", TrackingMode::kLag},
                 {"quadrotor", TrackingMode::kQuadrotor}},
                "how the vehicle follows the reference: exactly, with a first-order lag, or as a "
                "quadrotor with its controller (rotor and thrust limits, finite attitude "
                "bandwidth, yaw coupled in; docs/flight.md)")
        .number("lag_time_constant", &O::lag_time_constant, 0.001, 10.0, "s",
                "time constant of the first-order lag")
        .include(&O::quadrotor, quadrotor)
        .include(&O::yaw, yaw)
        .custom(
            spec("start_yaw", ParamType::kString, std::nullopt, std::nullopt, "",
                 "the vehicle's heading at the start: 'goal' (facing it) or degrees "
                 "counter-clockwise from +x"),
            [](const O& o) {
              return ParamValue(std::isnan(o.start_yaw)
                                    ? std::string("goal")
                                    : formatValue(ParamValue(o.start_yaw * 180.0 /
                                                             3.14159265358979323846)));
            },
            [](O& o, const ParamValue& v) {
              o.start_yaw = parseStartYawText(std::get<std::string>(v));
            })
        .number("stall_time", &O::stall_time, 0.0, 100000.0, "s",
                "the flight ends as 'stalled' when for this long the vehicle has not come "
                "stall_progress nearer the goal than ever before; 0: never")
        .number("stall_progress", &O::stall_progress, 0.001, 100.0, "m",
                "what counts as progress toward the goal for stall_time");
    return t;
  }();
  return table;
}
}  // namespace

const ParamSchema& flySchema() {
  static const ParamSchema schema = flyTable().schema();
  return schema;
}

std::optional<std::string> FlightOptions::problemWith(const std::string& key,
                                                      const ParamValue& value) {
  return flyTable().problem(key, value);
}

FlightOptions FlightOptions::fromParams(const ParamSet& p) {
  FlightOptions o = flyTable().read(p);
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

RecedingHorizonOptions FlightOptions::recedingHorizon() const {
  RecedingHorizonOptions o = loop;
  o.frame_period = 1.0 / sensor_rate_hz;
  return o;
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
      loop_(map, searcher, optimizer, vehicle, std::move(planner), options_.recedingHorizon(),
            std::move(names)) {}

FlightSimulator::~FlightSimulator() = default;

void FlightSimulator::record(const ReplanRecord& rec, FlightSample* sample) {
  sample->plan_ms = rec.plan_ms;
  sample->plan_cpu_ms = rec.plan_cpu_ms;
  sample->event = rec.event;
  if (rec.success) {
    result_.max_position_jump =
        std::max(result_.max_position_jump, (rec.planned_start.p - rec.start.p).norm());
    result_.max_velocity_jump =
        std::max(result_.max_velocity_jump, (rec.planned_start.v - rec.start.v).norm());
    ++result_.replans;
  } else {
    ++result_.failed_replans;
  }
  if (rec.braked) ++result_.brakes;
  if (rec.escaped) ++result_.escapes;
  result_.replan_log.push_back(rec);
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
  loop_.begin(world_->scene.bounds, goal);
  goal_ = goal;
  t_ = 0.0;
  step_index_ = 0;
  next_frame_t_ = 0.0;
  reference_ = State{start};
  p_ = start;
  v_ = Vec3::Zero();
  const Vec3 heading = goal - start;
  yaw_ = std::isnan(options_.start_yaw) ? std::atan2(heading.y(), heading.x())
                                        : options_.start_yaw;
  yaw_reference_ = YawReference(options_.yaw);
  yaw_reference_.reset(yaw_);
  quadrotor_.reset();
  if (options_.tracking == TrackingMode::kQuadrotor) {
    quadrotor_.emplace(options_.quadrotor);
    quadrotor_->reset(start, yaw_);
  }
  v_prev_ = v_ref_prev_ = Vec3::Zero();
  in_collision_ = false;
  below_floor_ = false;
  best_goal_distance_ = (start - goal).norm();
  last_progress_t_ = 0.0;

  FlightSample sample;
  sample.t = 0.0;
  sample.p = p_;
  sample.reference = reference_;
  sample.clearance = world_->clearance(p_);
  result_.min_clearance = sample.clearance;
  result_.min_altitude = p_.z();
  if (sample.clearance < vehicle_.radius) {
    in_collision_ = true;
    ++result_.collisions;
  }
  takeFrame(&sample);
  record(loop_.replan(t_, ReplanReason::kInitial, reference_), &sample);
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
  // The sensor sits at the body's origin along its axes: a quadrotor's tilts with it.
  Eigen::Isometry3d pose = sensorPose(p_, yaw_);
  if (quadrotor_) pose.linear() = quadrotor_->attitude();
  const SensorScan scan = sensor_->capture(world_->raycast, pose);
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
  f.trajectory_unsafe = !loop_.restIsSafe(t_);
  result_.frames.push_back(f);
  sample->map_ms = f.update_ms;
  sample->map_cpu_ms = f.update_cpu_ms;
  sample->event = "frame";
  next_frame_t_ += 1.0 / options_.sensor_rate_hz;
}

void FlightSimulator::step() {
  if (finished()) return;
  ++step_index_;
  t_ = static_cast<double>(step_index_) * options_.step;
  const double dt = options_.step;

  // Reference and vehicle.
  if (const std::optional<State> r = loop_.reference(t_)) reference_ = *r;
  const double yaw_prev = yaw_reference_.yaw();
  yaw_reference_.update(dt, reference_.v);
  result_.max_yaw_rate =
      std::max(result_.max_yaw_rate, std::abs(wrapAngle(yaw_reference_.yaw() - yaw_prev)) / dt);
  const Vec3 p_prev = p_;
  if (quadrotor_) {
    quadrotor_->step(dt, reference_, yaw_reference_.yaw(), yaw_reference_.rate());
    p_ = quadrotor_->position();
    v_ = quadrotor_->velocity();
    yaw_ = quadrotor_->yaw();
  } else {
    if (options_.tracking == TrackingMode::kLag) {
      p_ += (reference_.p - p_) * (1.0 - std::exp(-dt / options_.lag_time_constant));
      v_ = (p_ - p_prev) / dt;
    } else {
      p_ = reference_.p;
      v_ = reference_.v;
    }
    yaw_ = yaw_reference_.yaw();
  }
  result_.path_length += (p_ - p_prev).norm();
  result_.max_speed = std::max(result_.max_speed, v_.norm());
  // Accelerations from the velocities step to step: what an IMU or the flown odometry shows.
  const Vec3 a = (v_ - v_prev_) / dt;
  result_.max_acc = std::max(result_.max_acc, a.norm());
  result_.max_reference_speed = std::max(result_.max_reference_speed, reference_.v.norm());
  result_.max_reference_acc =
      std::max(result_.max_reference_acc, ((reference_.v - v_ref_prev_) / dt).norm());
  v_prev_ = v_;
  v_ref_prev_ = reference_.v;
  result_.min_altitude = std::min(result_.min_altitude, p_.z());
  const bool below = p_.z() < world_->scene.bounds.min().z() + vehicle_.radius;
  if (below && !below_floor_) ++result_.ground_strikes;
  below_floor_ = below;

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
  if (loop_.workspace() && !loop_.workspace()->contains(p_)) ++result_.samples_outside_workspace;

  const bool at_goal = (p_ - goal_).norm() <= options_.goal_tolerance;
  if (!at_goal && t_ + kTimeEpsilon >= next_frame_t_) {
    // Replanning happens at frames, after the map update, as an onboard planner would.
    takeFrame(&sample);
    const bool safe = !result_.frames.back().trajectory_unsafe;
    if (const std::optional<ReplanReason> reason = loop_.replanDue(t_, safe))
      record(loop_.replan(t_, *reason, reference_), &sample);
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
