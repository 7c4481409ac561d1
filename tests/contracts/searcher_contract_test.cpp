// The Searcher contract, run over every bundled searcher loaded with dlopen
// from the build tree: hybrid_astar, astar, jps, and ompl with each planner; or
// over one third-party searcher (contract_support.hpp: POIPLAN_CONTRACT_PLUGIN),
// which gets d_sear = 0.2 m and no time budget of its own when it declares them.
//
// The suite names no plugin: what it expects of one follows from what the plugin declares (a
// searcher that declares `poi_source` = path records its POIs along its trajectory). Checks of
// one plugin's own rules live in that plugin's tests (plugins/*/tests). Every failure is one
// line that names the searcher and the rule it broke (contract::breach); whatever a searcher
// throws is named with its type, and a call that does not return within the hang guard
// (contract::hangGuard, 20 s) is a failure, not a hang.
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

#include <cmath>
#include <cstdlib>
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
  std::vector<SearcherCase> cases{
      {"hybrid_astar", "hybrid_astar", {}}, {"astar", "astar", {}}, {"jps", "jps", {}}};
  // Anytime planners stop at the iteration limit (deterministic). No searcher gets a
  // wall-clock budget here (makeSearcher): counts end every search, so no verdict depends on
  // the machine's speed.
  for (const char* planner : {"RRTConnect", "RRTstar", "InformedRRTstar", "BITstar"})
    cases.push_back({std::string("ompl_") + planner,
                     "ompl",
                     {{"planner", std::string(planner)},
                      {"max_iterations", std::int64_t{600}},
                      {"range", 1.5}}});
  return cases;
}

void PrintTo(const SearcherCase& c, std::ostream* os) {
  *os << c.label;
}

State rest(const Vec3& p) {
  return State{p, Vec3::Zero(), Vec3::Zero()};
}

/// A scene: the map under test and the ground-truth obstacle points.
struct Scene {
  PluginPtr<Map> plugin_map;
  std::unique_ptr<test::ReferenceMap> reference;
  PointList obstacles;
  const MapQueries& map() const { return reference ? *reference : *plugin_map; }
};

using ContractParam = std::tuple<SearcherCase, std::string /*map*/>;

using contract::RuleTally;

/// A position to the millimetre.
std::string str(const Vec3& p) {
  return "(" + contract::rounded(p.x()) + ", " + contract::rounded(p.y()) + ", " +
         contract::rounded(p.z()) + ")";
}

class SearcherContract : public ::testing::TestWithParam<ContractParam> {
 protected:
  const SearcherCase& searcherCase() const { return std::get<0>(GetParam()); }
  const std::string& mapName() const { return std::get<1>(GetParam()); }
  /// "searcher 'NAME'", for failure lines.
  std::string who() const { return "searcher '" + searcherCase().plugin + "'"; }
  /// "it returned STATUS (message)", for failure lines.
  static std::string returned(const SearchResult& r) {
    return std::string("it returned ") + toString(r.status) +
           (r.message.empty() ? std::string() : " (" + r.message + ")");
  }
  /// A failure line: this searcher broke `rule`, and how.
  std::string broke(const std::string& rule, const std::string& how = "") const {
    return contract::breach(who(), rule, how);
  }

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

  /// The searcher's parameters: its defaults, the suite's scene settings where it declares
  /// them, the case's and POIPLAN_CONTRACT_PARAMS.
  ParamSet params() const {
    const PluginInfo& info = registry().find(PluginKind::kSearcher, searcherCase().plugin);
    const ParamSchema& schema = info.descriptor.schema;
    ParamSet p = ParamSet::defaults(schema, "searcher '" + searcherCase().plugin + "'");
    contract::setIfDeclared(schema, &p, "d_sear", kDSear);
    contract::setIfDeclared(schema, &p, "time_budget_ms", 0.0);
    for (const auto& [k, v] : searcherCase().params) p.set(k, v);
    contract::applyOverrides(schema, &p);
    return p;
  }

  PluginPtr<Searcher> makeSearcher(std::uint64_t seed = 7) const {
    PluginContext ctx;
    ctx.seed = seed;
    return registry().makeSearcher(searcherCase().plugin, params(), ctx);
  }

  /// Whether the searcher declares that it records its POIs along its trajectory
  /// (`poi_source` = path): then the POIs give the distance along it (checkPois).
  bool recordsAlongItsPath() const {
    const PluginInfo& info = registry().find(PluginKind::kSearcher, searcherCase().plugin);
    const ParamSpec* spec = info.descriptor.schema.find("poi_source");
    return spec && spec->type == poiplan::ParamType::kString &&
           params().getString("poi_source") == "path";
  }

  /// searcher.search() under the suite's guard (contract::withinGuard): what it throws is one
  /// failure line naming the searcher, the rule and the thrown type, and ends the test; a call
  /// that does not return within the hang guard fails the check with the rule named.
  SearchResult search(Searcher& searcher, const MapQueries& map, const State& start, const State& goal,
                      const Deadline& deadline) const {
    return contract::withinGuard(who(), "search()",
                                 [&] { return searcher.search(map, start, goal, deadline); });
  }

  Scene makeScene(const PointList& obstacles, const Box3& bounds = kBounds) const {
    Scene s;
    s.obstacles = obstacles;
    if (mapName() == "reference") {
      s.reference =
          std::make_unique<test::ReferenceMap>(test::ReferenceMap::Config{kRes, kDMap, 0.0});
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
  static PointList boxPoints(const Box3& box,
                             const std::function<bool(const Vec3&)>& hole = nullptr) {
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

  static bool isVoxelCentre(const Vec3& p, const MapQueries& map) {
    const Vec3 rel = (p - map.bounds().min()) / map.resolution() - Vec3::Constant(0.5);
    return (rel - rel.array().round().matrix()).norm() < 1e-6;
  }

  /// Everything a successful result must satisfy.
  void checkSuccess(const SearchResult& r, const Scene& scene, const State& start,
                    const State& goal) const {
    ASSERT_TRUE(r.ok()) << broke("a free query with a path is solved",
                                 std::string(toString(r.status)) + ": " + r.message);
    const Vehicle vehicle;
    const auto& traj = r.trajectory;
    ASSERT_FALSE(traj.empty()) << broke("a successful search returns a trajectory", "it is empty");
    const auto s0 = traj.sample(0.0), s1 = traj.sample(traj.duration());
    const auto off = [](const Vec3& got, const Vec3& want) {
      return str(got) + ", " + contract::rounded((got - want).norm(), 6) + " from " + str(want);
    };
    const char* kStarts = "the trajectory starts at the start state (1e-9)";
    const char* kEnds = "the trajectory ends at the goal state (1e-6)";
    EXPECT_LT((s0.p - start.p).norm(), 1e-9) << broke(kStarts, "position " + off(s0.p, start.p));
    EXPECT_LT((s0.v - start.v).norm(), 1e-9) << broke(kStarts, "velocity " + off(s0.v, start.v));
    EXPECT_LT((s0.a - start.a).norm(), 1e-9)
        << broke(kStarts, "acceleration " + off(s0.a, start.a));
    EXPECT_LT((s1.p - goal.p).norm(), 1e-6) << broke(kEnds, "position " + off(s1.p, goal.p));
    EXPECT_LT((s1.v - goal.v).norm(), 1e-6) << broke(kEnds, "velocity " + off(s1.v, goal.v));
    EXPECT_LT((s1.a - goal.a).norm(), 1e-6) << broke(kEnds, "acceleration " + off(s1.a, goal.a));
    double worst_v = 0, worst_a = 0, clearance = std::numeric_limits<double>::infinity();
    {
      RuleTally inside(broke("the trajectory stays inside the map bounds"));
      for (const auto& s : traj.sampleEvery(0.01)) {
        worst_v = std::max(worst_v, s.v.norm());
        worst_a = std::max(worst_a, s.a.norm());
        if (!scene.obstacles.empty())
          clearance = std::min(clearance, groundTruthDistance(s.p, scene.obstacles));
        inside.check(kBounds.contains(s.p), [&] { return str(s.p); });
      }
    }
    EXPECT_LE(worst_v, vehicle.max_vel + 1e-6)
        << broke("the trajectory keeps vehicle.max_vel",
                 "speed " + contract::rounded(worst_v) + " m/s, max_vel " +
                     contract::rounded(vehicle.max_vel) + " m/s");
    EXPECT_LE(worst_a, vehicle.max_acc + 1e-6)
        << broke("the trajectory keeps vehicle.max_acc",
                 "acceleration " + contract::rounded(worst_a) + " m/s^2, max_acc " +
                     contract::rounded(vehicle.max_acc) + " m/s^2");
    EXPECT_GE(clearance, kDSear - kClearanceTol)
        << broke("the trajectory keeps d_sear from the obstacles",
                 "true clearance " + contract::rounded(clearance) + " m, d_sear " +
                     contract::rounded(kDSear) + " m less " + contract::rounded(kClearanceTol) +
                     " m of sampling tolerance");
    const char* kWaypoints = "the waypoints run from the start to the goal";
    ASSERT_GE(r.waypoints.size(), 2u)
        << broke(kWaypoints, std::to_string(r.waypoints.size()) + " waypoint(s)");
    EXPECT_LT((r.waypoints.front() - start.p).norm(), 1e-9)
        << broke(kWaypoints, "the first is " + off(r.waypoints.front(), start.p));
    EXPECT_LT((r.waypoints.back() - goal.p).norm(), 1e-9)
        << broke(kWaypoints, "the last is " + off(r.waypoints.back(), goal.p));
    EXPECT_GT(r.generated_nodes + r.expanded_nodes, 0u)
        << broke("a search counts its nodes", "generated_nodes and expanded_nodes are 0");
    EXPECT_GE(r.time_ms, 0.0) << broke("time_ms is not negative",
                                       contract::rounded(r.time_ms) + " ms");
    checkPois(r, scene);
  }

  void checkPois(const SearchResult& r, const Scene& scene) const {
    const MapQueries& map = scene.map();
    std::set<std::tuple<long, long, long>> seen;
    {
      RuleTally occupied(broke("a POI is an occupied voxel")),
          centre(broke("a POI is a voxel centre")), unique(broke("POIs are unique"));
      for (const auto& p : r.pois) {
        occupied.check(map.occupancy(p) == Occupancy::kOccupied, [&] { return str(p); });
        centre.check(isVoxelCentre(p, map), [&] { return str(p); });
        unique.check(seen.insert({std::lround(p.x() / kRes * 2), std::lround(p.y() / kRes * 2),
                                  std::lround(p.z() / kRes * 2)})
                         .second,
                     [&] { return str(p); });
      }
    }
    auto isPoi = [&](const Vec3& c) {
      for (const auto& p : r.pois)
        if ((p - c).norm() < 1e-6) return true;
      return false;
    };
    // The searched path's own positions inside the band contributed their closest voxel.
    RuleTally waypoint_pois(broke(
        "every waypoint inside the band adds its closest obstacle (closestObstacle) to the POIs"));
    for (const auto& w : r.waypoints) {
      const DistanceResult d = map.longTermDistance(w);
      if (!d.valid || !(d.distance < map.bandWidth())) continue;  // not inside the band
      if (const auto c = map.closestObstacle(w))
        waypoint_pois.check(isPoi(*c), [&] { return "waypoint " + str(w); });
    }
    // A searcher that declares it records along its trajectory (poi_source = path) approximates
    // the distance along it: d_S ~ d_O inside the band, and its POIs lie near the path.
    if (!recordsAlongItsPath() || scene.obstacles.empty()) return;
    const double slack = (std::sqrt(3.0) + 0.25) * kRes;
    RuleTally near(broke(
        "with poi_source = path, the POIs give the distance along the trajectory inside the band "
        "(d_S ~ d_O)"));
    for (const auto& s : r.trajectory.sampleEvery(0.01)) {
      const double d = groundTruthDistance(s.p, scene.obstacles);
      if (d > kDMap - 2 * kRes) continue;
      double d_s = std::numeric_limits<double>::infinity();
      for (const auto& p : r.pois) d_s = std::min(d_s, (p - s.p).norm());
      near.check(d_s <= d + slack, [&] {
        return "at " + str(s.p) + ": nearest POI " + contract::rounded(d_s) + " m, true " +
               contract::rounded(d) + " m";
      });
    }
    // Its POIs come from the path: each lies within the band of the trajectory or of the
    // polyline through its waypoints.
    const double reach = map.bandWidth() + 0.5 * std::sqrt(3.0) * kRes + 0.25 * kRes;
    RuleTally from_path(
        broke("with poi_source = path, every POI lies within the band of the path"));
    for (const auto& p : r.pois) {
      double d = std::numeric_limits<double>::infinity();
      for (const auto& s : r.trajectory.samplePositionsByArcLength(0.5 * kRes))
        d = std::min(d, (p - s).norm());
      for (std::size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
        const Vec3 a = r.waypoints[i], b = r.waypoints[i + 1];
        const double t =
            std::clamp((p - a).dot(b - a) / std::max(1e-12, (b - a).squaredNorm()), 0.0, 1.0);
        d = std::min(d, (p - (a + t * (b - a))).norm());
      }
      from_path.check(d <= reach, [&] {
        return "POI " + str(p) + " is " + contract::rounded(d) + " m from the path (allowed " +
               contract::rounded(reach) + " m)";
      });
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
  contract::guarded(who(), [&] {
    const Scene scene = makeScene({});
    const State start = rest(Vec3(1.0, 2.0, 1.0)), goal = rest(Vec3(5.0, 2.5, 1.2));
    const SearchResult r = search(*makeSearcher(), scene.map(), start, goal, Deadline());
    checkSuccess(r, scene, start, goal);
    const Vec3 u = (goal.p - start.p).normalized();
    {
      RuleTally straight(broke("in an empty map the trajectory keeps to the straight line (1 mm)"));
      for (const auto& s : r.trajectory.sampleEvery(0.01)) {
        const Vec3 rel = s.p - start.p;
        straight.check((rel - rel.dot(u) * u).norm() < 1e-3,
                       [&] { return "t = " + contract::rounded(s.t, 2) + " s at " + str(s.p); });
      }
    }
    EXPECT_TRUE(r.pois.empty()) << broke("an empty map gives no POIs",
                                         std::to_string(r.pois.size()) + " POI(s)");
  });
}

TEST_P(SearcherContract, SingleWallGoesAround) {
  contract::guarded(who(), [&] {
    const Scene scene = makeScene(boxPoints(Box3(Vec3(2.95, 1.0, 0.0), Vec3(3.05, 3.0, 2.0))));
    const State start = rest(Vec3(1.0, 2.0, 1.0)), goal = rest(Vec3(5.0, 2.0, 1.0));
    const SearchResult r = search(*makeSearcher(), scene.map(), start, goal, Deadline());
    checkSuccess(r, scene, start, goal);
    bool crossed = false;
    {
      RuleTally around(broke("a path around a wall passes its ends at d_sear"));
      for (const auto& s : r.trajectory.sampleEvery(0.005))
        if (std::abs(s.p.x() - 3.0) < 0.02) {
          crossed = true;
          around.check(std::abs(s.p.y() - 2.0) > 1.0 + kDSear - kClearanceTol,
                       [&] { return "it crosses at " + str(s.p); });
        }
    }
    EXPECT_TRUE(crossed) << broke("a path to a goal behind a wall passes the wall's plane");
    // A path that comes inside the band has POIs (which ones: checkPois). Recording along the
    // path (poi_source: path), one that keeps beyond the band has none, rightly.
    bool near = false;
    for (const auto& s : r.trajectory.sampleEvery(0.01)) {
      const DistanceResult d = scene.map().longTermDistance(s.p);
      near |= d.valid && d.distance < scene.map().bandWidth();
    }
    if (near) {
      EXPECT_FALSE(r.pois.empty()) << broke("a path that comes inside the band has POIs");
    }
  });
}

TEST_P(SearcherContract, DoorInAWallGoesThroughIt) {
  contract::guarded(who(), [&] {
    const Scene scene = makeScene(wallWithDoor());
    const State start = rest(Vec3(1.0, 1.0, 0.5)), goal = rest(Vec3(5.0, 3.0, 1.5));
    const SearchResult r = search(*makeSearcher(), scene.map(), start, goal, Deadline());
    checkSuccess(r, scene, start, goal);
    {
      RuleTally door(broke("the only way through a wall is its door"));
      for (const auto& s : r.trajectory.sampleEvery(0.005))
        if (std::abs(s.p.x() - 3.0) < 0.02)
          door.check(std::abs(s.p.y() - 2.0) < 0.4 && std::abs(s.p.z() - 1.0) < 0.4,
                     [&] { return "it crosses at " + str(s.p); });
    }
    EXPECT_FALSE(r.pois.empty()) << broke("a path through a door inside the band has POIs");
  });
}

TEST_P(SearcherContract, StartsFromAMovingState) {
  contract::guarded(who(), [&] {
    const Scene scene = makeScene(boxPoints(Box3(Vec3(2.95, 1.0, 0.0), Vec3(3.05, 3.0, 2.0))));
    const State start{Vec3(1.0, 2.0, 1.0), Vec3(1.2, 0.4, 0.1), Vec3(0.4, -0.3, 0.0)};
    const State goal = rest(Vec3(5.0, 2.0, 1.0));
    checkSuccess(search(*makeSearcher(), scene.map(), start, goal, Deadline()), scene, start, goal);
  });
}

TEST_P(SearcherContract, InfeasibleEndpointsGetTheirStatus) {
  contract::guarded(who(), [&] {
    const Scene scene = makeScene(boxPoints(Box3(Vec3(2.55, 1.55, 0.55), Vec3(3.45, 2.45, 1.45))));
    auto searcher = makeSearcher();
    const State free = rest(Vec3(1.0, 1.0, 1.0));
    struct Case {
      State start, goal;
      SearchStatus expected;
      const char* what;
    };
    const Case cases[] = {
        {rest(Vec3(3.0, 2.0, 1.0)), free, SearchStatus::kStartInfeasible,
         "start inside an obstacle"},
        {free, rest(Vec3(3.0, 2.0, 1.0)), SearchStatus::kGoalInfeasible, "goal inside an obstacle"},
        {rest(Vec3(3.0, 2.0, 1.55)), free, SearchStatus::kStartInfeasible,
         "start closer than d_sear"},
        {free, rest(Vec3(3.58, 2.0, 1.0)), SearchStatus::kGoalInfeasible,
         "goal closer than d_sear"},
        {rest(Vec3(-1.0, 2.0, 1.0)), free, SearchStatus::kStartInfeasible, "start out of bounds"},
        {free, rest(Vec3(5.0, 2.0, 2.5)), SearchStatus::kGoalInfeasible, "goal out of bounds"},
        {State{free.p, Vec3(4.0, 0, 0), Vec3::Zero()}, rest(Vec3(5, 3, 1)),
         SearchStatus::kStartInfeasible, "start faster than max_vel"},
    };
    for (const auto& c : cases) {
      const SearchResult r = search(*searcher, scene.map(), c.start, c.goal, Deadline());
      EXPECT_EQ(r.status, c.expected)
          << broke(std::string("a ") + c.what + " is " + toString(c.expected), returned(r));
      EXPECT_FALSE(r.message.empty()) << broke("a failure carries a message", c.what);
    }
  });
}

TEST_P(SearcherContract, UnreachableGoalEndsAtTheDeadline) {
  contract::guarded(who(), [&] {
    const Box3 outer = shutBox();
    const Scene scene = goalShutInABox();
    // A searcher either proves there is no path (kNoPath) or stops at the deadline
    // (kBudgetExceeded): one that expires after a number of polls, so that the verdict does not
    // depend on the machine's speed. Whether a plugin must prove it (a complete grid search) is
    // its own tests' business.
    constexpr std::int64_t kPolls = 2000;
    std::int64_t polls = 0;
    const Deadline deadline = Deadline::when([&] { return ++polls > kPolls; });
    auto searcher = makeSearcher(7);
    const SearchResult r =
        search(*searcher, scene.map(), rest(Vec3(0.5, 0.5, 0.8)), rest(outer.center()), deadline);
    EXPECT_TRUE(r.status == SearchStatus::kNoPath || r.status == SearchStatus::kBudgetExceeded)
        << broke("an unreachable goal ends in kNoPath or, at the deadline, kBudgetExceeded",
                 returned(r));
    // Once expired() says so, the searcher stops: a few more polls at most.
    EXPECT_LE(polls, kPolls + 5) << broke(
        "a searcher stops at the first poll that finds its deadline expired",
        "it polled " + std::to_string(polls - kPolls - 1) +
            " more times after the deadline expired (allowed 4)");
    EXPECT_FALSE(r.message.empty()) << broke("a failure carries a message");
  });
}

// A searcher must poll its deadline while it works (issue 25: one that never polled, and slept,
// passed every check above, because they count polls only when there are some). On a query that
// takes real work (a goal shut in a box), a deadline that never expires counts the polls: there
// must be some. One that expired before the call (Deadline::expiredNow(), which needs no poll
// count and no clock) must end the search with kBudgetExceeded and no result claimed as a
// success: a searcher that polls stops at its first poll, one that never polls completes its
// search and returns something else. Neither verdict reads a clock; the hang guard of every
// call (contract::withinGuard, 20 s) ends a searcher that never returns, naming the rule.
TEST_P(SearcherContract, PollsItsDeadlineAndStopsWhenItHasExpired) {
  contract::guarded(who(), [&] {
    const Scene scene = goalShutInABox();
    const State start = rest(Vec3(0.5, 0.5, 0.8)), goal = rest(shutBox().center());
    std::int64_t polls = 0;
    const Deadline counting = Deadline::when([&] {
      ++polls;
      return false;
    });
    // A search that cannot succeed; the searcher's own limits (nodes, iterations) end it.
    (void)search(*makeSearcher(7), scene.map(), start, goal, counting);
    EXPECT_GT(polls, 0) << broke("a searcher polls its deadline while it works",
                                 "it never called Deadline::expired() during a search that could "
                                 "not reach its goal; poll it in the main loop");
    const SearchResult r =
        search(*makeSearcher(7), scene.map(), start, goal, Deadline::expiredNow());
    EXPECT_EQ(r.status, SearchStatus::kBudgetExceeded)
        << broke("a deadline that has expired ends the search with kBudgetExceeded",
                 "given Deadline::expiredNow() " + returned(r) +
                     "; poll Deadline::expired() and return kBudgetExceeded");
  });
}

TEST_P(SearcherContract, SameSeedGivesTheSameResult) {
  contract::guarded(who(), [&] {
    const Scene scene = makeScene(wallWithDoor());
    const State start = rest(Vec3(1.0, 1.0, 0.5)), goal = rest(Vec3(5.0, 3.0, 1.5));
    const SearchResult a = search(*makeSearcher(11), scene.map(), start, goal, Deadline());
    const SearchResult b = search(*makeSearcher(11), scene.map(), start, goal, Deadline());
    const char* kSame = "the same seed and query give the same result";
    ASSERT_TRUE(a.ok() && b.ok()) << broke("a free query through a door is solved",
                                           a.message + " / " + b.message);
    ASSERT_EQ(a.waypoints.size(), b.waypoints.size()) << broke(kSame, "the waypoint counts differ");
    {
      RuleTally same(broke(kSame, "the waypoints differ"));
      for (std::size_t i = 0; i < a.waypoints.size(); ++i)
        same.check(a.waypoints[i] == b.waypoints[i],
                   [&] { return "waypoint " + std::to_string(i); });
    }
    EXPECT_EQ(a.trajectory.duration(), b.trajectory.duration())
        << broke(kSame, "the durations differ");
    const auto sa = a.trajectory.sampleEvery(0.05), sb = b.trajectory.sampleEvery(0.05);
    ASSERT_EQ(sa.size(), sb.size()) << broke(kSame, "the trajectories differ");
    {
      RuleTally same(broke(kSame, "the trajectories differ"));
      for (std::size_t i = 0; i < sa.size(); ++i)
        same.check(sa[i].p == sb[i].p, [&] { return "sample " + std::to_string(i); });
    }
    EXPECT_EQ(a.pois, b.pois) << broke(kSame, "the POIs differ");
    EXPECT_EQ(a.expanded_nodes, b.expanded_nodes)
        << broke(kSame, "the expanded node counts differ");
    EXPECT_EQ(a.cost, b.cost) << broke(kSame, "the costs differ");
  });
}

std::vector<ContractParam> contractParams() {
  std::vector<ContractParam> out;
  for (const auto& c : searcherCases())
    for (const char* map : {"reference", "heuristic_map", "esdf_map", "point_map"})
      if (contract::bundledRun() || std::string(map) == "reference") out.emplace_back(c, map);
  return out;
}

// No prefix: a check is SearcherContract.<check>/<searcher>, and in the poiplan tree
// SearcherContract.<check>/<searcher>_<map> (each bundled map as well as the reference map).
INSTANTIATE_TEST_SUITE_P(, SearcherContract, ::testing::ValuesIn(contractParams()),
                         [](const ::testing::TestParamInfo<ContractParam>& param_info) {
                           const std::string& label = std::get<0>(param_info.param).label;
                           if (!contract::bundledRun()) return contract::testName(label);
                           return contract::testName(label + "_" + std::get<1>(param_info.param));
                         });

}  // namespace
}  // namespace poiplan
