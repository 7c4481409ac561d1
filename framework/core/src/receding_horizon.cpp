#include "poiplan/receding_horizon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "poiplan/cpu_clock.hpp"
#include "poiplan/deadline.hpp"
#include "poiplan/retime.hpp"
#include "poiplan/safety.hpp"

namespace poiplan {

const ParamTable<RecedingHorizonOptions>& RecedingHorizonOptions::table() {
  static const ParamTable<RecedingHorizonOptions> built = [] {
    using O = RecedingHorizonOptions;
    ParamTable<O> t;
    t.number("horizon", &O::horizon, 0.1, 1000.0, "m",
             "planning horizon: distance to the local goal")
        .number("replan_interval", &O::replan_interval, 0.01, 1000.0, "s",
                "replan on a timer at least this often (unless the trajectory ends at the goal)")
        .number("replan_distance", &O::replan_distance, 0.0, 1000.0, "m",
                "replan when less than this path is left on a trajectory that does not end at "
                "the goal")
        .flag("keep_pois", &O::keep_pois,
              "keep POIs from one replan to the next (default: clear them before each)")
        .number("local_goal_search", &O::local_goal_search, 0.0, 100.0, "m",
                "farthest a blocked local goal is moved to free space");
    return t;
  }();
  return built;
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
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
    return warpedSample(base_->sample(t0_ + tau), t, sigma, dsigma, ddsigma);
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
    case ReplanReason::kNewGoal:
      return "new_goal";
  }
  return "?";
}

RecedingHorizon::RecedingHorizon(Map& map, Searcher& searcher, Optimizer& optimizer,
                                 const Vehicle& vehicle, PlannerOptions planner,
                                 RecedingHorizonOptions options, ComponentNames names)
    : map_(map),
      vehicle_(vehicle),
      options_(options),
      safety_(planner.safety),
      planner_options_(planner),
      planner_(map, searcher, optimizer, vehicle, std::move(planner), std::move(names)) {}

void RecedingHorizon::begin(const Box3& bounds, const Vec3& goal) {
  workspace_.reset();
  if (planner_options_.workspace_bounds)
    workspace_ = SequentialPlanner::workspaceBox(bounds, vehicle_, planner_options_);
  goal_ = goal;
  last_attempt_t_ = -kInf;
  last_attempt_failed_ = false;
  trajectory_.reset();
  trajectory_t0_ = 0.0;
  trajectory_to_goal_ = false;
  trajectory_is_stop_ = false;
  last_plan_.reset();
}

void RecedingHorizon::setGoal(const Vec3& goal) {
  goal_ = goal;
  trajectory_to_goal_ = false;  // it ends at the old goal: the rules apply to it again
  last_attempt_failed_ = false;
}

std::optional<State> RecedingHorizon::reference(double t) const {
  if (!trajectory_) return std::nullopt;
  return trajectory_->sample(t - trajectory_t0_).state();
}

bool RecedingHorizon::restIsSafe(double t) const {
  return !trajectory_ || !std::isfinite(firstUnsafeTime(*trajectory_, t - trajectory_t0_));
}

std::optional<ReplanReason> RecedingHorizon::replanDue(double t, bool rest_safe) const {
  if (!rest_safe) return ReplanReason::kCollisionAhead;
  if (trajectory_to_goal_) return std::nullopt;
  double left = 0.0;
  if (trajectory_) left = pathLength(TrajectoryTail(*trajectory_, t - trajectory_t0_));
  // After a failed attempt only the timer retries (or new danger): a failing search
  // tends to fail again until the map changes, and each one costs its whole budget.
  const bool timer_due = t - last_attempt_t_ + kTimeEpsilon >= options_.replan_interval;
  if (left < options_.replan_distance && (!last_attempt_failed_ || timer_due))
    return ReplanReason::kHorizonEnd;
  if (timer_due) return ReplanReason::kTimer;
  return std::nullopt;
}

std::optional<ReplanRecord> RecedingHorizon::onFrame(double t, const State& reference,
                                                     bool* rest_safe) {
  const bool safe = restIsSafe(t);
  if (rest_safe) *rest_safe = safe;
  const std::optional<ReplanReason> reason = replanDue(t, safe);
  if (!reason) return std::nullopt;
  return replan(t, *reason, reference);
}

Vec3 RecedingHorizon::localGoal(const MapQueries& map, const Vec3& p, const Vec3& goal, double horizon,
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

PolyTrajectory RecedingHorizon::brakingTrajectory(const State& s, const Vehicle& vehicle) {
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

double RecedingHorizon::firstUnsafeTime(const Trajectory& traj, double t0) const {
  const TrajectoryTail rest(traj, t0);
  if (rest.duration() < 1e-6) return map_.isInflatedOccupied(rest.sample(0.0).p) ? 0.0 : kInf;
  const SafetyReport report = checkSafety(rest, map_, vehicle_, safety_);
  return report.collision_free ? kInf : std::max(0.0, report.first_unsafe_t);
}

std::optional<PolyTrajectory> RecedingHorizon::escapeTrajectory(const MapQueries& map, const State& s,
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

void RecedingHorizon::keepOrBrake(double t, const State& reference, ReplanRecord* rec) {
  const double t_rel = t - trajectory_t0_;
  const double unsafe_at = firstUnsafeTime(*trajectory_, t_rel);
  if (!std::isfinite(unsafe_at)) return;  // still safe: keep flying it
  if (trajectory_is_stop_) {
    // Already braking: a new stop from here would be the same stop, and nesting stops
    // along stops would make every sample of the trajectory dearer.
    rec->event += ";braking";
    return;
  }
  // A stop along the trajectory's own path reaches rest after stopOffset() of its time.
  const auto along = stopAlong(trajectory_, t_rel, vehicle_);
  const double period = options_.frame_period;
  // Started one frame later, the stop would still end before the danger: keep flying
  // and try again then, with one more frame in the map.
  const auto later = stopAlong(trajectory_, t_rel + period, vehicle_);
  if (period + later->stopOffset() + kStopMargin < unsafe_at) {
    rec->event += ";unsafe_ahead";
    return;
  }
  // Brake: along the path, unless that stop is unsafe and a straight one is safe. The path
  // was planned inside the workspace, so its stop stays there; a straight stop is only taken
  // when it does too.
  std::shared_ptr<const Trajectory> straight =
      std::make_shared<PolyTrajectory>(brakingTrajectory(reference, vehicle_));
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
  trajectory_t0_ = t;
  trajectory_to_goal_ = false;
  trajectory_is_stop_ = true;
  rec->braked = true;
  rec->event += brake == along ? ";brake_along_path" : ";brake_straight";
}

void RecedingHorizon::stop(double t, const State& reference) {
  if (trajectory_is_stop_) return;
  if (trajectory_)
    trajectory_ = stopAlong(trajectory_, t - trajectory_t0_, vehicle_);
  else
    trajectory_ = std::make_shared<PolyTrajectory>(brakingTrajectory(reference, vehicle_));
  trajectory_t0_ = t;
  trajectory_to_goal_ = false;
  trajectory_is_stop_ = true;
}

ReplanRecord RecedingHorizon::replan(double t, ReplanReason reason, const State& reference) {
  last_attempt_t_ = t;
  if (!options_.keep_pois)
    if (PoiMemory* pois = map_.pois()) pois->clearPois();
  ReplanRecord rec;
  rec.t = t;
  rec.reason = reason;
  rec.start = reference;
  const double clearance =
      std::max(options_.local_goal_clearance, vehicle_.radius + map_.resolution());
  const Stopwatch goal_watch;
  const double goal_cpu0 = threadCpuMs();
  rec.local_goal = localGoal(map_, reference.p, goal_, options_.horizon, clearance,
                             options_.local_goal_search, &rec.local_goal_moved);
  rec.to_goal = (rec.local_goal - goal_).norm() < 1e-9;
  rec.local_goal_ms = goal_watch.elapsedMs();
  rec.local_goal_cpu_ms = threadCpuMs() - goal_cpu0;
  const Stopwatch watch;
  const double cpu0 = threadCpuMs();
  PlanResult plan = planner_.plan(withinLimits(reference, vehicle_), State{rec.local_goal});
  rec.plan_ms = watch.elapsedMs();
  rec.plan_cpu_ms = threadCpuMs() - cpu0;
  rec.pois = plan.pois.size();
  rec.timing = plan.timing;
  rec.success = plan.ok() && plan.trajectory;
  rec.used_search_fallback = rec.success && plan.used_search_fallback;
  // A search-only trajectory keeps only the searcher's clearance (d_sear): while the optimised
  // trajectory being flown is still safe, keep flying it and let the next attempt optimise.
  if (rec.used_search_fallback && trajectory_ && !trajectory_is_stop_ && restIsSafe(t)) {
    rec.success = false;
    rec.used_search_fallback = false;
    rec.kept_current = true;
    plan.message = "kept the trajectory being flown rather than the search's: " + plan.message;
  }
  rec.event = std::string(rec.success ? "replan:" : "replan_failed:") + toString(reason);
  if (rec.success) {
    trajectory_ = plan.trajectory;
    trajectory_t0_ = t;
    trajectory_to_goal_ = rec.to_goal;
    trajectory_is_stop_ = false;
    rec.planned_start = trajectory_->sample(0.0).state();
    last_plan_ = std::move(plan);
  } else {
    rec.message = plan.message;
    if (plan.search.status == SearchStatus::kStartInfeasible &&
        reference.v.norm() < kEscapeSpeed) {
      // Too close to an obstacle for the searcher to start: step away from it first.
      if (auto escape = escapeTrajectory(map_, reference, vehicle_, clearance)) {
        trajectory_ = std::make_shared<PolyTrajectory>(std::move(*escape));
        trajectory_t0_ = t;
        trajectory_to_goal_ = false;
        trajectory_is_stop_ = false;
        rec.escaped = true;
        rec.event += ";escape";
      }
    } else if (rec.kept_current) {
      rec.event += ";kept_current";
    } else if (trajectory_) {
      keepOrBrake(t, reference, &rec);
    }
  }
  last_attempt_failed_ = !rec.success;
  return rec;
}

}  // namespace poiplan
