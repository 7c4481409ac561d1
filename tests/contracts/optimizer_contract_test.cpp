// The Optimizer contract, run over every bundled optimizer loaded with dlopen from the build
// tree (nlopt_lbfgs, ipopt, ego_rebound; skipped when not built), or over one third-party
// optimizer (contract_support.hpp: POIPLAN_CONTRACT_PLUGIN).
//
// The contract (OptimizerContract) holds rules any correct optimizer keeps, whatever it
// optimises for, so that a plain smoother passes: a finite result with the input's knot
// interval, at least 6 control points and the first and last three unchanged (the boundary
// states); sane diagnostics; it stops once its deadline has expired and says so; equal inputs
// give equal results; it works with and without obstacles; free control points stay in the
// requested workspace. No verdict depends on the machine's speed: deadlines expire after a
// number of polls (deadline.hpp), never after a time. How *well* an optimizer avoids
// obstacles is a quality property, tested for the bundled optimizers only (OptimizerQuality).
//
// Each rule is a function that returns what the optimizer broke, or "" (as the host's own
// checks in plugin_contracts.hpp do), so that the suite can show on deliberately broken
// optimizers that every rule can fail (SuiteCatchesFaults, in the poiplan tree only).
//
// Scenes use the header-only reference map (reference_map.hpp) with a 1 m band, the bundled
// optimizers' default clearance target d_opt; the ground truth is the obstacle points.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "contract_support.hpp"
#include "poiplan/bspline_fit.hpp"
#include "poiplan/plugin_contracts.hpp"
#include "reference_map.hpp"

namespace poiplan {
namespace {

constexpr double kRes = 0.1;
constexpr double kDMap = 1.0;
const Box3 kBounds(Vec3(-1, -3, 0), Vec3(11, 3, 3));
/// The planner's workspace: the map shrunk by the default body radius (0.15 m).
const Box3 kWorkspace(Vec3(-0.85, -2.85, 0.15), Vec3(10.85, 2.85, 2.85));
/// How far a free control point may leave the workspace [m]. The bundled optimizers bound it
/// with a penalty, whose equilibrium excursion is below a millimetre at the default weights.
constexpr double kWorkspaceTol = 0.01;
/// Polls of an expired deadline an optimizer may make before it returns: each nested loop
/// polls once on its way out (NLopt's L-BFGS evaluates a few more times after a forced stop,
/// but lbfgs_common polls no more once stopped). An optimizer that works on polls once per
/// iteration, and the bundled ones allow 200 iterations.
constexpr int kPollsAfterExpiry = 5;
/// The request's obstacle weight scale where a strong push is wanted (as after safety retries).
constexpr double kStrongPush = 10.0;

const PluginRegistry& registry() {
  static const auto r = contract::contractRegistry();
  return *r;
}

/// Numbers in messages: six significant digits (0.0123457, 1.2, 2e-07).
std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}
std::string fmt(const Vec3& v) {
  return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]";
}

// --- scenes and inputs -------------------------------------------------------------------

struct Scene {
  std::unique_ptr<test::ReferenceMap> map;
  PointList obstacles;  ///< the ground truth: occupied voxel centres
};

Scene makeScene(const std::vector<Box3>& boxes) {
  Scene s;
  s.map = std::make_unique<test::ReferenceMap>(test::ReferenceMap::Config{kRes, kDMap, kRes});
  s.map->reset(kBounds);
  for (const Box3& b : boxes) {
    const PointList pts = s.map->boxPoints(b);
    s.obstacles.insert(s.obstacles.end(), pts.begin(), pts.end());
  }
  s.map->insertObstacles(s.obstacles);
  return s;
}
Scene emptyScene() {
  return makeScene({});
}
/// A 0.2 m square pillar over the full height at (5, 0.3).
Scene pillarScene() {
  return makeScene({Box3(Vec3(4.9, 0.2, 0.0), Vec3(5.1, 0.4, 3.0))});
}
/// A 0.2 m thick slab at z 1.0..1.2 over the whole width around x = 5: a trajectory below it
/// is pushed towards the floor.
Scene slabScene() {
  return makeScene({Box3(Vec3(4.5, -3.0, 1.0), Vec3(5.5, 3.0, 1.2))});
}

/// A minimum-jerk connection fitted with knots at most 0.2 s apart, as the planner fits a
/// search result (about 0.5 m between control points at these speeds).
BSplineTrajectory connection(const State& from, const State& to, double duration) {
  PolyTrajectory t;
  t.append(PolySegment::minimumJerk(from, to, duration));
  return fitBSpline(t, 0.2);
}
State rest(const Vec3& p) {
  return State{p, Vec3::Zero(), Vec3::Zero()};
}
/// Rest to rest along x at height z and offset y.
BSplineTrajectory straightLine(double y, double z) {
  return connection(rest(Vec3(0, y, z)), rest(Vec3(10, y, z)), 7.0);
}
/// From a moving, accelerating start: the fixed control points then fix velocity and
/// acceleration too, which a change of the knot interval would break.
BSplineTrajectory fromAMovingStart() {
  return connection(State{Vec3(0, -1, 1.5), Vec3(1.2, 0.6, 0.2), Vec3(0.4, -0.2, 0.0)},
                    rest(Vec3(10, 1, 1.4)), 8.0);
}

double groundTruthClearance(const Trajectory& t, const PointList& obstacles) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : t.sampleEvery(0.01))
    for (const auto& o : obstacles) best = std::min(best, (s.p - o).squaredNorm());
  return std::sqrt(best);
}

// --- the rules ----------------------------------------------------------------------------

/// The optimizer under test, for the failure lines of the rules below (set by the fixture).
std::string& testedOptimizer() {
  static std::string who = "optimizer";
  return who;
}

/// optimizer.optimize() under the suite's guard (contract::withinGuard): what it throws is one
/// failure line naming the type, and ends the check; a call that has not returned within the
/// hang guard fails the check with the rule named.
OptimizeResult guardedOptimize(Optimizer& optimizer, const MapQueries& map, const BSplineTrajectory& input,
                               const OptimizeRequest& request) {
  return contract::withinGuard(testedOptimizer(), "optimize()",
                               [&] { return optimizer.optimize(map, input, request); });
}

using MakeOptimizer = std::function<PluginPtr<Optimizer>()>;

OptimizeRequest unlimited() {
  return OptimizeRequest{};
}

/// What a result for `input` breaks, or "": the host's checks (>= 6 finite control points, a
/// positive knot interval, the fixed ends), the input's knot interval (with the fixed control
/// points it keeps the boundary states), a status of the enum, non-negative counts, a finite
/// non-negative time and cost terms, and a stop reason.
std::string checkResult(const OptimizeResult& r, const BSplineTrajectory& input) {
  if (std::string broken = contracts::checkOptimizeResult(r, input); !broken.empty()) return broken;
  const double dt = r.trajectory.knotInterval(), dt0 = input.knotInterval();
  if (std::abs(dt - dt0) > 1e-12 * dt0)
    return "its knot interval " + fmt(dt) + " s differs from the input's " + fmt(dt0) +
           " s (the fixed control points keep the boundary states only at the same interval)";
  const int status = static_cast<int>(r.status);
  if (status < static_cast<int>(OptimizeStatus::kConverged) ||
      status > static_cast<int>(OptimizeStatus::kFailed))
    return "its status " + std::to_string(status) + " is not an OptimizeStatus";
  if (r.iterations < 0) return "iterations = " + std::to_string(r.iterations) + " < 0";
  if (r.evaluations < 0) return "evaluations = " + std::to_string(r.evaluations) + " < 0";
  if (!(std::isfinite(r.time_ms) && r.time_ms >= 0.0))
    return "time_ms = " + fmt(r.time_ms) + " is not a finite time >= 0";
  for (const auto& [what, c] :
       {std::pair{"initial_cost", r.initial_cost}, std::pair{"final_cost", r.final_cost}})
    for (const double term : {c.smoothness, c.obstacle, c.feasibility})
      if (!(std::isfinite(term) && term >= 0.0))
        return std::string(what) + " has a term " + fmt(term) + " that is not finite and >= 0";
  if (r.stop_reason.empty()) return "its stop_reason is empty (say why it stopped)";
  return "";
}

/// One call with an unlimited deadline: a result that keeps the contract and does not claim
/// the deadline stopped it.
std::string checkUnlimited(const MakeOptimizer& make, const MapQueries& map,
                           const BSplineTrajectory& input,
                           const OptimizeRequest& request = unlimited()) {
  const OptimizeResult r = guardedOptimize(*make(), map, input, request);
  if (std::string broken = checkResult(r, input); !broken.empty()) return broken;
  if (r.status == OptimizeStatus::kBudgetExceeded)
    return "it reported kBudgetExceeded without a deadline (" + r.stop_reason + ")";
  return "";
}

bool sameResult(const OptimizeResult& a, const OptimizeResult& b) {
  return a.status == b.status && a.iterations == b.iterations && a.evaluations == b.evaluations &&
         a.trajectory.knotInterval() == b.trajectory.knotInterval() &&
         a.trajectory.controlPoints() == b.trajectory.controlPoints();
}

/// Equal inputs give equal results: two objects made alike, and a second call on the first.
std::string checkDeterministic(const MakeOptimizer& make, const MapQueries& map,
                               const BSplineTrajectory& input) {
  auto first = make();
  const OptimizeResult a = guardedOptimize(*first, map, input, unlimited());
  const OptimizeResult b = guardedOptimize(*make(), map, input, unlimited());
  if (!sameResult(a, b))
    return "two optimizers made alike returned different results for the same input";
  const OptimizeResult c = guardedOptimize(*first, map, input, unlimited());
  if (!sameResult(a, c))
    return "a second call with the same input returned a different result (state kept "
           "between calls)";
  return "";
}

/// A deadline that expires after `polls` polls and counts the polls made after that.
struct CountingDeadline {
  std::shared_ptr<int> made = std::make_shared<int>(0);
  int allowed = 0;
  Deadline deadline() const {
    return Deadline::when([made = made, allowed = allowed] { return ++*made > allowed; });
  }
  int pollsAfterExpiry() const { return std::max(0, *made - allowed - 1); }
};

/// With a deadline that expires after `polls` polls (0: Deadline::expiredNow() as well), it
/// returns a result that keeps the contract, polls the expired deadline at most a few more
/// times, and reports kBudgetExceeded unless it returns what it returns without a deadline
/// (it finished before it had to look).
std::string checkDeadline(const MakeOptimizer& make, const MapQueries& map, const BSplineTrajectory& input,
                          int polls) {
  const OptimizeResult full = guardedOptimize(*make(), map, input, unlimited());
  const auto judge = [&](const OptimizeResult& r, const std::string& which) -> std::string {
    if (std::string broken = checkResult(r, input); !broken.empty()) return which + ": " + broken;
    if (r.status != OptimizeStatus::kBudgetExceeded && !sameResult(r, full))
      return which + ": it returned " + toString(r.status) + " (" + r.stop_reason +
             ") with a result other than its unlimited one: a result cut short by the deadline "
             "must say kBudgetExceeded";
    return "";
  };
  if (polls == 0) {
    OptimizeRequest request;
    request.deadline = Deadline::expiredNow();
    if (std::string broken =
            judge(guardedOptimize(*make(), map, input, request), "Deadline::expiredNow()");
        !broken.empty())
      return broken;
  }
  CountingDeadline counter;
  counter.allowed = polls;
  OptimizeRequest request;
  request.deadline = counter.deadline();
  const OptimizeResult r = guardedOptimize(*make(), map, input, request);
  const std::string which = "a deadline expiring after " + std::to_string(polls) + " polls";
  if (std::string broken = judge(r, which); !broken.empty()) return broken;
  if (counter.pollsAfterExpiry() > kPollsAfterExpiry)
    return which + ": it polled the expired deadline " +
           std::to_string(counter.pollsAfterExpiry()) + " more times (allowed " +
           std::to_string(kPollsAfterExpiry) + "): it kept working after the deadline";
  return "";
}

/// With a workspace, every free control point of the result lies in it, widened to contain
/// the fixed control points (optimizer.hpp), within kWorkspaceTol.
std::string checkWorkspace(const MakeOptimizer& make, const MapQueries& map,
                           const BSplineTrajectory& input, const Box3& workspace,
                           double obstacle_weight_scale) {
  OptimizeRequest request;
  request.workspace = workspace;
  request.obstacle_weight_scale = obstacle_weight_scale;
  const OptimizeResult r = guardedOptimize(*make(), map, input, request);
  if (std::string broken = checkResult(r, input); !broken.empty()) return broken;
  const PointList& q = r.trajectory.controlPoints();
  const PointList& q0 = input.controlPoints();
  Box3 box = workspace;
  for (std::size_t k = 0; k < 3; ++k) {
    box.extend(q0[k]);
    box.extend(q0[q0.size() - 1 - k]);
  }
  for (std::size_t i = 3; i + 3 < q.size(); ++i) {
    const double out = (q[i] - q[i].cwiseMax(box.min()).cwiseMin(box.max())).norm();
    if (out > kWorkspaceTol)
      return "free control point " + std::to_string(i) + " " + fmt(q[i]) + " lies " + fmt(out) +
             " m outside the workspace " + fmt(Vec3(box.min())) + " .. " + fmt(Vec3(box.max())) +
             " (allowed " + fmt(kWorkspaceTol) + " m)";
  }
  return "";
}

// --- the suite ----------------------------------------------------------------------------

std::vector<std::string> optimizersToTest() {
  return contract::pluginsToTest({"nlopt_lbfgs", "ipopt", "ego_rebound"});
}

/// A check of the suite (its rule, what the optimizer broke or "") as one failure line that names
/// the optimizer, the rule and what it broke; `...` may add a context.
#define EXPECT_KEPT(rule, ...) expectKept(__FILE__, __LINE__, rule, __VA_ARGS__)

class OptimizerContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    testedOptimizer() = who();
    if (contract::hasPlugin(registry(), PluginKind::kOptimizer, GetParam())) return;
    if (contract::bundledRun())
      GTEST_SKIP() << "optimizer plugin '" << GetParam() << "' is not built";
    FAIL() << contract::whyMissing(registry(), PluginKind::kOptimizer, GetParam());
  }
  /// "optimizer 'NAME'", for failure lines.
  std::string who() const { return "optimizer '" + GetParam() + "'"; }
  void expectKept(const char* file, int line, const std::string& rule, const std::string& broken,
                  const std::string& context = "") const {
    if (broken.empty()) return;
    ADD_FAILURE_AT(file, line) << contract::breach(
        who(), rule, context.empty() ? broken : context + ": " + broken);
  }

  /// The plugin at its defaults and the overrides of POIPLAN_CONTRACT_PARAMS.
  MakeOptimizer maker() const {
    const std::string name = GetParam();
    return [name] {
      const PluginInfo& info = registry().find(PluginKind::kOptimizer, name);
      ParamSet p = ParamSet::defaults(info.descriptor.schema, "optimizer '" + name + "'");
      contract::applyOverrides(info.descriptor.schema, &p);
      PluginContext ctx;
      ctx.seed = 7;
      return registry().makeOptimizer(name, p, ctx);
    };
  }
};

TEST_P(OptimizerContract, KeepsTheContractOnAnEmptyMap) {
  contract::guarded(who(), [&] {
    const Scene scene = emptyScene();
    EXPECT_KEPT("a result keeps the contract on an empty map",
                checkUnlimited(maker(), *scene.map, straightLine(0.0, 1.5)));
    EXPECT_KEPT("a result keeps the contract on an empty map",
                checkUnlimited(maker(), *scene.map, fromAMovingStart()));
  });
}

TEST_P(OptimizerContract, KeepsTheContractNearAnObstacle) {
  contract::guarded(who(), [&] {
    const Scene scene = pillarScene();
    const auto input = straightLine(0.0, 1.5);  // 0.25 m from the pillar
    ASSERT_LT(groundTruthClearance(input, scene.obstacles), 0.3);
    EXPECT_KEPT("a result keeps the contract near an obstacle",
                checkUnlimited(maker(), *scene.map, input));
    OptimizeRequest strong;
    strong.obstacle_weight_scale = kStrongPush;
    strong.feasibility_weight_scale = kStrongPush;
    EXPECT_KEPT("a result keeps the contract near an obstacle",
                checkUnlimited(maker(), *scene.map, input, strong), "with weight scales 10");
  });
}

TEST_P(OptimizerContract, KeepsTheContractWhenTheInputCollides) {
  contract::guarded(who(), [&] {
    const Scene scene = pillarScene();
    const auto input = straightLine(0.3, 1.5);  // through the pillar
    ASSERT_LT(groundTruthClearance(input, scene.obstacles), kRes);
    EXPECT_KEPT("a result keeps the contract when the input collides",
                checkUnlimited(maker(), *scene.map, input));
    EXPECT_KEPT("a result keeps the contract when the input collides",
                checkUnlimited(maker(), *scene.map, fromAMovingStart()));
  });
}

TEST_P(OptimizerContract, StopsOnceItsDeadlineHasExpiredAndSaysSo) {
  contract::guarded(who(), [&] {
    const Scene scene = pillarScene();
    EXPECT_KEPT("an optimizer stops once its deadline has expired and says so",
                checkDeadline(maker(), *scene.map, straightLine(0.3, 1.5), 0));
    EXPECT_KEPT("an optimizer stops once its deadline has expired and says so",
                checkDeadline(maker(), *scene.map, straightLine(0.3, 1.5), 3));
    EXPECT_KEPT("an optimizer stops once its deadline has expired and says so",
                checkDeadline(maker(), *scene.map, fromAMovingStart(), 1));
  });
}

TEST_P(OptimizerContract, EqualInputsGiveEqualResults) {
  contract::guarded(who(), [&] {
    const Scene scene = pillarScene();
    EXPECT_KEPT("equal inputs give equal results",
                checkDeterministic(maker(), *scene.map, straightLine(0.3, 1.5)));
    EXPECT_KEPT("equal inputs give equal results",
                checkDeterministic(maker(), *scene.map, fromAMovingStart()));
  });
}

TEST_P(OptimizerContract, KeepsFreeControlPointsInTheWorkspace) {
  contract::guarded(who(), [&] {
    // The slab pushes a line 0.5 m under it towards the floor of the workspace (z = 0.15).
    const Scene scene = slabScene();
    const auto input = straightLine(0.0, 0.5);
    EXPECT_KEPT("free control points stay in the workspace",
                checkWorkspace(maker(), *scene.map, input, kWorkspace, 1.0));
    EXPECT_KEPT("free control points stay in the workspace",
                checkWorkspace(maker(), *scene.map, input, kWorkspace, kStrongPush));
    // A start outside the workspace widens it to the fixed control points; no failure for that.
    const auto low = connection(rest(Vec3(0, 0, 0.05)), rest(Vec3(10, 0, 0.5)), 7.0);
    EXPECT_KEPT("free control points stay in the workspace",
                checkWorkspace(maker(), *scene.map, low, kWorkspace, kStrongPush));
  });
}

// No prefix: a check is OptimizerContract.<check>/<optimizer>.
INSTANTIATE_TEST_SUITE_P(, OptimizerContract, ::testing::ValuesIn(optimizersToTest()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           return contract::testName(param_info.param);
                         });

// --- quality of the bundled optimizers (not part of the contract) ------------------------

class OptimizerQuality : public OptimizerContract {};

TEST_P(OptimizerQuality, DoesNotReduceTheGroundTruthClearanceNearAnObstacle) {
  contract::guarded(who(), [&] {
    const Scene scene = pillarScene();
    const auto input = straightLine(0.0, 1.5);
    const double before = groundTruthClearance(input, scene.obstacles);
    const OptimizeResult r = guardedOptimize(*maker()(), *scene.map, input, unlimited());
    ASSERT_EQ(checkResult(r, input), "");
    EXPECT_GE(groundTruthClearance(r.trajectory, scene.obstacles), before - 1e-6) << r.stop_reason;
  });
}

TEST_P(OptimizerQuality, LeavesAStraightLineInAnEmptyMapOnIt) {
  contract::guarded(who(), [&] {
    const Scene scene = emptyScene();
    const auto input = straightLine(0.5, 1.5);
    const OptimizeResult r = guardedOptimize(*maker()(), *scene.map, input, unlimited());
    ASSERT_EQ(checkResult(r, input), "");
    for (const auto& s : r.trajectory.sampleEvery(0.05)) {
      EXPECT_NEAR(s.p.y(), 0.5, 1e-3) << "t = " << s.t;
      EXPECT_NEAR(s.p.z(), 1.5, 1e-3) << "t = " << s.t;
    }
  });
}

std::vector<std::string> bundledForQuality() {
  return contract::bundledRun() ? optimizersToTest() : std::vector<std::string>{};
}
INSTANTIATE_TEST_SUITE_P(Bundled, OptimizerQuality, ::testing::ValuesIn(bundledForQuality()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(OptimizerQuality);

// --- every rule can fail (in the poiplan tree only: these test the suite, not a plugin) ---
#ifdef POIPLAN_TEST_PLUGIN_DIR

/// Laplacian smoothing that polls its deadline once per sweep, with one fault on purpose.
class FaultyOptimizer final : public Optimizer {
 public:
  explicit FaultyOptimizer(std::string fault) : fault_(std::move(fault)) {}
  OptimizeResult optimize(const MapQueries&, const BSplineTrajectory& initial,
                          const OptimizeRequest& request) override {
    OptimizeResult r;
    r.trajectory = initial;
    r.status = OptimizeStatus::kMaxIterations;
    r.stop_reason = "200 sweeps";
    PointList& q = r.trajectory.mutableControlPoints();
    for (; r.iterations < 200; ++r.iterations) {
      if (request.deadline.expired() && fault_ != "ignores_the_deadline") {
        if (fault_ != "hides_the_deadline") {
          r.status = OptimizeStatus::kBudgetExceeded;
          r.stop_reason = "deadline";
        }
        break;
      }
      for (std::size_t i = 3; i + 3 < q.size(); ++i)
        q[i] += 0.05 * (0.5 * (q[i - 1] + q[i + 1]) - q[i]);
    }
    if (fault_ == "claims_the_deadline") r.status = OptimizeStatus::kBudgetExceeded;
    if (fault_ == "remembers") calls_ += 1;
    if (fault_ == "remembers" || fault_ == "random")
      q[q.size() / 2].z() += 1e-3 * (fault_ == "random" ? double(++global_calls_) : calls_);
    if (fault_ == "ignores_the_workspace")
      for (std::size_t i = 3; i + 3 < q.size(); ++i) q[i].z() -= 0.5;
    if (fault_ == "stretches_time")
      r.trajectory = BSplineTrajectory(q, 1.5 * initial.knotInterval());
    if (fault_ == "negative_time") r.time_ms = -1.0;
    if (fault_ == "nan_cost") r.final_cost.obstacle = std::numeric_limits<double>::quiet_NaN();
    if (fault_ == "no_reason") r.stop_reason.clear();
    if (fault_ == "too_few_points")
      r.trajectory = BSplineTrajectory(PointList(q.begin(), q.begin() + 5), 0.2);
    return r;
  }

 private:
  std::string fault_;
  int calls_ = 0;
  static inline int global_calls_ = 0;
};

MakeOptimizer faulty(const std::string& fault) {
  return [fault] { return PluginPtr<Optimizer>(new FaultyOptimizer(fault), {}); };
}

/// Every rule against a smoother without faults (it passes all) and with each fault (the rule
/// meant for it fails). Fixes the rules to the suite: a rule that cannot fail is no rule.
TEST(OptimizerContractSuite, CatchesEachFault) {
  const Scene empty = emptyScene(), pillar = pillarScene(), slab = slabScene();
  const auto line = straightLine(0.3, 1.5), low = straightLine(0.0, 0.5);
  const auto all = [&](const MakeOptimizer& make) {
    for (const std::string& broken :
         {checkUnlimited(make, *empty.map, line),
          checkUnlimited(make, *pillar.map, fromAMovingStart()),
          checkDeadline(make, *pillar.map, line, 0), checkDeadline(make, *pillar.map, line, 3),
          checkDeterministic(make, *pillar.map, line),
          checkWorkspace(make, *slab.map, low, kWorkspace, kStrongPush)})
      if (!broken.empty()) return broken;
    return std::string();
  };
  EXPECT_EQ(all(faulty("none")), "");
  for (const char* fault : {"hides_the_deadline", "ignores_the_deadline", "claims_the_deadline",
                            "remembers", "random", "ignores_the_workspace", "stretches_time",
                            "negative_time", "nan_cost", "no_reason", "too_few_points"}) {
    const std::string broken = all(faulty(fault));
    EXPECT_NE(broken, "") << fault << " was not caught";
    RecordProperty(fault, broken);
  }
}

/// The same rules catch the test plugin's faults through dlopen (tests/plugins).
TEST(OptimizerContractSuite, CatchesTheTestPluginsFaults) {
  const PluginRegistry tests(std::vector<SearchDir>{{POIPLAN_TEST_PLUGIN_DIR, "test"}});
  const auto make = [&](const std::string& fault) -> MakeOptimizer {
    return [&tests, fault] {
      const PluginInfo& info = tests.find(PluginKind::kOptimizer, "test_pass");
      ParamSet p = ParamSet::defaults(info.descriptor.schema, "optimizer 'test_pass'");
      p.set("fault", fault);
      return tests.makeOptimizer("test_pass", p, {});
    };
  };
  const Scene pillar = pillarScene();
  const auto line = straightLine(0.3, 1.5);
  EXPECT_EQ(checkUnlimited(make("none"), *pillar.map, line), "");
  EXPECT_EQ(checkDeadline(make("none"), *pillar.map, line, 0), "");
  for (const char* fault : {"empty", "moved_ends", "nan"})
    EXPECT_NE(checkUnlimited(make(fault), *pillar.map, line), "") << fault << " was not caught";
  EXPECT_THROW(make("throw_int")()->optimize(*pillar.map, line, unlimited()), int);
  // fault=late (sleeping past the deadline) is the host's to catch (checkPunctuality): a suite
  // verdict must not depend on the machine's speed.
}
#endif

}  // namespace
}  // namespace poiplan
