// The Searcher contract, run over every bundled searcher loaded with dlopen
// from the build tree: hybrid_astar, astar, jps, and ompl with each planner; or
// over one third-party searcher (contract_support.hpp: POIPLAN_CONTRACT_PLUGIN),
// which gets d_sear = 0.2 m and no time budget of its own when it declares them.
//
// Maps: the header-only reference map (tests/support/reference_map.hpp) and, in
// the poiplan tree, each bundled map plugin (heuristic_map, esdf_map, point_map;
// skipped when not built). Scenes are small and their obstacles sit on voxel centres, so the
// ground truth is brute force over the obstacle points (= the occupied voxel
// centres).
//
// Clearance tolerance. A searcher keeps d_sear at samples spaced at most half a
// voxel apart in travel, as measured by the map, which answers for the voxel
// containing the sample (exact at its centre, within sqrt(3)/2 voxel
// elsewhere; the map contract allows half a voxel). Between samples the
// distance can dip by a quarter voxel. So the ground-truth clearance of every
// dense sample must be at least d_sear - (sqrt(3)/2 + 1/4) voxel.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <future>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "contract_support.hpp"
#include "poiplan/error.hpp"
#include "reference_map.hpp"

namespace poiplan {
namespace {

constexpr double kRes = 0.1;
constexpr double kDMap = 0.5;
constexpr double kDSear = 0.2;
const double kClearanceTol = (0.5 * std::sqrt(3.0) + 0.25) * kRes;
const Box3 kBounds(Vec3(0, 0, 0), Vec3(6, 4, 2));

const PluginRegistry& registry() {
  static const auto r = contract::contractRegistry();
  return *r;
}

/// One searcher configuration under test.
struct SearcherCase {
  std::string label;
  std::string plugin;
  std::map<std::string, ParamValue> params;
};

std::vector<SearcherCase> searcherCases() {
  if (const auto one = contract::pluginUnderTest()) return {{*one, *one, {}}};
  std::vector<SearcherCase> cases{{"hybrid_astar", "hybrid_astar", {}},
                                  {"astar", "astar", {}},
                                  {"jps", "jps", {}}};
  // Anytime planners stop at the iteration limit (deterministic). No searcher gets a
  // wall-clock budget here (makeSearcher): counts end every search, so no verdict depends on
  // the machine's speed.
  for (const char* planner : {"RRTConnect", "RRTstar", "InformedRRTstar", "BITstar"})
    cases.push_back({std::string("ompl_") + planner, "ompl",
                     {{"planner", std::string(planner)},
                      {"max_iterations", std::int64_t{600}},
                      {"range", 1.5}}});
  return cases;
}

void PrintTo(const SearcherCase& c, std::ostream* os) { *os << c.label; }

State rest(const Vec3& p) { return State{p, Vec3::Zero(), Vec3::Zero()}; }

/// A scene: the map under test and the ground-truth obstacle points.
struct Scene {
  PluginPtr<Map> plugin_map;
  std::unique_ptr<test::ReferenceMap> reference;
  PointList obstacles;
  const Map& map() const { return reference ? *reference : *plugin_map; }
};

using ContractParam = std::tuple<SearcherCase, std::string /*map*/>;

/// One failure line per broken rule, not one per sample: counts the samples that break the
/// rule and reports how many, with the first, when it goes out of scope (a start 0.5 m off
/// used to print the same line for each of 360 samples).
class RuleTally {
 public:
  explicit RuleTally(std::string rule) : rule_(std::move(rule)) {}
  RuleTally(const RuleTally&) = delete;
  RuleTally& operator=(const RuleTally&) = delete;
  /// `describe()` names the sample; called only for the first that breaks the rule.
  template <class Describe>
  void check(bool ok, Describe describe) {
    if (!ok && broken_++ == 0) first_ = describe();
  }
  ~RuleTally() {
    if (broken_ > 0)
      ADD_FAILURE() << rule_ << ": broken at " << broken_ << " sample(s); the first: " << first_;
  }

 private:
  std::string rule_;
  std::size_t broken_ = 0;
  std::string first_;
};

std::string str(const Vec3& p) {
  std::ostringstream os;
  os << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

class SearcherContract : public ::testing::TestWithParam<ContractParam> {
 protected:
  const SearcherCase& searcherCase() const { return std::get<0>(GetParam()); }
  const std::string& mapName() const { return std::get<1>(GetParam()); }

  void SetUp() override {
    if (!contract::hasPlugin(registry(), PluginKind::kSearcher, searcherCase().plugin)) {
      if (contract::bundledRun())
        GTEST_SKIP() << "searcher plugin '" << searcherCase().plugin << "' is not built";
      FAIL() << contract::whyMissing(registry(), PluginKind::kSearcher, searcherCase().plugin);
    }
    if (mapName() != "reference") {
      bool map_found = false;
      for (const auto& p : registry().plugins())
        map_found |= p.descriptor.kind == PluginKind::kMap && p.descriptor.name == mapName();
      if (!map_found) GTEST_SKIP() << "map plugin '" << mapName() << "' is not built";
    }
  }

  PluginPtr<Searcher> makeSearcher(std::uint64_t seed = 7,
                                   const std::map<std::string, ParamValue>& extra = {}) const {
    const PluginInfo& info = registry().find(PluginKind::kSearcher, searcherCase().plugin);
    const ParamSchema& schema = info.descriptor.schema;
    ParamSet p = ParamSet::defaults(schema, "searcher '" + searcherCase().plugin + "'");
    contract::setIfDeclared(schema, &p, "d_sear", kDSear);
    contract::setIfDeclared(schema, &p, "time_budget_ms", 0.0);
    for (const auto& [k, v] : searcherCase().params) p.set(k, v);
    for (const auto& [k, v] : extra) p.set(k, v);
    contract::applyOverrides(schema, &p);
    PluginContext ctx;
    ctx.seed = seed;
    return registry().makeSearcher(searcherCase().plugin, p, ctx);
  }

  /// searcher.search(), with whatever it throws reported as a breach of the rule that a
  /// searcher reports failure in its result, naming the plugin and what was thrown (gtest alone
  /// says "Unknown C++ exception" for a thrown int). The result is then a failure (kNoPath, the
  /// message says why), so the test's own checks go on.
  SearchResult search(Searcher& searcher, const Map& map, const State& start, const State& goal,
                      const Deadline& deadline) const {
    std::string what;
    try {
      return searcher.search(map, start, goal, deadline);
    } catch (const std::exception& e) {
      what = std::string("a std::exception: ") + e.what();
    } catch (...) {
      what = "an exception of a type that is not std::exception";
    }
    ADD_FAILURE() << "searcher '" << searcherCase().plugin << "' threw " << what
                  << "; a searcher reports failure through SearchResult's status and message, "
                     "and never throws out of search()";
    SearchResult r;
    r.status = SearchStatus::kNoPath;
    r.message = "threw " + what;
    return r;
  }

  Scene makeScene(const PointList& obstacles, const Box3& bounds = kBounds) const {
    Scene s;
    s.obstacles = obstacles;
    if (mapName() == "reference") {
      s.reference = std::make_unique<test::ReferenceMap>(test::ReferenceMap::Config{kRes, kDMap, 0.0});
      s.reference->reset(bounds);
      s.reference->insertObstacles(obstacles);
    } else {
      const PluginInfo& info = registry().find(PluginKind::kMap, mapName());
      ParamSet p = ParamSet::defaults(info.descriptor.schema, "map '" + mapName() + "'");
      if (info.descriptor.schema.find("resolution")) p.set("resolution", kRes);
      if (info.descriptor.schema.find("d_map")) p.set("d_map", kDMap);
      s.plugin_map = registry().makeMap(mapName(), p, {});
      s.plugin_map->reset(bounds);
      s.plugin_map->insertObstacles(obstacles);
    }
    return s;
  }

  /// Voxel centres of the grid (kRes over kBounds) inside `box`, minus those `keep_out` holds.
  static PointList boxPoints(const Box3& box, const std::function<bool(const Vec3&)>& hole = nullptr) {
    PointList pts;
    auto first = [](double lo) { return (std::ceil(lo / kRes - 0.5 - 1e-9) + 0.5) * kRes; };
    for (double z = first(box.min().z()); z <= box.max().z() + 1e-9; z += kRes)
      for (double y = first(box.min().y()); y <= box.max().y() + 1e-9; y += kRes)
        for (double x = first(box.min().x()); x <= box.max().x() + 1e-9; x += kRes) {
          const Vec3 p(x, y, z);
          if (!hole || !hole(p)) pts.push_back(p);
        }
    return pts;
  }

  static double groundTruthDistance(const Vec3& p, const PointList& obstacles) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& o : obstacles) best = std::min(best, (p - o).squaredNorm());
    return std::sqrt(best);
  }

  static bool isVoxelCentre(const Vec3& p, const Map& map) {
    const Vec3 rel = (p - map.bounds().min()) / map.resolution() - Vec3::Constant(0.5);
    return (rel - rel.array().round().matrix()).norm() < 1e-6;
  }

  /// Everything a successful result must satisfy.
  void checkSuccess(const SearchResult& r, const Scene& scene, const State& start,
                    const State& goal) const {
    ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
    const Vehicle vehicle;
    const auto& traj = r.trajectory;
    ASSERT_FALSE(traj.empty());
    const auto s0 = traj.sample(0.0), s1 = traj.sample(traj.duration());
    EXPECT_LT((s0.p - start.p).norm(), 1e-9);
    EXPECT_LT((s0.v - start.v).norm(), 1e-9);
    EXPECT_LT((s0.a - start.a).norm(), 1e-9);
    EXPECT_LT((s1.p - goal.p).norm(), 1e-6);
    EXPECT_LT((s1.v - goal.v).norm(), 1e-6);
    EXPECT_LT((s1.a - goal.a).norm(), 1e-6);
    double worst_v = 0, worst_a = 0, clearance = std::numeric_limits<double>::infinity();
    {
      RuleTally inside("the trajectory stays inside the map bounds");
      for (const auto& s : traj.sampleEvery(0.01)) {
        worst_v = std::max(worst_v, s.v.norm());
        worst_a = std::max(worst_a, s.a.norm());
        if (!scene.obstacles.empty())
          clearance = std::min(clearance, groundTruthDistance(s.p, scene.obstacles));
        inside.check(kBounds.contains(s.p), [&] { return str(s.p); });
      }
    }
    EXPECT_LE(worst_v, vehicle.max_vel + 1e-6);
    EXPECT_LE(worst_a, vehicle.max_acc + 1e-6);
    EXPECT_GE(clearance, kDSear - kClearanceTol);
    ASSERT_GE(r.waypoints.size(), 2u);
    EXPECT_LT((r.waypoints.front() - start.p).norm(), 1e-9);
    EXPECT_LT((r.waypoints.back() - goal.p).norm(), 1e-9);
    EXPECT_GT(r.generated_nodes + r.expanded_nodes, 0u);
    EXPECT_GE(r.time_ms, 0.0);
    checkPois(r, scene);
  }

  void checkPois(const SearchResult& r, const Scene& scene) const {
    const Map& map = scene.map();
    std::set<std::tuple<long, long, long>> seen;
    {
      RuleTally occupied("a POI is an occupied voxel"), centre("a POI is a voxel centre"),
          unique("POIs are unique");
      for (const auto& p : r.pois) {
        occupied.check(map.occupancy(p) == Occupancy::kOccupied, [&] { return str(p); });
        centre.check(isVoxelCentre(p, map), [&] { return str(p); });
        unique.check(seen.insert({std::lround(p.x() / kRes * 2), std::lround(p.y() / kRes * 2),
                                  std::lround(p.z() / kRes * 2)}).second,
                     [&] { return str(p); });
      }
    }
    auto isPoi = [&](const Vec3& c) {
      for (const auto& p : r.pois)
        if ((p - c).norm() < 1e-6) return true;
      return false;
    };
    // The searched path's own positions inside the band contributed their closest voxel.
    RuleTally waypoint_pois("every waypoint inside the band contributed its closest voxel");
    for (const auto& w : r.waypoints) {
      const DistanceResult d = map.longTermDistance(w);
      if (!d.valid || !(d.distance < map.bandWidth())) continue;  // not inside the band
      if (const auto c = map.closestObstacle(w))
        waypoint_pois.check(isPoi(*c), [&] { return "waypoint " + str(w); });
    }
    // Searchers that record along their final trajectory (hybrid A*: every primitive sample;
    // OMPL: the final path) approximate the distance along it: d_S ~ d_O inside the band.
    const bool along_path = searcherCase().plugin == "hybrid_astar" || searcherCase().plugin == "ompl";
    if (!along_path || scene.obstacles.empty()) return;
    const double slack = (std::sqrt(3.0) + 0.25) * kRes;
    RuleTally near("the POIs give the distance along the trajectory inside the band (d_S ~ d_O)");
    for (const auto& s : r.trajectory.sampleEvery(0.01)) {
      const double d = groundTruthDistance(s.p, scene.obstacles);
      if (d > kDMap - 2 * kRes) continue;
      double d_s = std::numeric_limits<double>::infinity();
      for (const auto& p : r.pois) d_s = std::min(d_s, (p - s.p).norm());
      near.check(d_s <= d + slack, [&] {
        return "at " + str(s.p) + ": nearest POI " + std::to_string(d_s) + " m, true " +
               std::to_string(d) + " m";
      });
    }
    if (searcherCase().plugin == "ompl") {
      // Its POIs come from the final path only: each lies within the band of it.
      for (const auto& p : r.pois) {
        double d = std::numeric_limits<double>::infinity();
        for (const auto& s : r.trajectory.samplePositionsByArcLength(0.5 * kRes)) d = std::min(d, (p - s).norm());
        for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
          const Vec3 a = r.waypoints[i], b = r.waypoints[i + 1];
          const double t = std::clamp((p - a).dot(b - a) / std::max(1e-12, (b - a).squaredNorm()), 0.0, 1.0);
          d = std::min(d, (p - (a + t * (b - a))).norm());
        }
        EXPECT_LE(d, map.bandWidth() + 0.5 * std::sqrt(3.0) * kRes + 0.25 * kRes) << p.transpose();
      }
    }
  }

  /// A closed box shell whose centre is the goal, in a small map so that the grid searchers
  /// exhaust it.
  static Box3 shutBox() { return Box3(Vec3(1.45, 0.95, 0.25), Vec3(2.55, 2.05, 1.35)); }
  Scene goalShutInABox() const {
    PointList shell;
    for (const auto& p : boxPoints(shutBox()))
      if ((p - shutBox().center()).cwiseAbs().maxCoeff() > 0.45) shell.push_back(p);
    return makeScene(shell, Box3(Vec3(0, 0, 0), Vec3(3, 3, 1.6)));
  }

  static PointList wallWithDoor() {
    // A wall across the whole box at x = 3 with a 0.8 m square door around (y, z) = (2, 1).
    return boxPoints(Box3(Vec3(2.95, 0, 0), Vec3(3.05, 4, 2)), [](const Vec3& p) {
      return std::abs(p.y() - 2.0) < 0.4 && std::abs(p.z() - 1.0) < 0.4;
    });
  }
};

TEST_P(SearcherContract, EmptyMapGivesAStraightFeasibleTrajectory) {
  const Scene scene = makeScene({});
  const State start = rest(Vec3(1.0, 2.0, 1.0)), goal = rest(Vec3(5.0, 2.5, 1.2));
  const SearchResult r = search(*makeSearcher(), scene.map(), start, goal, Deadline());
  checkSuccess(r, scene, start, goal);
  const Vec3 u = (goal.p - start.p).normalized();
  RuleTally straight("in an empty map the trajectory keeps to the straight line (1 mm)");
  for (const auto& s : r.trajectory.sampleEvery(0.01)) {
    const Vec3 rel = s.p - start.p;
    straight.check((rel - rel.dot(u) * u).norm() < 1e-3,
                   [&] { return "t = " + std::to_string(s.t) + " s at " + str(s.p); });
  }
  EXPECT_TRUE(r.pois.empty());
}

TEST_P(SearcherContract, SingleWallGoesAround) {
  const Scene scene = makeScene(boxPoints(Box3(Vec3(2.95, 1.0, 0.0), Vec3(3.05, 3.0, 2.0))));
  const State start = rest(Vec3(1.0, 2.0, 1.0)), goal = rest(Vec3(5.0, 2.0, 1.0));
  const SearchResult r = search(*makeSearcher(), scene.map(), start, goal, Deadline());
  checkSuccess(r, scene, start, goal);
  bool crossed = false;
  for (const auto& s : r.trajectory.sampleEvery(0.005))
    if (std::abs(s.p.x() - 3.0) < 0.02) {
      crossed = true;
      EXPECT_GT(std::abs(s.p.y() - 2.0), 1.0 + kDSear - kClearanceTol) << s.p.transpose();
    }
  EXPECT_TRUE(crossed);
  // A path that comes inside the band has POIs (which ones: checkPois). Recording along the
  // path (poi_source: path), one that keeps beyond the band has none, rightly.
  bool near = false;
  for (const auto& s : r.trajectory.sampleEvery(0.01)) {
    const DistanceResult d = scene.map().longTermDistance(s.p);
    near |= d.valid && d.distance < scene.map().bandWidth();
  }
  if (near) EXPECT_FALSE(r.pois.empty());
}

TEST_P(SearcherContract, DoorInAWallGoesThroughIt) {
  const Scene scene = makeScene(wallWithDoor());
  const State start = rest(Vec3(1.0, 1.0, 0.5)), goal = rest(Vec3(5.0, 3.0, 1.5));
  const SearchResult r = search(*makeSearcher(), scene.map(), start, goal, Deadline());
  checkSuccess(r, scene, start, goal);
  for (const auto& s : r.trajectory.sampleEvery(0.005))
    if (std::abs(s.p.x() - 3.0) < 0.02) {
      EXPECT_LT(std::abs(s.p.y() - 2.0), 0.4) << s.p.transpose();
      EXPECT_LT(std::abs(s.p.z() - 1.0), 0.4) << s.p.transpose();
    }
  EXPECT_FALSE(r.pois.empty());
}

TEST_P(SearcherContract, StartsFromAMovingState) {
  const Scene scene = makeScene(boxPoints(Box3(Vec3(2.95, 1.0, 0.0), Vec3(3.05, 3.0, 2.0))));
  const State start{Vec3(1.0, 2.0, 1.0), Vec3(1.2, 0.4, 0.1), Vec3(0.4, -0.3, 0.0)};
  const State goal = rest(Vec3(5.0, 2.0, 1.0));
  checkSuccess(search(*makeSearcher(), scene.map(), start, goal, Deadline()), scene, start, goal);
}

TEST_P(SearcherContract, InfeasibleEndpointsGetTheirStatus) {
  const Scene scene = makeScene(boxPoints(Box3(Vec3(2.55, 1.55, 0.55), Vec3(3.45, 2.45, 1.45))));
  auto searcher = makeSearcher();
  const State free = rest(Vec3(1.0, 1.0, 1.0));
  struct Case {
    State start, goal;
    SearchStatus expected;
    const char* what;
  };
  const Case cases[] = {
      {rest(Vec3(3.0, 2.0, 1.0)), free, SearchStatus::kStartInfeasible, "start inside an obstacle"},
      {free, rest(Vec3(3.0, 2.0, 1.0)), SearchStatus::kGoalInfeasible, "goal inside an obstacle"},
      {rest(Vec3(3.0, 2.0, 1.55)), free, SearchStatus::kStartInfeasible, "start closer than d_sear"},
      {free, rest(Vec3(3.58, 2.0, 1.0)), SearchStatus::kGoalInfeasible, "goal closer than d_sear"},
      {rest(Vec3(-1.0, 2.0, 1.0)), free, SearchStatus::kStartInfeasible, "start out of bounds"},
      {free, rest(Vec3(5.0, 2.0, 2.5)), SearchStatus::kGoalInfeasible, "goal out of bounds"},
      {State{free.p, Vec3(4.0, 0, 0), Vec3::Zero()}, rest(Vec3(5, 3, 1)), SearchStatus::kStartInfeasible,
       "start faster than max_vel"},
  };
  for (const auto& c : cases) {
    const SearchResult r = search(*searcher, scene.map(), c.start, c.goal, Deadline());
    EXPECT_EQ(r.status, c.expected) << c.what << ": " << toString(r.status) << " " << r.message;
    EXPECT_FALSE(r.message.empty()) << c.what;
  }
}

TEST_P(SearcherContract, UnreachableGoalEndsAtTheDeadline) {
  const Box3 outer = shutBox();
  const Scene scene = goalShutInABox();
  const bool grid = searcherCase().plugin == "astar" || searcherCase().plugin == "jps";
  const bool sampling = searcherCase().plugin == "ompl";
  // The grid searchers must prove there is no path (no deadline). The others must stop at the
  // deadline: one that expires after a number of polls, so that the verdict does not depend on
  // the machine's speed. The sampling planners get no iteration limit, so only the deadline
  // can end them.
  constexpr std::int64_t kPolls = 2000;
  std::int64_t polls = 0;
  const Deadline deadline = grid ? Deadline() : Deadline::when([&] { return ++polls > kPolls; });
  std::map<std::string, ParamValue> extra;
  if (sampling) extra["max_iterations"] = std::int64_t{1000000000};
  auto searcher = makeSearcher(7, extra);
  const SearchResult r =
      search(*searcher, scene.map(), rest(Vec3(0.5, 0.5, 0.8)), rest(outer.center()), deadline);
  if (grid) {
    EXPECT_EQ(r.status, SearchStatus::kNoPath) << r.message;  // the grid is exhausted
  } else {
    EXPECT_TRUE(r.status == SearchStatus::kNoPath || r.status == SearchStatus::kBudgetExceeded)
        << toString(r.status) << ": " << r.message;
    // Once expired() says so, the searcher stops: a few more polls at most (its message).
    EXPECT_LE(polls, kPolls + 5);
    if (sampling) {
      EXPECT_GT(polls, kPolls) << "the planner stopped before its deadline";
    }
  }
  EXPECT_FALSE(r.message.empty());
}

// A searcher must poll its deadline while it works (issue 25: one that never polled, and slept,
// passed every check above, because they count polls only when there are some). On a query that
// takes real work (a goal shut in a box), a deadline that never expires counts the polls: there
// must be some. One that expired before the call must end the search with kBudgetExceeded: a
// searcher that polls stops at its first poll, one that never polls completes its search and
// returns something else. Neither verdict reads a clock; the wall-clock guard below only ends a
// searcher that hangs, and names the rule.
TEST_P(SearcherContract, PollsItsDeadlineAndStopsWhenItHasExpired) {
  const Scene scene = goalShutInABox();
  const State start = rest(Vec3(0.5, 0.5, 0.8)), goal = rest(shutBox().center());
  std::int64_t polls = 0;
  const Deadline counting = Deadline::when([&] {
    ++polls;
    return false;
  });
  // The sampling planners' own iteration limit ends this search.
  (void)search(*makeSearcher(7), scene.map(), start, goal, counting);
  EXPECT_GT(polls, 0) << "searcher '" << searcherCase().plugin
                      << "' never polled its deadline (Deadline::expired()) during a search "
                         "that could not reach its goal; poll it in the main loop";
  auto searcher = makeSearcher(7);
  auto pending = std::async(std::launch::async, [&] {
    return search(*searcher, scene.map(), start, goal, Deadline::expiredNow());
  });
  constexpr int kHangGuardSeconds = 120;  // a hang guard only, never a verdict on speed
  if (pending.wait_for(std::chrono::seconds(kHangGuardSeconds)) != std::future_status::ready) {
    ADD_FAILURE() << "searcher '" << searcherCase().plugin << "' did not return within "
                  << kHangGuardSeconds << " s of a deadline that had expired before the call";
    std::abort();  // the searcher still runs on another thread; nothing else can be checked
  }
  const SearchResult r = pending.get();
  EXPECT_EQ(r.status, SearchStatus::kBudgetExceeded)
      << "searcher '" << searcherCase().plugin << "' given an expired deadline returned "
      << toString(r.status) << " (" << r.message
      << "); a searcher must poll Deadline::expired() and return kBudgetExceeded";
}

TEST_P(SearcherContract, SameSeedGivesTheSameResult) {
  const Scene scene = makeScene(wallWithDoor());
  const State start = rest(Vec3(1.0, 1.0, 0.5)), goal = rest(Vec3(5.0, 3.0, 1.5));
  const SearchResult a = search(*makeSearcher(11), scene.map(), start, goal, Deadline());
  const SearchResult b = search(*makeSearcher(11), scene.map(), start, goal, Deadline());
  ASSERT_TRUE(a.ok() && b.ok()) << a.message << " / " << b.message;
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  {
    RuleTally same("the same query gives the same waypoints");
    for (std::size_t i = 0; i < a.waypoints.size(); ++i)
      same.check(a.waypoints[i] == b.waypoints[i], [&] { return "waypoint " + std::to_string(i); });
  }
  EXPECT_EQ(a.trajectory.duration(), b.trajectory.duration());
  const auto sa = a.trajectory.sampleEvery(0.05), sb = b.trajectory.sampleEvery(0.05);
  ASSERT_EQ(sa.size(), sb.size());
  {
    RuleTally same("the same query gives the same trajectory");
    for (std::size_t i = 0; i < sa.size(); ++i)
      same.check(sa[i].p == sb[i].p, [&] { return "sample " + std::to_string(i); });
  }
  EXPECT_EQ(a.pois, b.pois);
  EXPECT_EQ(a.expanded_nodes, b.expanded_nodes);
  EXPECT_EQ(a.cost, b.cost);
}

// Hybrid A* only: its cost is the jerk energy plus rho times the duration, and never below the
// cost of the best unconstrained connection, found here by brute force over durations.
TEST_P(SearcherContract, HybridAStarCostIsBoundedBelowByTheOptimalConnection) {
  if (searcherCase().plugin != "hybrid_astar") GTEST_SKIP() << "hybrid_astar only";
  const PluginInfo& info = registry().find(PluginKind::kSearcher, "hybrid_astar");
  const double rho = std::get<double>(info.descriptor.schema.find("time_weight")->default_value);
  auto energy = [](const PolySegment& s) {  // Gauss-Legendre, exact for |j|^2 of a quintic
    constexpr double kX[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
    constexpr double kW[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    double e = 0;
    for (int i = 0; i < 3; ++i) e += kW[i] * s.sample(0.5 * s.duration * (kX[i] + 1)).j.squaredNorm();
    return 0.5 * s.duration * e;
  };
  const Scene scene = makeScene(boxPoints(Box3(Vec3(2.95, 1.0, 0.0), Vec3(3.05, 3.0, 2.0))));
  auto searcher = makeSearcher();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.5, 2.5), uy(0.5, 3.5), uz(0.5, 1.5), uv(-1, 1);
  int checked = 0;
  for (int k = 0; k < 8; ++k) {
    const State start{Vec3(ux(rng), uy(rng), uz(rng)), Vec3(uv(rng), uv(rng), 0), Vec3::Zero()};
    const State goal = rest(Vec3(ux(rng) + 3.0, uy(rng), uz(rng)));
    const SearchResult r = search(*searcher, scene.map(), start, goal, Deadline());
    if (!r.ok()) continue;
    ++checked;
    double traj_cost = rho * r.trajectory.duration();
    for (const auto& s : r.trajectory.segments()) traj_cost += energy(s);
    EXPECT_NEAR(r.cost, traj_cost, 1e-6 * traj_cost);
    double best = std::numeric_limits<double>::infinity();
    for (double T = 0.1; T < 60; T *= 1.01)
      best = std::min(best, energy(PolySegment::minimumJerk(start, goal, T)) + rho * T);
    EXPECT_GE(r.cost, best * (1 - 1e-6)) << "query " << k;
  }
  EXPECT_GE(checked, 6);
}

std::vector<ContractParam> contractParams() {
  std::vector<ContractParam> out;
  for (const auto& c : searcherCases())
    for (const char* map : {"reference", "heuristic_map", "esdf_map", "point_map"})
      if (contract::bundledRun() || std::string(map) == "reference") out.emplace_back(c, map);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Bundled, SearcherContract, ::testing::ValuesIn(contractParams()),
                         [](const ::testing::TestParamInfo<ContractParam>& p) {
                           return std::get<0>(p.param).label + "_" + std::get<1>(p.param);
                         });

}  // namespace
}  // namespace poiplan
