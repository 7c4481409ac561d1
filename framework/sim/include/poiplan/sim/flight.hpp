// Closed-loop flight in simulation (issue #8; the paper's onboard experiments, §4.2).
//
// The map starts unknown over the scene's bounds and is built only from the
// frames of a simulated sensor (sensors.hpp) while the vehicle flies:
//
//   every step (FlightOptions::step):   advance the reference along the current
//        trajectory and the heading reference (YawReference: rate- and acceleration-limited,
//        toward the reference velocity); the vehicle follows them (perfect tracking, a
//        first-order lag, or a quadrotor with its controller, QuadrotorModel, whose sensor
//        tilts with the body); judge the true clearance against the ground truth
//   every frame (sensor_rate):          capture from the vehicle's pose, heading along
//        the reference velocity; Map::insertFrame (timed); check the rest of the
//        current trajectory against the map (checkSafety)
//   replan when:  the rest of the trajectory is no longer safe      (kCollisionAhead)
//                 the remaining path is shorter than replan_distance (kHorizonEnd)
//                 replan_interval has passed since the last attempt (kTimer)
//        A trajectory that ends at the goal is only replaced when it becomes unsafe.
//        Each replan starts from the reference state (p, v, a) at that instant, so
//        the command stays continuous, and plans to the local goal (localGoal())
//        at rest: every trajectory is also a stop, so when a replan fails the
//        vehicle keeps flying the current one while it is safe, and while it is not
//        safe further ahead than a stop along it needs; then it brakes along the
//        trajectory's own path (or straight, brakingTrajectory(), when that stays
//        safe longer), within the limits.
//   stop:  within goal_tolerance of the goal, or at time_limit.
//
// The decisions (when to replan, the local goal, the checks of the trajectory ahead, brake and
// escape) are RecedingHorizon's (receding_horizon.hpp), which the ROS node drives too; this
// class adds the simulated vehicle, sensor, clock and log.
//
// Simulated time is independent of the wall clock: planning and map updates are
// timed but take no simulated time (the loop is deterministic for a given seed
// unless a planning budget runs out).
//
// POIs: the short-term map is cleared before every replan by default
// (keep_pois false): POIs describe the obstacles that shaped one plan (paper
// §3.3.2), and clearing keeps each plan's cost independent of the flight's
// history. keep_pois true lets them accumulate.
//
// Thread safety: one flight per FlightSimulator at a time; it mutates the map.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "poiplan/sim/ground_truth.hpp"
#include "poiplan/map.hpp"
#include "poiplan/optimizer.hpp"
#include "poiplan/params.hpp"
#include "poiplan/receding_horizon.hpp"
#include "poiplan/sim/scene.hpp"
#include "poiplan/searcher.hpp"
#include "poiplan/sim/sensors.hpp"
#include "poiplan/sim/vehicle_model.hpp"
#include "poiplan/sequential_planner.hpp"

namespace poiplan::sim {

enum class TrackingMode {
  kPerfect,    ///< the vehicle is where the reference is
  kLag,        ///< first-order lag: dp/dt = (p_ref - p) / lag_time_constant
  kQuadrotor,  ///< QuadrotorModel: a rigid body with rotors, a thrust limit and its controller
};

/// Settings of a flight: the configuration's `fly` section (flySchema()).
struct FlightOptions {
  SensorKind sensor = SensorKind::kDepthCamera;
  DepthCameraConfig camera;
  LidarConfig lidar;
  double sensor_rate_hz = 15.0;
  std::uint64_t seed = 1;        ///< sensor noise and LiDAR pattern
  /// The replanning rules (horizon, replan_interval, replan_distance, keep_pois,
  /// local_goal_search; local_goal_clearance: the fly command sets it from the searcher's d_sear
  /// and the map's voxel, 0: one voxel). frame_period is set by recedingHorizon().
  RecedingHorizonOptions loop;
  double goal_tolerance = 0.2;   ///< [m]
  double time_limit = 60.0;      ///< [s] of simulated time
  double step = 0.01;            ///< [s] control and log step
  TrackingMode tracking = TrackingMode::kPerfect;
  double lag_time_constant = 0.1;  ///< [s]
  QuadrotorParams quadrotor;       ///< with TrackingMode::kQuadrotor
  YawLimits yaw;                   ///< the heading reference's (max_rate 0: the old step)
  /// [rad] the vehicle's heading at the start; NaN: toward the goal.
  double start_yaw = std::numeric_limits<double>::quiet_NaN();
  /// [s] The flight ends as kStalled when for this long the vehicle has come no nearer the goal
  /// than stall_progress closer than it ever was (hovering, a goal it cannot reach). 0: never.
  double stall_time = 40.0;
  double stall_progress = 0.5;  ///< [m]

  /// From the configuration's `fly` section. @throw ConfigError for values that do not fit.
  static FlightOptions fromParams(const ParamSet& params);
  /// What is wrong with `value` for the fly key `key` beyond its schema type (a start_yaw that
  /// is neither 'goal' nor degrees in [-360, 360]), or nothing.
  static std::optional<std::string> problemWith(const std::string& key, const ParamValue& value);
  /// The sensor these options describe. @throw ConfigError (see SimulatedSensor).
  SimulatedSensor makeSensor() const;
  /// The replanning settings among these (frame_period from sensor_rate_hz).
  RecedingHorizonOptions recedingHorizon() const;
};

/// What the vehicle flies in: the scene, its ground truth and what the sensor sees.
struct FlightWorld {
  /// @throw ConfigError (see RaycastWorld).
  explicit FlightWorld(Scene scene);
  Scene scene;
  GroundTruth truth;
  RaycastWorld raycast;
  /// True clearance of p: distance to the primitives' solids when the scene has
  /// primitives (exact), else to the nearest scene point.
  double clearance(const Vec3& p_W) const;
  /// "primitives" or "points": what clearance() measures against.
  const char* clearanceReference() const;
};

/// The configuration's `fly` section (registered by the experiments library); its defaults
/// are FlightOptions', DepthCameraConfig's and LidarConfig's.
const ParamSchema& flySchema();


/// One sensor frame.
struct FrameRecord {
  double t = 0.0;
  double update_ms = 0.0;      ///< wall clock of Map::insertFrame
  double update_cpu_ms = 0.0;  ///< its thread CPU time
  double cast_ms = 0.0;        ///< wall clock of the simulated raycasting
  /// The map's own split of the update (MapStats): occupancy (raycasting) and distance layer
  /// [ms, wall], and the voxels whose occupied state flipped.
  double occupancy_ms = 0.0, distance_ms = 0.0;
  std::size_t changed_voxels = 0;
  /// A rolling map: the part of the update spent moving its window [ms, wall] (0 when it
  /// stayed), and the map's memory after the frame.
  double move_ms = 0.0;
  std::size_t memory_bytes = 0;
  std::size_t rays = 0, hits = 0;
  bool trajectory_unsafe = false;  ///< the rest of the trajectory entered inflated occupancy
};

/// One control step of the log.
struct FlightSample {
  double t = 0.0;
  Vec3 p{Vec3::Zero()}, v{Vec3::Zero()};  ///< the vehicle (actual)
  State reference;
  double yaw = 0.0;         ///< [rad] the vehicle's (and sensor's) heading
  double clearance = 0.0;   ///< [m] true, FlightWorld::clearance
  std::size_t replans = 0;  ///< successful replans so far (the initial plan included)
  double plan_ms = -1.0;    ///< planning time of a replan attempt in this step, -1 none
  double map_ms = -1.0;     ///< map update time of a frame in this step, -1 none
  double plan_cpu_ms = 0.0, map_cpu_ms = 0.0;  ///< the same in thread CPU time
  std::string event;  ///< "frame", "replan:timer", "replan_failed:...", "brake", ...
};

enum class FlightStatus { kFlying, kReachedGoal, kTimeLimit, kStalled };
const char* toString(FlightStatus status);

struct FlightResult {
  FlightStatus status = FlightStatus::kFlying;
  std::string reason;  ///< in words; why it did not succeed when it did not
  Vec3 start{Vec3::Zero()}, goal{Vec3::Zero()};
  double flight_time = 0.0;     ///< [s] simulated
  double path_length = 0.0;     ///< [m] flown by the vehicle
  double min_clearance = 0.0;   ///< [m] true, over every step
  double max_speed = 0.0;       ///< [m/s] of the vehicle
  double max_acc = 0.0;         ///< [m/s^2] of the vehicle (from its velocity, step to step)
  double max_reference_speed = 0.0, max_reference_acc = 0.0;  ///< of the reference flown
  double max_yaw_rate = 0.0;    ///< [rad/s] of the heading reference, step to step
  /// Entries below the scene's floor plus the body radius (z < bounds.min.z + radius): the
  /// ground the generated scenes do not model as an obstacle.
  std::size_t ground_strikes = 0;
  double min_altitude = 0.0;    ///< [m] lowest z of the vehicle
  std::size_t collisions = 0;   ///< entries into collision (true clearance < vehicle radius)
  /// Control steps with the vehicle outside the planner's workspace (the map's bounds shrunk by
  /// the body, z within planner.z_min..z_max); 0 without planner.workspace_bounds.
  std::size_t samples_outside_workspace = 0;
  double collision_time = 0.0;  ///< [s] spent in collision
  double final_goal_distance = 0.0;
  std::size_t replans = 0;  ///< successful plans, the initial one included
  std::size_t failed_replans = 0;
  std::size_t brakes = 0;
  std::size_t escapes = 0;
  /// Largest jump of the reference at a replan (new trajectory at t = 0 vs the old reference).
  double max_position_jump = 0.0, max_velocity_jump = 0.0;
  std::vector<FlightSample> samples;
  std::vector<ReplanRecord> replan_log;
  std::vector<FrameRecord> frames;
  std::string sensor;  ///< SimulatedSensor::description()
  std::string clearance_reference;

  bool reachedGoal() const { return status == FlightStatus::kReachedGoal; }
  /// The flight's verdict: the goal reached without touching an obstacle.
  bool success() const { return reachedGoal() && collisions == 0; }
};

/// Summary statistics of a list of timings.
struct TimingStats {
  std::size_t count = 0;
  double mean = 0.0, median = 0.0, p90 = 0.0, max = 0.0;
};
TimingStats timingStats(std::vector<double> values_ms);

/// The closed loop over given components. The components must outlive it.
class FlightSimulator {
 public:
  FlightSimulator(Map& map, Searcher& searcher, Optimizer& optimizer, const Vehicle& vehicle,
                  PlannerOptions planner, FlightOptions options, ComponentNames names = {});
  ~FlightSimulator();

  /// Resets the map over the world's bounds (all unknown), takes the first frame at
  /// `start` (at rest, heading to the goal) and plans. @throw ConfigError (sensor).
  void begin(std::shared_ptr<const FlightWorld> world, const Vec3& start, const Vec3& goal);
  /// Replaces the world from now on (an obstacle that appears mid-flight).
  void setWorld(std::shared_ptr<const FlightWorld> world);
  /// Advances one step; no-op once finished().
  void step();
  bool finished() const { return result_.status != FlightStatus::kFlying; }
  /// begin(), then step() until finished(); returns result().
  const FlightResult& fly(std::shared_ptr<const FlightWorld> world, const Vec3& start,
                          const Vec3& goal);

  double time() const { return t_; }
  const State& reference() const { return reference_; }
  const Vec3& position() const { return p_; }
  /// The trajectory being flown and the simulated time it started at.
  const Trajectory* trajectory() const { return loop_.trajectory().get(); }
  double trajectoryStart() const { return loop_.trajectoryStart(); }
  const FlightResult& result() const { return result_; }
  const Map& map() const { return map_; }

  /// RecedingHorizon's (kept here for callers of the simulator).
  static Vec3 localGoal(const MapQueries& map, const Vec3& p, const Vec3& goal, double horizon,
                        double clearance, double search_radius, bool* moved = nullptr) {
    return RecedingHorizon::localGoal(map, p, goal, horizon, clearance, search_radius, moved);
  }
  static PolyTrajectory brakingTrajectory(const State& s, const Vehicle& vehicle) {
    return RecedingHorizon::brakingTrajectory(s, vehicle);
  }
  static std::optional<PolyTrajectory> escapeTrajectory(const MapQueries& map, const State& s,
                                                        const Vehicle& vehicle, double clearance) {
    return RecedingHorizon::escapeTrajectory(map, s, vehicle, clearance);
  }

 private:
  void takeFrame(FlightSample* sample);
  /// Records an attempt of the loop in the result and the sample.
  void record(const ReplanRecord& rec, FlightSample* sample);
  void finish(FlightStatus status, const std::string& reason);

  Map& map_;
  Vehicle vehicle_;
  FlightOptions options_;
  RecedingHorizon loop_;
  std::unique_ptr<SimulatedSensor> sensor_;
  std::shared_ptr<const FlightWorld> world_;
  FlightResult result_;
  Vec3 goal_{Vec3::Zero()};
  double t_ = 0.0;
  std::size_t step_index_ = 0;
  double next_frame_t_ = 0.0;
  State reference_;
  Vec3 p_{Vec3::Zero()}, v_{Vec3::Zero()};
  double yaw_ = 0.0;  ///< the vehicle's heading
  YawReference yaw_reference_;
  std::optional<QuadrotorModel> quadrotor_;
  Vec3 v_prev_{Vec3::Zero()}, v_ref_prev_{Vec3::Zero()};
  bool in_collision_ = false, below_floor_ = false;
  double best_goal_distance_ = 0.0;  ///< distance to the goal at the last progress [m]
  double last_progress_t_ = 0.0;     ///< when it last came stall_progress nearer the goal
};

}  // namespace poiplan::sim
