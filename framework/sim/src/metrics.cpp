#include "poiplan/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "poiplan/sim/ground_truth.hpp"

namespace poiplan::sim {


std::string TrajectoryMetrics::toJson() const {
  const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json j;
  j["path_length"] = number(path_length);
  j["min_clearance"] = number(min_clearance);
  j["mean_clearance"] = number(mean_clearance);
  j["accumulated_clearance"] = number(accumulated_clearance);
  j["max_speed"] = number(max_speed);
  j["max_acc"] = number(max_acc);
  j["max_jerk"] = number(max_jerk);
  j["duration"] = number(duration);
  j["dynamics_ok"] = dynamics_ok;
  return j.dump();
}

TrajectoryMetrics computeMetrics(const Trajectory& trajectory, const GroundTruth& truth,
                                 const Vehicle& vehicle, const MetricsOptions& o) {
  TrajectoryMetrics m;
  m.duration = trajectory.duration();

  // Path length: polyline through fine time samples.
  const auto fine = trajectory.sampleEvery(o.length_time_step);
  for (std::size_t i = 1; i < fine.size(); ++i) m.path_length += (fine[i].p - fine[i - 1].p).norm();

  // Clearance along the arc length.
  PointList coarse = trajectory.samplePositionsByArcLength(o.clearance_step);
  PointList dense = trajectory.samplePositionsByArcLength(o.min_clearance_step);
  // Both ends belong to the samples, also when rounding skipped the last crossing.
  const Vec3 end = trajectory.sample(m.duration).p;
  for (PointList* samples : {&coarse, &dense}) {
    if (samples->empty()) samples->push_back(trajectory.sample(0.0).p);
    if ((samples->back() - end).norm() > 1e-9) samples->push_back(end);
  }
  for (const auto& p : coarse) m.accumulated_clearance += truth.distance(p);
  m.clearance_samples = coarse.size();
  m.mean_clearance = m.accumulated_clearance / static_cast<double>(coarse.size());
  m.min_clearance = std::numeric_limits<double>::infinity();
  for (const auto& p : dense) m.min_clearance = std::min(m.min_clearance, truth.distance(p));
  for (const auto& p : coarse) m.min_clearance = std::min(m.min_clearance, truth.distance(p));

  // Dynamics at the rows of trajectory.csv.
  auto samples = trajectory.sampleEvery(o.dynamics_time_step);
  if (samples.empty()) samples.push_back(trajectory.sample(0.0));
  for (const auto& s : samples) {
    m.max_speed = std::max(m.max_speed, s.v.norm());
    m.max_acc = std::max(m.max_acc, s.a.norm());
    m.max_jerk = std::max(m.max_jerk, s.j.norm());
  }
  m.dynamics_ok = m.max_speed <= vehicle.max_vel * (1.0 + o.dynamics_tolerance) &&
                  m.max_acc <= vehicle.max_acc * (1.0 + o.dynamics_tolerance);
  return m;
}

}  // namespace poiplan::sim
