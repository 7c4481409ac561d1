#include "hybrid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "poiplan/error.hpp"
#include "poiplan/search_common/clearance.hpp"
#include "poiplan/search_common/dynamic_limits.hpp"
#include "poiplan/search_common/poi_recorder.hpp"
#include "poiplan/search_common/search_run.hpp"
#include "poiplan/search_common/coarse_distance_field.hpp"
#include "pontryagin_heuristic.hpp"

namespace poiplan::hybrid_astar {
namespace {

// Energy of a segment's jerk, integral of |j(t)|^2: exact 3-point Gauss-Legendre (j is quadratic).
double jerkEnergy(const PolySegment& s) {
  const double T = s.duration;
  if (!(T > 0.0)) return 0.0;
  constexpr double kNodes[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
  constexpr double kWeights[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += kWeights[i] * s.sample(0.5 * T * (kNodes[i] + 1.0)).j.squaredNorm();
  return 0.5 * T * sum;
}

// Heap order: smallest f first, then the older node (deterministic ties).
struct HeapLess {
  bool operator()(const std::pair<double, std::int32_t>& a,
                  const std::pair<double, std::int32_t>& b) const {
    return a.first > b.first || (a.first == b.first && a.second > b.second);
  }
};

}  // namespace

namespace {
/// hybrid_astar: each parameter stated once (param_table.hpp).
const ParamTable<HybridAStarConfig>& table() {
  static const ParamTable<HybridAStarConfig> built = [] {
    using C = HybridAStarConfig;
    ParamTable<C> t;
    t.include(&C::common, search::commonSearchTable())
        .number("max_jerk", &C::max_jerk, 0.01, 1000.0, "m/s^3",
                "cap of the jerk per axis; each duration tau uses min(max_jerk, max_acc / tau)")
        .integer("jerk_levels", &C::jerk_levels, 1, 4, "",
                 "jerk values per axis and sign: (2 levels + 1)^3 inputs per duration")
        .number("max_duration", &C::max_duration, 0.01, 10.0, "s", "longest motion primitive")
        .integer("duration_steps", &C::duration_steps, 1, 8, "",
                 "primitive durations max_duration * k / steps, k = 1..steps")
        .number("time_weight", &C::time_weight, 1e-6, 1e6, "1/s",
                "rho: cost per second of flight, added to the jerk energy in g and in h")
        .number("heuristic_weight", &C::heuristic_weight, 1.0, 100.0, "",
                "epsilon in f = g + epsilon h; 1 keeps A* optimal, larger expands fewer nodes")
        .integer("one_shot_interval", &C::one_shot_interval, 1, 1000, "",
                 "expansions between attempts of the analytic connection to the goal")
        .integer("max_nodes", &C::max_nodes, 16, 100000000, "", "node pool size")
        .number("prune_resolution", &C::prune_resolution, 0.0, 10.0, "m",
                "voxel size of pruning (one node per voxel); 0 = the map's resolution")
        .flag("obstacle_heuristic", &C::obstacle_heuristic,
              "raise the heuristic by the free-path distance to the goal on the map's voxels "
              "(a Dijkstra per query over cells of 1 or 2 voxels that see every wall)")
        .choice("obstacle_bound", &C::obstacle_bound,
                {{"stretch", C::ObstacleBound::kStretch}, {"duration", C::ObstacleBound::kDuration}},
                "how the field raises h: stretch = Pontryagin to the goal moved out by the detour "
                "ratio (inflated, guides the search through windows); duration = least Pontryagin "
                "cost over durations >= the free-path length / max_vel (admissible as far as that "
                "length bound is, docs/searchers.md; weak at the default time_weight)");
    t.integer("obstacle_after_expansions", &C::obstacle_after_expansions, 0, 100000000, "",
              "build the field only when the search has not ended after this many expansions "
              "(0: before the first); the open nodes are then reordered by the new heuristic");
    t.number("obstacle_lookahead", &C::obstacle_lookahead, 0.0, 100.0, "m",
             "stretch: aim the stretched goal at the point this far down the field's walk (0: "
             "along the straight line to the goal)");
    search::bindPoiSource(t, &C::poi_source);
    t.include(&C::obstacle_field, search::freePathFieldTable());
    return t;
  }();
  return built;
}
}  // namespace

HybridAStarConfig HybridAStarConfig::fromParams(const ParamSet& p) { return table().read(p); }

void HybridAStarConfig::validate(const std::string& owner) const { table().check(*this, owner); }

ParamSchema hybridAStarSchema() { return table().schema(); }

HybridAStar::HybridAStar(HybridAStarConfig config, const Vehicle& vehicle)
    : config_(std::move(config)), limits_(search::checkedLimits(vehicle, "searcher 'hybrid_astar'")) {
  config_.validate("searcher 'hybrid_astar'");
  const int m = config_.jerk_levels;
  for (int k = config_.duration_steps; k >= 1; --k) {
    const double tau = config_.max_duration * k / config_.duration_steps;
    const double j = std::min(config_.max_jerk, limits_.max_acc / tau);
    for (int x = -m; x <= m; ++x)
      for (int y = -m; y <= m; ++y)
        for (int z = -m; z <= m; ++z)
          primitives_.push_back({Vec3(x, y, z) * (j / m), tau});
  }
}

std::uint64_t HybridAStar::voxelKey(const Vec3& p) const {
  auto axis = [&](int i) {
    const auto v = static_cast<std::int64_t>(std::floor((p[i] - origin_[i]) * inv_prune_)) + (1 << 20);
    return static_cast<std::uint64_t>(v) & ((std::uint64_t{1} << 21) - 1);
  };
  return axis(0) | (axis(1) << 21) | (axis(2) << 42);
}

HeuristicValue HybridAStar::heuristicAt(const State& s, const State& goal) const {
  const double rho = config_.time_weight;
  if (!config_.obstacle_heuristic || !field_.built()) return pontryaginHeuristic(s, goal, rho);
  const double b = field_.gridBound(s.p);
  if (std::isinf(b)) return {std::numeric_limits<double>::infinity(), 0.0};
  const Vec3 dp = goal.p - s.p;
  const double straight = dp.norm();
  if (config_.obstacle_bound == HybridAStarConfig::ObstacleBound::kDuration) {
    const double length = std::max(straight, b / search::CoarseDistanceField::kWalkRatio - field_slack_);
    return obstacleAwareHeuristic(s, goal, rho, limits_.max_vel, length);
  }
  const double o = field_.octileToGoal(s.p);
  // The field sums float steps: B within 1e-4 m of O is free space.
  // (Aiming down the walk there too was tried: docs/searchers.md.)
  if (!(o > 0.0) || !(b > o + 1e-4)) return pontryaginHeuristic(s, goal, rho);
  State stretched = goal;
  const double ratio = b / o;
  // Aimed down the field's walk (toward the window) when a lookahead is set, else along the
  // straight line; either way the detour ratio b / o lengthens the straight distance.
  const double lookahead = config_.obstacle_lookahead;
  const auto w = lookahead > 0.0 ? field_.waypoint(s.p, lookahead) : std::nullopt;
  if (w && (*w - s.p).norm() > 1e-6)
    stretched.p = s.p + (*w - s.p).normalized() * (straight * ratio);
  else
    stretched.p = s.p + dp * ratio;
  return pontryaginHeuristic(s, stretched, rho);
}

double HybridAStar::heuristic(const State& s, const State& goal) const {
  return heuristicAt(s, goal).cost;
}

double HybridAStar::trajectoryCost(const PolyTrajectory& trajectory) const {
  double cost = config_.time_weight * trajectory.duration();
  for (const auto& s : trajectory.segments()) cost += jerkEnergy(s);
  return cost;
}

SearchResult HybridAStar::finish(std::int32_t node, const PolySegment& last, SearchResult r) const {
  std::vector<PolySegment> chain{last};
  PointList points{last.sample(last.duration).p};
  for (std::int32_t i = node; i >= 0; i = nodes_[static_cast<std::size_t>(i)].parent) {
    const Node& n = nodes_[static_cast<std::size_t>(i)];
    points.push_back(n.state.p);
    if (n.parent >= 0)
      chain.push_back(PolySegment::constantJerk(nodes_[static_cast<std::size_t>(n.parent)].state,
                                                n.jerk, n.tau));
  }
  std::reverse(chain.begin(), chain.end());
  std::reverse(points.begin(), points.end());
  r.trajectory = PolyTrajectory(std::move(chain));
  r.waypoints = std::move(points);
  r.cost = trajectoryCost(r.trajectory);
  r.status = SearchStatus::kSuccess;
  return r;
}

SearchResult HybridAStar::search(const MapQueries& map, const State& start, const State& goal,
                                 const Deadline& host_deadline) {
  // poi_source: search records while checking (run.examined()); path records along the result.
  search::SearchRun run(map, host_deadline, config_.common, config_.common.d_sear,
                        config_.poi_source);
  if (auto bad = run.screen(start, goal, limits_)) return *bad;
  const Deadline& deadline = run.deadline();
  const search::ClearanceChecker& checker = run.checker();
  search::PoiRecorder* const examined = run.examined();

  origin_ = map.bounds().min();
  inv_prune_ = 1.0 / (config_.prune_resolution > 0.0 ? config_.prune_resolution : map.resolution());
  nodes_.clear();
  index_.clear();
  open_.clear();
  nodes_.reserve(static_cast<std::size_t>(std::min<std::int64_t>(config_.max_nodes, 8192)));
  field_ = search::FreePathField();
  field_slack_ = std::sqrt(3.0) * map.resolution();
  const auto build_after = static_cast<std::size_t>(config_.obstacle_after_expansions);
  if (config_.obstacle_heuristic && build_after == 0)
    field_.build(map, start.p, goal.p, config_.obstacle_field);
  auto heuristicOf = [&](const State& s) { return heuristicAt(s, goal); };

  const double rho = config_.time_weight;
  const double eps = config_.heuristic_weight;
  SearchResult result;
  checker.isFree(start.p, examined);  // the start's own POI
  {
    Node n;
    n.state = start;
    const HeuristicValue h = heuristicOf(start);
    if (std::isinf(h.cost)) {
      result.status = SearchStatus::kNoPath;
      result.message = "the goal is not reachable from the start on the map's voxels (the "
                       "obstacle heuristic's free-path field)";
      return run.finish(result);
    }
    n.f = eps * h.cost;
    n.one_shot_T = h.duration;
    nodes_.push_back(n);
    index_.emplace(voxelKey(start.p), 0);
    open_.emplace_back(n.f, 0);
  }

  // The analytic connection from a node to the goal, checked like a primitive.
  auto oneShot = [&](const Node& n, PolySegment* out) {
    const double T0 = std::max(0.05, n.one_shot_T);
    for (double T = T0; T <= 3.0 * T0; T *= 1.1) {
      const PolySegment seg = PolySegment::minimumJerk(n.state, goal, T);
      // Samples bound the maxima from below: a duration they show too fast is skipped without
      // the exact (root-finding) maxima, with the same outcome.
      if (search::sampledMaxNorm(seg, 2, 4) > limits_.max_acc * (1 + 1e-9) ||
          search::sampledMaxNorm(seg, 1, 4) > limits_.max_vel * (1 + 1e-9))
        continue;
      if (search::maxAcceleration(seg) > limits_.max_acc * (1 + 1e-9)) continue;
      const double vmax = search::maxSpeed(seg);
      if (vmax > limits_.max_vel * (1 + 1e-9)) continue;
      if (!checker.isSegmentFree(seg, vmax, examined)) return false;
      *out = seg;
      return true;
    }
    return false;
  };

  std::size_t expansions = 0;
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), HeapLess{});
    const auto [f, idx] = open_.back();
    open_.pop_back();
    Node& cur = nodes_[static_cast<std::size_t>(idx)];
    if (cur.closed || f != cur.f) continue;  // stale heap entry
    cur.closed = true;
    ++expansions;
    result.expanded_nodes = expansions;
    if (deadline.expired()) {
      result.status = SearchStatus::kBudgetExceeded;
      result.message = "time budget exceeded after " + std::to_string(expansions) + " expansions";
      return run.finish(result);
    }
    if (config_.obstacle_heuristic && !field_.built() && expansions > build_after) {
      // The plain heuristic did not end the search soon: build the field and order the open
      // nodes by the new heuristic (nodes whose cell cannot reach the goal's leave the list).
      field_.build(map, start.p, goal.p, config_.obstacle_field);
      open_.clear();
      for (std::size_t i = 0; i < nodes_.size(); ++i) {
        Node& n = nodes_[i];
        if (n.closed) continue;
        const HeuristicValue h = heuristicOf(n.state);
        if (std::isinf(h.cost)) {
          n.closed = true;
          continue;
        }
        n.f = n.g + eps * h.cost;
        n.one_shot_T = h.duration;
        open_.emplace_back(n.f, static_cast<std::int32_t>(i));
      }
      std::make_heap(open_.begin(), open_.end(), HeapLess{});
    }
    if ((expansions - 1) % static_cast<std::size_t>(config_.one_shot_interval) == 0) {
      PolySegment last;
      if (oneShot(cur, &last)) return run.finish(finish(idx, last, result));
    }
    const State s = cur.state;  // `cur` may move when nodes_ grows
    const double g = cur.g;
    const std::uint64_t own_key = voxelKey(s.p);
    for (const Primitive& prim : primitives_) {
      const PolySegment seg = PolySegment::constantJerk(s, prim.jerk, prim.tau);
      const TrajectorySample end = seg.sample(prim.tau);
      if (!checker.inBounds(end.p)) continue;
      if (end.a.norm() > limits_.max_acc * (1 + 1e-9)) continue;
      if (end.v.norm() > limits_.max_vel * (1 + 1e-9)) continue;  // cheap before maxSpeed()
      const std::uint64_t key = voxelKey(end.p);
      if (key == own_key) continue;
      const double g_new = g + (prim.jerk.squaredNorm() + rho) * prim.tau;
      const auto it = index_.find(key);
      if (it != index_.end()) {
        const Node& other = nodes_[static_cast<std::size_t>(it->second)];
        if (other.closed || other.g <= g_new) continue;
      }
      const double vmax = search::maxSpeed(seg);
      if (vmax > limits_.max_vel * (1 + 1e-9)) continue;
      if (!checker.isSegmentFree(seg, vmax, examined)) continue;
      const State end_state = end.state();
      const HeuristicValue h = heuristicOf(end_state);
      if (std::isinf(h.cost)) continue;  // its coarse cell cannot reach the goal's
      std::int32_t target;
      if (it != index_.end()) {
        target = it->second;
      } else {
        if (static_cast<std::int64_t>(nodes_.size()) >= config_.max_nodes) {
          result.status = SearchStatus::kBudgetExceeded;
          result.message = "node pool of " + std::to_string(config_.max_nodes) + " nodes exhausted";
          return run.finish(result);
        }
        target = static_cast<std::int32_t>(nodes_.size());
        nodes_.emplace_back();
        index_.emplace(key, target);
      }
      Node& n = nodes_[static_cast<std::size_t>(target)];
      n.state = end_state;
      n.g = g_new;
      n.f = g_new + eps * h.cost;
      n.one_shot_T = h.duration;
      n.jerk = prim.jerk;
      n.tau = prim.tau;
      n.parent = idx;
      open_.emplace_back(n.f, target);
      std::push_heap(open_.begin(), open_.end(), HeapLess{});
      ++result.generated_nodes;
    }
  }
  result.status = SearchStatus::kNoPath;
  result.message = "open set exhausted after " + std::to_string(expansions) + " expansions";
  return run.finish(result);
}

}  // namespace poiplan::hybrid_astar
