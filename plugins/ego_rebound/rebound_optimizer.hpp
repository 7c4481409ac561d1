// `ego_rebound`: the EgoPlanner-style baseline (Zhou et al., "EGO-Planner: an
// ESDF-free gradient-based local planner for quadrotors", RA-L 2021; paper §2
// and §4.1.4). It needs no distance field. Control points that lie in the
// inflated occupancy form colliding stretches; a grid A* detour around each
// stretch gives every such control point q_i an anchor p on the obstacle
// surface and a direction v towards the detour, and the obstacle distance
// becomes d_i = (q_i - p) . v. The same phi, smoothness and feasibility terms
// as nlopt_lbfgs are minimised with NLopt's L-BFGS; when the result uncovers
// new colliding control points, new {p, v} pairs are added and it optimises
// again ("rebound"), up to `max_rebounds` times. Control points that never
// collided get no obstacle term at all: that is the weakness the paper
// measures (trajectories that graze obstacles).
#pragma once

#include <vector>

#include "lbfgs_solve.hpp"
#include "local_astar.hpp"
#include "poiplan/optimizer.hpp"

namespace poiplan::optim {

/// One {p, v} pair: an obstacle-surface anchor and the escape direction.
struct ReboundPair {
  Vec3 p;
  Vec3 v;
};

struct ReboundConfig {
  LbfgsConfig lbfgs;
  int max_rebounds = 5;
  LocalAstarConfig astar;
};

/// Adds pairs for free control points whose stretch of the curve (or which
/// themselves) lie in the inflated occupancy and have none yet; returns how
/// many pairs were added. Anchors lie on the surface of the inflated
/// occupancy; `extra_reach` lengthens the march out of it beyond the detour.
std::size_t addReboundPairs(const MapQueries& map, const BSplineTrajectory& traj,
                            std::vector<std::vector<ReboundPair>>* pairs,
                            const LocalAstarConfig& astar, double extra_reach);

/// phi((q_i - p) . v) summed over the pairs of control point i.
ObstacleTerm pairTerm(const std::vector<std::vector<ReboundPair>>& pairs, double d_opt);

class ReboundOptimizer final : public Optimizer {
 public:
  ReboundOptimizer(const ParamSet& params, const PluginContext& context);
  static ParamSchema schema();
  OptimizeResult optimize(const MapQueries& map, const BSplineTrajectory& initial,
                          const OptimizeRequest& request) override;
  double clearanceTarget() const override { return config_.lbfgs.weights.d_opt; }

 private:
  ReboundConfig config_;
  Vehicle vehicle_;
};

}  // namespace poiplan::optim
