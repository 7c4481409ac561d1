#include "rebound_optimizer.hpp"

#include <limits>

#include "optimizer_params.hpp"
#include "poiplan/deadline.hpp"

namespace poiplan::optim {

namespace {

/// Where the path crosses the plane through q with normal R, nearest to q.
std::optional<Vec3> crossing(const PointList& path, const Vec3& q, const Vec3& R) {
  std::optional<Vec3> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const double s0 = (path[k] - q).dot(R), s1 = (path[k + 1] - q).dot(R);
    if ((s0 > 0.0) == (s1 > 0.0) && s0 != 0.0) continue;
    const double f = std::abs(s0 - s1) < 1e-12 ? 0.0 : s0 / (s0 - s1);
    const Vec3 x = path[k] + f * (path[k + 1] - path[k]);
    const double d = (x - q).norm();
    if (d < best_d) {
      best_d = d;
      best = x;
    }
  }
  return best;
}

}  // namespace

std::size_t addReboundPairs(const MapQueries& map, const BSplineTrajectory& traj,
                            std::vector<std::vector<ReboundPair>>* pairs,
                            const LocalAstarConfig& astar, double extra_reach) {
  const PointList& q = traj.controlPoints();
  const std::size_t n = q.size();
  const double dt = traj.knotInterval();
  if (pairs->size() != n) pairs->resize(n);
  // The curve near knot time (k - 1) dt is governed mostly by q_k: a colliding
  // sample marks that control point (EGO-Planner checks the curve, not only q).
  // For each control point, the colliding curve sample nearest its knot time.
  std::vector<char> colliding(n, 0);
  std::vector<Vec3> hit(n);
  std::vector<double> hit_gap(n, std::numeric_limits<double>::infinity());
  double vmax = 0.1;  // the curve's speed is bounded by its velocity control points
  for (const auto& v : traj.velocityControlPoints()) vmax = std::max(vmax, v.norm());
  for (const auto& s : traj.sampleEvery(std::min(0.01, 0.5 * map.resolution() / vmax))) {
    if (!map.isInflatedOccupied(s.p)) continue;
    const auto k = static_cast<std::size_t>(std::lround(s.t / dt)) + 1;
    if (k < 3 || k + 3 >= n) continue;
    colliding[k] = 1;
    const double gap = std::abs(s.t - static_cast<double>(k - 1) * dt);
    if (gap < hit_gap[k]) {
      hit_gap[k] = gap;
      hit[k] = s.p;
    }
  }
  for (std::size_t k = 3; k + 3 < n; ++k) {
    if (!map.isInflatedOccupied(q[k])) continue;
    colliding[k] = 1;
    hit[k] = q[k];
    hit_gap[k] = 0.0;
  }

  std::size_t added = 0;
  for (std::size_t i = 3; i + 3 < n;) {
    if (!colliding[i] || !(*pairs)[i].empty()) {
      ++i;
      continue;
    }
    // A colliding stretch [a, b] of free control points without pairs.
    std::size_t a = i, b = i;
    while (b + 4 < n && colliding[b + 1]) ++b;
    i = b + 1;
    // Detour endpoints: the nearest control points outside the occupancy.
    std::size_t before = a - 1, after = b + 1;
    while (before > 0 && map.isInflatedOccupied(q[before])) --before;
    while (after + 1 < n && map.isInflatedOccupied(q[after])) ++after;
    const PointList path = localAstar(map, q[before], q[after], astar);
    if (path.size() < 2) continue;
    const double march = 0.25 * map.resolution();
    for (std::size_t k = a; k <= b; ++k) {
      const Vec3 R = (q[k + 1] - q[k - 1]).normalized();
      auto gamma = crossing(path, q[k], R);
      if (!gamma) continue;
      const Vec3 towards = *gamma - q[k];
      if (towards.norm() < 1e-6) continue;
      const Vec3 v = towards.normalized();
      // Anchor on the obstacle surface: from the colliding point that marked
      // q_k, the first free point towards the detour.
      const Vec3 c = hit[k];
      const double reach = std::max(towards.norm(), (*gamma - c).norm()) + extra_reach;
      std::optional<Vec3> anchor;
      for (double s = 0.0; s <= reach && !anchor; s += march)
        if (!map.isInflatedOccupied(c + s * v)) anchor = c + s * v;
      if (!anchor) continue;
      const Vec3 p = *anchor;
      (*pairs)[k].push_back({p, v});
      ++added;
    }
  }
  return added;
}

ObstacleTerm pairTerm(const std::vector<std::vector<ReboundPair>>& pairs, double d_opt) {
  return [&pairs, d_opt](std::size_t i, const Vec3& q, Vec3* grad) {
    double cost = 0.0;
    if (i >= pairs.size()) return cost;
    for (const auto& pv : pairs[i]) {
      const double d = (q - pv.p).dot(pv.v);
      if (d >= d_opt) continue;
      cost += (d - d_opt) * (d - d_opt);
      *grad += 2.0 * (d - d_opt) * pv.v;
    }
    return cost;
  };
}

namespace {
/// ego_rebound: each parameter stated once (param_table.hpp).
const ParamTable<ReboundConfig>& table() {
  static const ParamTable<ReboundConfig> built = [] {
    ParamTable<LbfgsConfig> solver;  // the shared parameters; the solver keeps its defaults
    includeCommon(solver);
    ParamTable<LocalAstarConfig> detour;
    detour.number("astar_margin", &LocalAstarConfig::margin, 0.1, 50.0, "m",
                  "growth of the detour search box")
        .integer("astar_max_expansions", &LocalAstarConfig::max_expansions, 100, 10000000, "",
                 "budget of one detour search");
    ParamTable<ReboundConfig> t;
    t.include(&ReboundConfig::lbfgs, solver)
        .integer("max_rebounds", &ReboundConfig::max_rebounds, 0, 100, "",
                 "extra optimisations when the result uncovers new colliding control points")
        .include(&ReboundConfig::astar, detour);
    return t;
  }();
  return built;
}
}  // namespace

ParamSchema ReboundOptimizer::schema() { return table().schema(); }

ReboundOptimizer::ReboundOptimizer(const ParamSet& p, const PluginContext& context)
    : config_(table().read(p)), vehicle_(context.vehicle) {}

OptimizeResult ReboundOptimizer::optimize(const MapQueries& map, const BSplineTrajectory& initial,
                                          const OptimizeRequest& request) {
  if (auto trivial = withoutFreeControlPoints(initial)) return *trivial;
  const Stopwatch sw;
  OptimizeResult result;
  result.trajectory = initial;
  LbfgsConfig lbfgs = config_.lbfgs;
  lbfgs.weights = scaled(lbfgs.weights, request);
  std::vector<std::vector<ReboundPair>> pairs;
  BSplineTrajectory current = initial;
  int rebounds = 0;
  for (int round = 0; round <= config_.max_rebounds; ++round) {
    const std::size_t added = addReboundPairs(map, current, &pairs, config_.astar, lbfgs.weights.d_opt);
    if (round > 0 && added == 0) break;
    const SplineObjective objective(current, lbfgs.weights, vehicle_,
                                    pairTerm(pairs, lbfgs.weights.d_opt), request.workspace);
    OptimizeResult r = minimiseWithLbfgs(objective, lbfgs, request.deadline);
    if (round == 0) result.initial_cost = r.initial_cost;
    result.iterations += r.iterations;
    result.evaluations += r.evaluations;
    result.status = r.status;
    result.stop_reason = r.stop_reason;
    result.final_cost = r.final_cost;
    current = r.trajectory;
    rebounds = round;
    if (request.deadline.expired()) break;
  }
  result.trajectory = current;
  result.stop_reason += ", " + std::to_string(rebounds) + " rebound(s)";
  result.time_ms = sw.elapsedMs();
  return result;
}

}  // namespace poiplan::optim
