#include "ompl_search.hpp"


#include <mutex>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <sstream>

#include "poiplan/error.hpp"
#include "poiplan/log.hpp"
#include "poiplan/search_common/clearance.hpp"
#include "poiplan/search_common/poi_recorder.hpp"
#include "poiplan/search_common/search_run.hpp"

namespace poiplan::ompl_planners {
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace {

// OMPL's messages to the host's logger (poiplan/log.hpp) at debug level; installed while any
// searcher lives, then the previous handler is put back (the handler is code in this shared
// object).
class HostLogHandler final : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char*, int) override {
    if (!poiplan::log::enabled(poiplan::log::Level::kDebug)) return;
    static const char* kNames[] = {"dev2", "dev1", "debug", "info", "warn", "error", "none"};
    const int i = static_cast<int>(level) + 2;
    poiplan::log::debug("searcher 'ompl'",
                        std::string("ompl ") + (i >= 0 && i < 7 ? kNames[i] : "?") + ": " + text);
  }
};

std::mutex g_handler_mutex;
int g_handler_users = 0;
ompl::msg::OutputHandler* g_previous_handler = nullptr;
HostLogHandler g_handler;

void acquireHandler() {
  std::lock_guard<std::mutex> lock(g_handler_mutex);
  if (g_handler_users++ == 0) {
    g_previous_handler = ompl::msg::getOutputHandler();
    ompl::msg::useOutputHandler(&g_handler);
  }
}
void releaseHandler() {
  std::lock_guard<std::mutex> lock(g_handler_mutex);
  if (--g_handler_users == 0) ompl::msg::useOutputHandler(g_previous_handler);
}

std::uint32_t omplSeed(std::uint64_t seed) {
  // OMPL ignores a seed of 0 once sampling has started.
  const auto s = static_cast<std::uint32_t>(seed ^ (seed >> 32));
  return s == 0 ? 0x9E3779B9u : s;
}

Vec3 toVec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

// Motions checked exactly like every other searcher's segments (half-voxel samples, d_sear), so
// that every edge OMPL accepts is accepted again by the time parameterisation.
class ClearanceMotionValidator final : public ob::MotionValidator {
 public:
  ClearanceMotionValidator(const ob::SpaceInformationPtr& si, const search::ClearanceChecker& checker)
      : ob::MotionValidator(si), checker_(checker) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = checker_.isSegmentFree(toVec(s1), toVec(s2));
    ++(ok ? valid_ : invalid_);
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const Vec3 a = toVec(s1), b = toVec(s2);
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / checker_.spacing())));
    for (int i = 1; i <= n; ++i) {
      if (checker_.isFree(a + (static_cast<double>(i) / n) * (b - a))) continue;
      const double t = static_cast<double>(i - 1) / n;
      if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, t, last_valid.first);
      last_valid.second = t;
      ++invalid_;
      return false;
    }
    ++valid_;
    return true;
  }

 private:
  const search::ClearanceChecker& checker_;
};

}  // namespace

const std::vector<std::string>& omplPlannerNames() {
  static const std::vector<std::string> names{"RRTConnect", "RRTstar", "InformedRRTstar", "BITstar"};
  return names;
}

namespace {
/// ompl_*: each parameter stated once (param_table.hpp).
const ParamTable<OmplConfig>& table() {
  static const ParamTable<OmplConfig> built = [] {
    using C = OmplConfig;
    ParamTable<C> t;
    t.include(&C::common, search::commonSearchTable())
        .text("planner", &C::planner, omplPlannerNames(), "OMPL geometric planner")
        .integer("max_iterations", &C::max_iterations, 1, 1e9, "",
                 "planner iterations (termination-condition evaluations) at most; anytime "
                 "planners run until this or the time budget")
        .number("range", &C::range, 0.0, 1000.0, "m",
                "extension length of RRTConnect/RRTstar/InformedRRTstar; 0 = OMPL's default")
        .flag("simplify", &C::simplify, "simplify the solution with OMPL's PathSimplifier")
        .include(&C::timing, search::timingTable());
    return t;
  }();
  return built;
}
}  // namespace

OmplConfig OmplConfig::fromParams(const ParamSet& p) { return table().read(p); }

void OmplConfig::validate(const std::string& owner) const { table().check(*this, owner); }

ParamSchema omplSchema() { return table().schema(); }

OmplSearch::OmplSearch(OmplConfig config, const PluginContext& context)
    : config_(std::move(config)),
      limits_(search::checkedLimits(context.vehicle, "searcher 'ompl'")),
      seed_(omplSeed(context.seed)) {
  config_.validate("searcher 'ompl'");
  acquireHandler();
}

OmplSearch::~OmplSearch() { releaseHandler(); }

SearchResult OmplSearch::search(const MapQueries& map, const State& start, const State& goal,
                                const Deadline& host_deadline) {
  search::SearchRun run(map, host_deadline, config_.common, config_.common.d_sear);
  if (auto bad = run.screen(start, goal, limits_)) return *bad;
  const Deadline& deadline = run.deadline();
  const search::ClearanceChecker& checker = run.checker();
  search::PoiRecorder& recorder = run.recorder();

  // Before any OMPL object exists: every RNG they create derives from this seed.
  ompl::RNG::setSeed(seed_);
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  const Box3 box = map.bounds();
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(static_cast<unsigned>(i), box.min()[i]);
    bounds.setHigh(static_cast<unsigned>(i), box.max()[i]);
  }
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([&checker](const ob::State* s) { return checker.isFree(toVec(s)); });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(
      std::min(1.0, checker.spacing() / space->getMaximumExtent()));
  ss.getSpaceInformation()->setMotionValidator(
      std::make_shared<ClearanceMotionValidator>(ss.getSpaceInformation(), checker));
  ob::ScopedState<> s0(space), s1(space);
  for (int i = 0; i < 3; ++i) {
    s0[static_cast<unsigned>(i)] = start.p[i];
    s1[static_cast<unsigned>(i)] = goal.p[i];
  }
  ss.setStartAndGoalStates(s0, s1, 0.5 * map.resolution());
  const auto si = ss.getSpaceInformation();
  ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  ob::PlannerPtr planner;
  if (config_.planner == "RRTConnect") {
    auto p = std::make_shared<og::RRTConnect>(si);
    if (config_.range > 0.0) p->setRange(config_.range);
    planner = p;
  } else if (config_.planner == "RRTstar") {
    auto p = std::make_shared<og::RRTstar>(si);
    if (config_.range > 0.0) p->setRange(config_.range);
    planner = p;
  } else if (config_.planner == "InformedRRTstar") {
    auto p = std::make_shared<og::InformedRRTstar>(si);
    if (config_.range > 0.0) p->setRange(config_.range);
    planner = p;
  } else {
    planner = std::make_shared<og::BITstar>(si);
  }
  ss.setPlanner(planner);

  std::int64_t evaluations = 0;
  const std::int64_t max_evaluations = config_.max_iterations;
  const ob::PlannerTerminationCondition ptc([&] {
    return ++evaluations > max_evaluations || deadline.expired();
  });
  SearchResult result;
  try {
    ss.setup();
    ss.solve(ptc);
  } catch (const ompl::Exception& e) {
    return run.finish(search::failure(SearchStatus::kNoPath, std::string("OMPL: ") + e.what()));
  }
  {
    ob::PlannerData data(si);
    ss.getPlannerData(data);
    result.generated_nodes = data.numVertices();
    result.expanded_nodes = static_cast<std::size_t>(std::min(evaluations, max_evaluations));
  }
  if (!ss.haveExactSolutionPath()) {
    const bool clock = deadline.expired();
    result.status = SearchStatus::kBudgetExceeded;
    result.message = std::string(config_.planner) + " found no path within " +
                     (clock ? "the time budget" : std::to_string(max_evaluations) + " iterations") +
                     " (a sampling planner cannot prove that none exists)";
    return run.finish(result);
  }
  og::PathGeometric path = ss.getSolutionPath();
  if (config_.simplify) {
    og::PathSimplifier simplifier(si);
    const ob::PlannerTerminationCondition simplify_ptc([&] { return deadline.expired(); });
    simplifier.simplify(path, simplify_ptc);
  }
  PointList polyline;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) polyline.push_back(toVec(path.getState(i)));
  // The exact endpoints: the goal region has a tolerance; the last edge to goal.p is re-checked.
  if (polyline.empty() || (polyline.front() - start.p).norm() > 1e-9) polyline.insert(polyline.begin(), start.p);
  polyline.front() = start.p;
  if ((polyline.back() - goal.p).norm() > 1e-9) polyline.push_back(goal.p);
  polyline = search::shortcutPath(polyline, checker);

  std::string why;
  auto traj = search::parameterizePath(polyline, start, goal, limits_, checker, config_.timing, &why);
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i)
    checker.isSegmentFree(polyline[i], polyline[i + 1], &recorder);
  result.cost = 0.0;
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i) result.cost += (polyline[i + 1] - polyline[i]).norm();
  result.waypoints = polyline;
  if (!traj) {
    result.status = SearchStatus::kNoPath;
    result.message = config_.planner + " found a path, but no feasible trajectory along it: " + why;
    return run.finish(result);
  }
  for (const Vec3& p : traj->samplePositionsByArcLength(checker.spacing())) recorder.recordNear(p);
  result.trajectory = std::move(*traj);
  result.status = SearchStatus::kSuccess;
  return run.finish(result);
}

}  // namespace poiplan::ompl_planners
