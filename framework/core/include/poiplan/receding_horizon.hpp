// The receding-horizon replanning decisions of a flight, shared by the flight simulator
// (sim/flight.hpp, `poiplan fly`) and the ROS node (apps/ros/): neither copies them. It is
// planning, not simulation, so it lives in the core beside SequentialPlanner.
//
// A host drives it with its own clock t [s] and its own frames:
//   begin(bounds, goal)           the map's box (the planner's workspace), the goal
//   after every map update at t:  onFrame(t, reference) checks the rest of the trajectory
//        against the map (checkSafety, as the planner validates) and replans when
//          the rest is not safe any more                       kCollisionAhead
//          less than replan_distance of path is left           kHorizonEnd
//          replan_interval has passed since the last attempt   kTimer
//        A trajectory that ends at the goal is only replaced when it becomes unsafe; after
//        a failed attempt only the timer retries (or new danger).
//   replan(t, reason, reference)  plans from the reference state to the local goal
//        (localGoal()) at rest; a plan that returns only its search trajectory (the optimised
//        one failed validation) is not taken while the trajectory being flown is safe (it
//        keeps the optimiser's clearance); when that fails it keeps the current trajectory while it is
//        safe, and while it is not safe further ahead than a stop along it needs (one frame
//        period later); then it brakes along the trajectory's own path (or straight,
//        brakingTrajectory()); a refused start at low speed escapes (escapeTrajectory()).
//   reference(t)                  the state to fly at t.
// docs/flight.md describes the rules and why.
//
// The host owns the clock: the simulator's is simulated time, the node's ROS time. Nothing
// here reads a clock but the stopwatches that time a replan.
//
// Thread safety: one thread at a time; replan() mutates the map (POIs).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "poiplan/map.hpp"
#include "poiplan/param_table.hpp"
#include "poiplan/optimizer.hpp"
#include "poiplan/searcher.hpp"
#include "poiplan/sequential_planner.hpp"

namespace poiplan {

enum class ReplanReason { kInitial, kTimer, kHorizonEnd, kCollisionAhead, kNewGoal };
const char* toString(ReplanReason reason);

/// One replanning attempt.
struct ReplanRecord {
  double t = 0.0;  ///< [s] the host's time
  ReplanReason reason = ReplanReason::kInitial;
  bool success = false;
  std::string message;  ///< the planner's, when it failed
  State start;          ///< the reference state the plan started from
  State planned_start;  ///< the new trajectory at its t = 0 (when success)
  Vec3 local_goal{Vec3::Zero()};
  bool local_goal_moved = false;      ///< the nominal local goal was blocked
  bool to_goal = false;               ///< the local goal was the goal itself
  bool braked = false;                ///< failed, the current trajectory was unsafe: braking
  bool escaped = false;               ///< failed on a refused start: stepping away from an obstacle
  bool used_search_fallback = false;  ///< the planner returned its search trajectory (flown)
  /// The planner returned only its search trajectory and the optimised one being flown was
  /// still safe: kept that (the attempt counts as failed).
  bool kept_current = false;
  double plan_ms = 0.0;               ///< wall clock of SequentialPlanner::plan
  double plan_cpu_ms = 0.0;           ///< its thread CPU time (robust to a shared machine)
  PlanTiming timing;                  ///< the plan's stages (wall and CPU)
  double local_goal_ms = 0.0, local_goal_cpu_ms = 0.0;  ///< choosing the local goal
  std::size_t pois = 0;               ///< POIs the plan offered to the map
  /// "replan:timer", "replan_failed:collision_ahead;brake_along_path", ";escape", ... (the
  /// event column of flight.csv).
  std::string event;
};

/// Settings of the decisions (FlightOptions::recedingHorizon() gives fly's).
struct RecedingHorizonOptions {
  double horizon = 5.0;            ///< [m] distance to the local goal
  double replan_interval = 0.5;    ///< [s] timer
  double replan_distance = 2.0;    ///< [m] replan when less path than this is left
  bool keep_pois = false;          ///< keep POIs from one replan to the next
  double local_goal_search = 2.0;  ///< [m] farthest a blocked local goal is moved
  /// Clearance [m] a local goal needs in the map (at least the body radius plus one voxel).
  double local_goal_clearance = 0.0;
  /// [s] between map updates: how long a stop may wait for the next frame's plan.
  double frame_period = 1.0 / 15.0;

  /// horizon, replan_interval, replan_distance, keep_pois and local_goal_search, each stated
  /// once (param_table.hpp): a host's configuration section include()s it (fly's does).
  /// local_goal_clearance and frame_period come from the host (the searcher's clearance, the
  /// sensor's rate).
  static const ParamTable<RecedingHorizonOptions>& table();
};

/// The decisions over given components, which must outlive it.
class RecedingHorizon {
 public:
  RecedingHorizon(Map& map, Searcher& searcher, Optimizer& optimizer, const Vehicle& vehicle,
                  PlannerOptions planner, RecedingHorizonOptions options,
                  ComponentNames names = {});

  /// Starts over: no trajectory, no attempt yet, the planner's workspace over `bounds` (when
  /// planner.workspace_bounds), toward `goal`.
  void begin(const Box3& bounds, const Vec3& goal);
  /// A new goal from now on; the trajectory being flown is kept until the next replan.
  void setGoal(const Vec3& goal);

  /// The state to fly at t: the trajectory's sample; nothing before the first plan.
  std::optional<State> reference(double t) const;
  /// The rest of the trajectory from t is safe in the map (true without a trajectory).
  bool restIsSafe(double t) const;
  /// The replan the rules ask for at a frame at t, given restIsSafe(t).
  std::optional<ReplanReason> replanDue(double t, bool rest_safe) const;
  /// restIsSafe, replanDue and replan after a map update at t. Sets *rest_safe.
  std::optional<ReplanRecord> onFrame(double t, const State& reference, bool* rest_safe = nullptr);
  /// Plans from `reference` (v and a scaled onto the limits when a validated trajectory's
  /// sampling slack puts them above) to the local goal; on failure keeps, brakes or escapes.
  ReplanRecord replan(double t, ReplanReason reason, const State& reference);
  /// Brakes to rest now (along the trajectory's path, or straight from `reference` without
  /// one), whatever the map says: for a host whose sensor went silent. The next replan
  /// starts from the stop. Nothing happens when already braking.
  void stop(double t, const State& reference);

  /// The trajectory being flown (a plan, a brake or an escape) and the time it started at.
  const std::shared_ptr<const Trajectory>& trajectory() const { return trajectory_; }
  double trajectoryStart() const { return trajectory_t0_; }
  bool trajectoryToGoal() const { return trajectory_to_goal_; }
  bool braking() const { return trajectory_is_stop_; }
  /// The last successful plan (its POIs, search trajectory, timing); nothing before one.
  const std::optional<PlanResult>& lastPlan() const { return last_plan_; }
  const Vec3& goal() const { return goal_; }
  const std::optional<Box3>& workspace() const { return workspace_; }
  const RecedingHorizonOptions& options() const { return options_; }
  const Map& map() const { return map_; }

  /// The local goal from `p` (see docs/flight.md "Local goal"): the goal when it is within
  /// the horizon, else the point `horizon` along the straight line to it; when that point
  /// is out of the map, in inflated occupancy or closer than `clearance` to an obstacle in
  /// the map, the free candidate nearest to the goal on the smallest ring (16 directions
  /// horizontally, plus up and down) of radius k voxels around it, up to
  /// `search_radius`; the nominal point when none is free. Sets *moved when it moved it.
  static Vec3 localGoal(const MapQueries& map, const Vec3& p, const Vec3& goal, double horizon,
                        double clearance, double search_radius, bool* moved = nullptr);
  /// A stop from `s` within the limits: a minimum-jerk quintic to rest, the shortest
  /// duration (by steps of 10 %) whose sampled speed and acceleration keep the limits.
  static PolyTrajectory brakingTrajectory(const State& s, const Vehicle& vehicle);
  /// A short move from `s` (slow) to rest where the map has `clearance`: straight along the
  /// long-term distance gradient, or when that end is not clear (between two obstacles) that
  /// direction turned about the vertical, or up or down; within the limits and never closer
  /// to an obstacle than at its start. Nothing when no direction works.
  static std::optional<PolyTrajectory> escapeTrajectory(const MapQueries& map, const State& s,
                                                        const Vehicle& vehicle, double clearance);

 private:
  /// Time from t0 on `traj` of its first sample in inflated occupancy; infinity when none.
  double firstUnsafeTime(const Trajectory& traj, double t0) const;
  /// After a failed replan: keep the current trajectory while a stop along it can still
  /// wait a frame, else brake along its path (or straight, when that is safe).
  void keepOrBrake(double t, const State& reference, ReplanRecord* rec);

  Map& map_;
  Vehicle vehicle_;
  RecedingHorizonOptions options_;
  SafetyOptions safety_;  ///< the planner's, for checking the trajectory ahead
  PlannerOptions planner_options_;
  std::optional<Box3> workspace_;  ///< the planner's, over begin()'s bounds (when it keeps one)
  SequentialPlanner planner_;
  Vec3 goal_{Vec3::Zero()};
  double last_attempt_t_ = 0.0;
  bool last_attempt_failed_ = false;
  std::shared_ptr<const Trajectory> trajectory_;
  double trajectory_t0_ = 0.0;
  bool trajectory_to_goal_ = false;
  bool trajectory_is_stop_ = false;  ///< the current trajectory is a brake
  std::optional<PlanResult> last_plan_;
};

}  // namespace poiplan
