// The Map contract, run over every bundled map plugin loaded with dlopen from
// the build tree (heuristic_map, esdf_map, point_map), or over one third-party map
// (contract_support.hpp: POIPLAN_CONTRACT_PLUGIN). The scenes use 0.1 m voxels over
// [0, 3.2] x [0, 2.4] x [0, 1.6] m: the suite sets `resolution` (and `d_map` = 0.5 m) when
// the plugin declares them. Expectations that hold for the bundled maps' shared occupancy
// model only (its parameter checks, the number of misses that clear a voxel) run for them.
//
// The bundled maps run the suite twice: as they are, and as rolling maps ("<name>+rolling")
// whose window is the suite's box but sits on a larger box's lattice, moved by one brick,
// so that every index wraps around its ring (voxel_grid.hpp) and never moves again.
// RollingWindow, at the end, moves windows and compares them with maps built afresh.
//
// References are brute force over the occupied voxel centres (the paper's d_O,
// Eq. 4). "Inside the band" means d_O(p) <= bandWidth() - resolution, where the
// heuristic and ESDF maps promise distances within half a voxel outside occupied
// voxels (inside one, d_O <= sqrt(3)/2 voxel and an interpolating field may read 0
// there); the point map promises exact distances everywhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "contract_support.hpp"
#include "poiplan/error.hpp"

namespace poiplan {
namespace {

constexpr double kRes = 0.1;
const Box3 kBounds(Vec3(0, 0, 0), Vec3(3.2, 2.4, 1.6));

const PluginRegistry& registry() {
  static const auto r = contract::contractRegistry();
  return *r;
}

struct Truth {
  PointList centres;
  /// Distance to the nearest occupied centre, and that centre.
  double nearest(const Vec3& p, Vec3* at = nullptr) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& c : centres) {
      const double d = (p - c).squaredNorm();
      if (d < best) {
        best = d;
        if (at) *at = c;
      }
    }
    return std::sqrt(best);
  }
};

Vec3 centreOf(const Vec3i& c) {
  return (c.cast<double>() + Vec3::Constant(0.5)) * kRes;
}

/// Random small boxes and single voxels, as voxel coordinates.
std::set<std::tuple<int, int, int>> randomVoxels(std::mt19937& rng, int boxes, int singles) {
  const Vec3i n(32, 24, 16);
  std::uniform_int_distribution<int> ux(0, n.x() - 1), uy(0, n.y() - 1), uz(0, n.z() - 1),
      ext(0, 3);
  std::set<std::tuple<int, int, int>> s;
  for (int b = 0; b < boxes; ++b) {
    const Vec3i lo(ux(rng), uy(rng), uz(rng)), e(ext(rng), ext(rng), ext(rng));
    for (int z = lo.z(); z <= std::min(lo.z() + e.z(), n.z() - 1); ++z)
      for (int y = lo.y(); y <= std::min(lo.y() + e.y(), n.y() - 1); ++y)
        for (int x = lo.x(); x <= std::min(lo.x() + e.x(), n.x() - 1); ++x) s.insert({x, y, z});
  }
  for (int k = 0; k < singles; ++k) s.insert({ux(rng), uy(rng), uz(rng)});
  return s;
}

PointList centresOf(const std::set<std::tuple<int, int, int>>& voxels) {
  PointList pts;
  for (const auto& [x, y, z] : voxels) pts.push_back(centreOf(Vec3i(x, y, z)));
  return pts;
}

constexpr const char* kRollingSuffix = "+rolling";

/// Offers `pois` to the map's POI memory, when it keeps one (Map::pois()).
void remember(Map& map, const PointList& pois) {
  if (PoiMemory* memory = map.pois()) memory->addPois(pois);
}

using contract::RuleTally;
/// A number to the millimetre (or `decimals`), a position to the millimetre, for messages.
std::string num(double v, int decimals = 3) {
  return contract::rounded(v, decimals);
}
std::string str(const Vec3& p) {
  return "(" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + ")";
}

class MapContract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (contract::hasPlugin(registry(), PluginKind::kMap, plugin())) return;
    if (contract::bundledRun()) GTEST_SKIP() << "map plugin '" << plugin() << "' is not built";
    FAIL() << contract::whyMissing(registry(), PluginKind::kMap, plugin());
  }
  /// "map 'NAME'", for failure lines.
  std::string who() const { return "map '" + plugin() + "'"; }
  /// A failure line: this map broke `rule`.
  std::string breach(const std::string& rule) const { return contract::breach(who(), rule); }
  /// The plugin's name (the parameter without its variant).
  std::string plugin() const { return GetParam().substr(0, GetParam().find('+')); }
  /// The rolling variant: a window of kBounds on the lattice of a box one brick longer in x.
  bool rollingVariant() const { return GetParam().find(kRollingSuffix) != std::string::npos; }
  ParamSet params() const {
    const PluginInfo& info = registry().find(PluginKind::kMap, plugin());
    const ParamSchema& schema = info.descriptor.schema;
    ParamSet p = ParamSet::defaults(schema, "map '" + plugin() + "'");
    contract::setIfDeclared(schema, &p, "resolution", kRes);
    contract::setIfDeclared(schema, &p, "d_map", 0.5);
    if (rollingVariant()) {
      p.set("rolling", true);
      p.set("window_xy", 3.2);           // 32 voxels: x rolls, y (24 voxels) keeps the box
      p.set("window_recentre", 1000.0);  // and it never moves during the suite
    }
    contract::applyOverrides(schema, &p);
    return p;
  }
  PluginPtr<Map> make(const ParamSet& p) const { return registry().makeMap(plugin(), p, {}); }
  PluginPtr<Map> make() const { return makeReset(params()); }
  /// A map with parameters `p`, reset as make() resets it.
  PluginPtr<Map> makeReset(const ParamSet& p) const {
    auto m = make(p);
    // The rolling window starts centred on the larger box: offset by one brick, on kBounds.
    m->reset(rollingVariant() ? Box3(kBounds.min() - Vec3(0.8, 0, 0), kBounds.max()) : kBounds);
    if (!m->bounds().isApprox(kBounds))
      throw std::runtime_error("the rolling window is not the suite's box");
    // Every scene of the suite is laid out on this grid.
    if (std::abs(m->resolution() - kRes) > 1e-12)
      throw std::runtime_error("the map's resolution is " + contract::rounded(m->resolution(), 6) +
                               " m; the suite's scenes need 0.1 m (POIPLAN_CONTRACT_PARAMS)");
    return m;
  }
  bool exactEverywhere() const { return std::isinf(make()->bandWidth()); }
  /// Where the map promises its accuracy.
  bool inBand(const MapQueries& m, double d_true) const {
    return d_true <= m.bandWidth() - m.resolution();
  }
  double tolerance() const { return exactEverywhere() ? 1e-9 : 0.5 * kRes; }
};

TEST_P(MapContract, DistanceMatchesBruteForce) {
  contract::guarded(who(), [&] {
    std::mt19937 rng(21);
    const auto m = make();
    Truth truth{centresOf(randomVoxels(rng, 10, 30))};
    m->insertObstacles(truth.centres);
    EXPECT_EQ(m->stats().occupied_voxels, truth.centres.size());
    // Half a voxel in from the faces: there the ESDF's interpolation cell is complete.
    std::uniform_real_distribution<double> ux(0.05, 3.15), uy(0.05, 2.35), uz(0.05, 1.55);
    int checked = 0;
    double worst = 0.0;
    const double tol = tolerance(),
                 tol_inside = exactEverywhere() ? 1e-9 : 0.5 * std::sqrt(3.0) * kRes;
    RuleTally valid(breach("a distance inside the band is valid")),
        inside(breach("a distance inside an occupied voxel matches brute force (sqrt(3)/2 voxel)")),
        outside(breach("a distance inside the band matches brute force (half a voxel; exact for a "
                       "map exact everywhere)"));
    for (int q = 0; q < 4000; ++q) {
      const Vec3 p(ux(rng), uy(rng), uz(rng));
      const double d = truth.nearest(p);
      if (!inBand(*m, d)) continue;
      const DistanceResult r = m->distance(p);
      valid.check(r.valid, [&] { return "at " + str(p) + ", true distance " + num(d) + " m"; });
      if (!r.valid) continue;
      const auto differs = [&] {
        return "at " + str(p) + ": " + num(r.distance) + " m, true " + num(d) + " m";
      };
      if (m->occupancy(p) == Occupancy::kOccupied) {
        inside.check(std::abs(r.distance - d) <= tol_inside, differs);
        continue;
      }
      worst = std::max(worst, std::abs(r.distance - d));
      outside.check(std::abs(r.distance - d) <= tol, differs);
      ++checked;
    }
    EXPECT_GT(checked, 1000);
    RecordProperty("worst_distance_error_m", num(worst, 6));
  });
}

TEST_P(MapContract, GradientPointsAwayFromTheNearestObstacle) {
  contract::guarded(who(), [&] {
    std::mt19937 rng(22);
    const auto m = make();
    Truth truth{centresOf(randomVoxels(rng, 8, 20))};
    m->insertObstacles(truth.centres);
    std::uniform_real_distribution<double> ux(0.05, 3.15), uy(0.05, 2.35), uz(0.05, 1.55);
    int checked = 0;
    double sum_cos = 0.0, min_cos = 1.0;
    for (int q = 0; q < 4000; ++q) {
      const Vec3 p(ux(rng), uy(rng), uz(rng));
      Vec3 o = Vec3::Zero();
      const double d = truth.nearest(p, &o);
      if (d < 1.5 * kRes || !inBand(*m, d)) continue;
      // Near the medial axis the direction is not defined at the scale of a voxel: skip
      // points with an obstacle almost as near in a direction more than 30 degrees off.
      const Vec3 g = (p - o) / d;
      const bool ambiguous =
          std::any_of(truth.centres.begin(), truth.centres.end(), [&](const Vec3& c) {
            return (p - c).norm() <= d + kRes && (p - c).normalized().dot(g) < std::cos(M_PI / 6);
          });
      if (ambiguous) continue;
      const DistanceResult r = m->distance(p);
      ASSERT_TRUE(r.valid);
      ASSERT_GT(r.gradient.norm(), 0.0) << p.transpose();
      const double c = r.gradient.normalized().dot(g);
      sum_cos += c;
      min_cos = std::min(min_cos, c);
      ++checked;
    }
    ASSERT_GT(checked, 500);
    EXPECT_GT(sum_cos / checked, 0.97);
    EXPECT_GT(min_cos, 0.5);  // never toward the obstacle (e_g < 0.5 everywhere)
  });
}

TEST_P(MapContract, DistanceIsLipschitz) {
  contract::guarded(who(), [&] {
    std::mt19937 rng(23);
    const auto m = make();
    Truth truth{centresOf(randomVoxels(rng, 10, 30))};
    m->insertObstacles(truth.centres);
    std::uniform_real_distribution<double> ux(0.0, 3.2), uy(0.0, 2.4), uz(0.0, 1.6),
        step(-0.2, 0.2);
    const double tol = exactEverywhere() ? 1e-9 : kRes;
    int checked = 0;
    RuleTally lipschitz(breach("the distance is 1-Lipschitz (a voxel of slack; none when exact)"));
    for (int q = 0; q < 4000; ++q) {
      const Vec3 p(ux(rng), uy(rng), uz(rng)), dq(step(rng), step(rng), step(rng));
      const DistanceResult a = m->distance(p), b = m->distance(p + dq);
      if (!a.valid || !b.valid) continue;
      lipschitz.check(std::abs(a.distance - b.distance) <= dq.norm() + tol, [&] {
        return num(a.distance) + " m at " + str(p) + ", " + num(b.distance) + " m at " +
               str(Vec3(p + dq)) + ", " + num(dq.norm()) + " m apart";
      });
      ++checked;
    }
    EXPECT_GT(checked, 1000);
  });
}

TEST_P(MapContract, ClosestObstacleIsWhereTheDistanceIsMeasured) {
  contract::guarded(who(), [&] {
    std::mt19937 rng(24);
    const auto m = make();
    Truth truth{centresOf(randomVoxels(rng, 10, 30))};
    m->insertObstacles(truth.centres);
    std::uniform_real_distribution<double> ux(0.05, 3.15), uy(0.05, 2.35), uz(0.05, 1.55);
    const bool exact_everywhere = exactEverywhere();
    int known = 0;
    RuleTally known_in_band(breach("inside the band the closest obstacle is known")),
        occupied(breach("the closest obstacle is an occupied voxel")),
        centre(breach("the closest obstacle is a voxel centre")),
        nearest(breach("the closest obstacle is the nearest within half a voxel")),
        valid(breach("where the closest obstacle is known, the distance is valid")),
        measured(breach("the distance is measured to the closest obstacle (half a voxel for an "
                        "interpolated field, else exact)"));
    for (int q = 0; q < 2000; ++q) {
      const Vec3 p(ux(rng), uy(rng), uz(rng));
      const auto c = m->closestObstacle(p);
      const auto at = [&] { return "at " + str(p) + (c ? ": " + str(*c) : std::string()); };
      if (!c) {
        known_in_band.check(!inBand(*m, truth.nearest(p)), at);
        continue;
      }
      ++known;
      occupied.check(m->occupancy(*c) == Occupancy::kOccupied, at);
      centre.check((m->voxelCenter(*c) - *c).norm() <= 1e-9, at);
      nearest.check((p - *c).norm() <= truth.nearest(p) + 0.5 * kRes, at);
      const DistanceResult r = m->distance(p);
      valid.check(r.valid, at);
      if (!r.valid) continue;
      // An interpolated field (the map says so: DistanceSource::kField, with a finite band)
      // agrees within half a voxel, and only where it promises its accuracy; an exact distance
      // (long- or short-term, or a map exact everywhere) agrees everywhere.
      const bool interpolated = r.source == DistanceSource::kField && !exact_everywhere;
      const double tol = interpolated ? 0.5 * kRes : 1e-9;
      if (!interpolated ||
          (inBand(*m, truth.nearest(p)) && m->occupancy(p) != Occupancy::kOccupied)) {
        measured.check(std::abs(r.distance - (p - *c).norm()) <= tol, [&] {
          return at() + " is " + num((p - *c).norm()) + " m away, the distance " + num(r.distance) +
                 " m";
        });
      }
    }
    EXPECT_GT(known, 500);
  });
}

TEST_P(MapContract, ClosestObstacleWithinMatchesBruteForceAtAnyDistance) {
  contract::guarded(who(), [&] {
    std::mt19937 rng(26);
    const auto m = make();
    Truth truth{centresOf(randomVoxels(rng, 4, 12))};
    m->insertObstacles(truth.centres);
    // Queries inside and around the map, radii from 0 to beyond the band.
    std::uniform_real_distribution<double> ux(-0.5, 3.7), uy(-0.5, 2.9), uz(-0.5, 2.1),
        ur(0.0, 2.5);
    const auto check = [&](const std::string& phase) {
      int found = 0, beyond_band = 0;
      RuleTally none(breach("closestObstacleWithin(p, r) finds nothing when none is within r (" +
                            phase + ")")),
          some(
              breach("closestObstacleWithin(p, r) finds one when one is within r (" + phase + ")")),
          occupied(breach("closestObstacleWithin answers an occupied voxel (" + phase + ")")),
          exact(
              breach("closestObstacleWithin answers the nearest, by brute force (" + phase + ")"));
      for (int q = 0; q < 1500; ++q) {
        const Vec3 p(ux(rng), uy(rng), uz(rng));
        const double r = ur(rng);
        const double d = truth.nearest(p);
        const auto c = m->closestObstacleWithin(p, r);
        const auto at = [&] {
          return "at " + str(p) + ", r " + num(r) + " m, the nearest " + num(d) + " m" +
                 (c ? ", answered " + str(*c) + " at " + num((p - *c).norm()) + " m" : "");
        };
        if (d > r + 1e-9) {
          none.check(!c, at);
          continue;
        }
        if (d < r - 1e-9) some.check(c.has_value(), at);
        if (!c) continue;
        ++found;
        if (d > m->bandWidth()) ++beyond_band;
        occupied.check(m->occupancy(*c) == Occupancy::kOccupied, at);
        exact.check(std::abs((p - *c).norm() - d) <= 1e-9, at);
      }
      EXPECT_GT(found, 300) << phase;
      if (!exactEverywhere()) {
        EXPECT_GT(beyond_band, 100) << phase << ": the band alone would do";
      }
    };
    check("known scene");
    // Clear part of the scene by raycasting through it: the index follows the frames.
    const Vec3 sensor(1.65, 1.25, 0.85);
    SensorFrame f;
    f.T_W_S.translation() = sensor;
    f.max_range = 10.0;
    for (std::size_t i = 0; i < truth.centres.size(); i += 2)
      f.points_W.push_back(sensor + (truth.centres[i] - sensor).normalized() * 12.0);
    for (int k = 0; k < 5; ++k) m->insertFrame(f);
    PointList left;
    for (int z = 0; z < 16; ++z)
      for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 32; ++x)
          if (m->occupancy(centreOf(Vec3i(x, y, z))) == Occupancy::kOccupied)
            left.push_back(centreOf(Vec3i(x, y, z)));
    ASSERT_LT(left.size(), truth.centres.size());
    ASSERT_FALSE(left.empty());
    truth.centres = left;
    check("after frames");
  });
}

TEST_P(MapContract, IncrementalFramesEqualARebuild) {
  contract::guarded(who(), [&] {
    std::mt19937 rng(25);
    const auto m = make();
    const Vec3 sensor(1.65, 1.25, 0.85);
    std::set<std::tuple<int, int, int>> previous;
    for (int epoch = 0; epoch < 5; ++epoch) {
      // A new scene each epoch, clear of the sensor; part of the last one stays.
      std::set<std::tuple<int, int, int>> scene;
      for (const auto& v : previous)
        if (rng() % 2 == 0) scene.insert(v);
      for (const auto& v : randomVoxels(rng, 6, 10))
        if ((centreOf(Vec3i(std::get<0>(v), std::get<1>(v), std::get<2>(v))) - sensor).norm() > 0.4)
          scene.insert(v);
      SensorFrame f;
      f.T_W_S.translation() = sensor;
      f.max_range = 10.0;
      f.points_W = centresOf(scene);
      for (const Vec3& gone : centresOf(previous)) {
        // A ray through each removed voxel, ending beyond range: free space only.
        if (!scene.count({int(gone.x() / kRes), int(gone.y() / kRes), int(gone.z() / kRes)}))
          f.points_W.push_back(sensor + (gone - sensor).normalized() * 12.0);
      }
      for (int k = 0; k < 5; ++k) m->insertFrame(f);
      for (const Vec3& c : centresOf(scene)) ASSERT_EQ(m->occupancy(c), Occupancy::kOccupied);
      previous = scene;

      // Rebuild from scratch with the voxels the incremental map holds occupied.
      PointList occupied;
      for (int z = 0; z < 16; ++z)
        for (int y = 0; y < 24; ++y)
          for (int x = 0; x < 32; ++x)
            if (m->occupancy(centreOf(Vec3i(x, y, z))) == Occupancy::kOccupied)
              occupied.push_back(centreOf(Vec3i(x, y, z)));
      EXPECT_EQ(occupied.size(), scene.size()) << "epoch " << epoch;
      const auto fresh = make();
      fresh->insertObstacles(occupied);
      const Truth truth{occupied};
      int compared = 0;
      for (int z = 0; z < 16; ++z)
        for (int y = 0; y < 24; ++y)
          for (int x = 0; x < 32; ++x) {
            const Vec3 c = centreOf(Vec3i(x, y, z));
            const DistanceResult a = m->distance(c), b = fresh->distance(c);
            ASSERT_EQ(a.valid, b.valid) << "epoch " << epoch << " at " << c.transpose();
            if (!a.valid) continue;
            ASSERT_NEAR(a.distance, b.distance, 1e-9)
                << "epoch " << epoch << " at " << c.transpose();
            const double d = truth.nearest(c);
            if (inBand(*m, d) || exactEverywhere()) {
              ASSERT_NEAR(a.distance, d, 1e-6) << "epoch " << epoch << " at " << c.transpose();
            }
            ++compared;
          }
      EXPECT_GT(compared, 500);
    }
  });
}

TEST_P(MapContract, RaycastingClearsFreeSpaceAndMarksHits) {
  contract::guarded(who(), [&] {
    const auto m = make();
    const Vec3 sensor(0.37, 0.41, 0.33);
    const PointList hits = {Vec3(2.93, 0.52, 0.41), Vec3(1.21, 2.13, 1.37), Vec3(2.47, 1.86, 0.22),
                            Vec3(0.52, 1.95, 1.41)};
    SensorFrame f;
    f.T_W_S.translation() = sensor;
    f.points_W = hits;
    m->insertFrame(f);
    m->insertFrame(f);
    std::set<Vec3, bool (*)(const Vec3&, const Vec3&)> hit_voxels([](const Vec3& a, const Vec3& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    for (const Vec3& h : hits) {
      EXPECT_EQ(m->occupancy(h), Occupancy::kOccupied) << h.transpose();
      hit_voxels.insert(m->voxelCenter(h));
      const DistanceResult r = m->distance(h);
      ASSERT_TRUE(r.valid);
      EXPECT_LE(r.distance, 0.5 * std::sqrt(3.0) * kRes + 1e-9);
    }
    for (const Vec3& h : hits)
      for (double t = 0.0; t <= 1.0; t += 0.002) {
        const Vec3 p = sensor + t * (h - sensor);
        if (!hit_voxels.count(m->voxelCenter(p))) {
          EXPECT_EQ(m->occupancy(p), Occupancy::kFree) << p.transpose();
        }
      }
    EXPECT_EQ(m->occupancy(Vec3(3.1, 2.3, 1.5)), Occupancy::kUnknown);
    EXPECT_EQ(m->stats().occupied_voxels, hits.size());
  });
}

TEST_P(MapContract, ADenseFanOfRaysClearsAWallThatHasGone) {
  contract::guarded(who(), [&] {
    // Nearly parallel rays that share most voxels (the case a ray-sharing shortcut gets wrong).
    const auto m = make();
    PointList wall;
    for (int y = 8; y < 16; ++y)  // inside the fan, which spans y 0.67..1.81, z 0.50..1.17 there
      for (int z = 6; z < 11; ++z) wall.push_back(centreOf(Vec3i(20, y, z)));
    m->insertObstacles(wall);
    SensorFrame f;
    f.T_W_S.translation() = Vec3(0.55, 1.25, 0.85);
    for (double y = 0.25; y < 2.2; y += 0.01)
      for (double z = 0.25; z < 1.4; z += 0.01) f.points_W.emplace_back(3.15, y, z);
    for (int k = 0; k < 4; ++k) m->insertFrame(f);
    for (const Vec3& w : wall) EXPECT_EQ(m->occupancy(w), Occupancy::kFree) << w.transpose();
  });
}

TEST_P(MapContract, StatsSplitTheUpdateAndCountTheChangedVoxels) {
  contract::guarded(who(), [&] {
    // A map may leave the split at 0 (MapStats); the bundled maps fill it in.
    if (!contract::bundledRun()) GTEST_SKIP() << "the split is optional for a third party's map";
    const auto m = make();
    PointList pts;
    for (int i = 0; i < 12; ++i) pts.push_back(centreOf(Vec3i(5 + i, 7, 4)));
    pts.push_back(pts.front());  // the same voxel twice changes it once
    m->insertObstacles(pts);
    MapStats s = m->stats();
    EXPECT_EQ(s.last_changed_voxels, 12u);
    EXPECT_GE(s.last_occupancy_ms, 0.0);
    EXPECT_GE(s.last_distance_ms, 0.0);
    EXPECT_LE(s.last_occupancy_ms + s.last_distance_ms, s.last_update_ms + 1e-6);
    m->insertObstacles(pts);  // nothing new
    EXPECT_EQ(m->stats().last_changed_voxels, 0u);
  });
}

TEST_P(MapContract, RepeatedMissesClearAnObstacle) {
  contract::guarded(who(), [&] {
    const auto m = make();
    const Vec3 obstacle(1.55, 1.25, 0.75);
    m->insertObstacles({obstacle});
    ASSERT_EQ(m->occupancy(obstacle), Occupancy::kOccupied);
    ASSERT_TRUE(m->isInflatedOccupied(obstacle));
    ASSERT_NEAR(m->distance(obstacle).distance, 0.0, 1e-9);
    SensorFrame f;
    f.T_W_S.translation() = Vec3(0.35, 1.25, 0.75);
    f.max_range = 2.0;
    f.points_W = {
        Vec3(3.15, 1.25, 0.75)};  // beyond range: a ray of free space through the obstacle
    int misses = 0;
    while (m->occupancy(obstacle) == Occupancy::kOccupied && misses < 20) {
      m->insertFrame(f);
      ++misses;
    }
    EXPECT_EQ(m->occupancy(obstacle), Occupancy::kFree);
    if (contract::bundledRun()) {
      EXPECT_EQ(misses, 4);  // from the upper clamp 0.97 down through 0.8 with p_miss 0.35
    }
    EXPECT_FALSE(m->isInflatedOccupied(obstacle));
    EXPECT_FALSE(m->closestObstacle(obstacle));
    const DistanceResult r = m->distance(obstacle);
    EXPECT_TRUE(!r.valid || r.distance >= m->bandWidth() - 1e-6);
    EXPECT_EQ(m->stats().occupied_voxels, 0u);
  });
}

TEST_P(MapContract, InflationCoversOneVoxelByDefault) {
  contract::guarded(who(), [&] {
    const auto m = make();
    const Vec3 c(1.55, 1.25, 0.75);
    m->insertObstacles({c});
    EXPECT_TRUE(m->isInflatedOccupied(c));
    for (int a = 0; a < 3; ++a) {
      EXPECT_TRUE(m->isInflatedOccupied(c + kRes * Vec3::Unit(a)));
      EXPECT_TRUE(m->isInflatedOccupied(c - kRes * Vec3::Unit(a)));
      EXPECT_FALSE(m->isInflatedOccupied(c + 2 * kRes * Vec3::Unit(a)));
    }
    EXPECT_FALSE(m->isInflatedOccupied(c + kRes * Vec3(1, 1, 0)));  // sqrt(2) voxels
    EXPECT_EQ(m->occupancy(c + kRes * Vec3::UnitX()), Occupancy::kUnknown);
  });
}

// MapQueries::inflatedOccupancyBlock against isInflatedOccupied at each point of the block:
// random blocks inside, across and beyond the bounds, from voxel centres and from points off
// them, on a scene of obstacles partly cleared by frames, with the default inflation and a
// larger one.
TEST_P(MapContract, InflatedOccupancyBlockEqualsThePointCalls) {
  contract::guarded(who(), [&] {
    std::mt19937 rng(29);
    const ParamSchema& schema = registry().find(PluginKind::kMap, plugin()).descriptor.schema;
    for (const double inflation : {0.0, 0.22}) {
      ParamSet p = params();
      if (inflation > 0.0) contract::setIfDeclared(schema, &p, "inflation", inflation);
      const auto m = makeReset(p);
      const std::string setting =
          inflation > 0.0 ? "inflation " + num(inflation, 2) + " m" : "default inflation";
      const PointList obstacles = centresOf(randomVoxels(rng, 40, 80));
      m->insertObstacles(obstacles);
      const Vec3 sensor(1.65, 1.25, 0.85);
      SensorFrame f;
      f.T_W_S.translation() = sensor;
      f.max_range = 10.0;
      for (std::size_t i = 0; i < obstacles.size(); i += 3)
        f.points_W.push_back(sensor + (obstacles[i] - sensor).normalized() * 12.0);
      for (int k = 0; k < 5; ++k) m->insertFrame(f);

      const double r = m->resolution();
      std::uniform_int_distribution<int> vx(-8, 39), vy(-8, 31), vz(-8, 23), extent(1, 14),
          kind(0, 5);
      std::uniform_real_distribution<double> off(-0.5, 0.5);
      RuleTally same(breach("inflatedOccupancyBlock answers isInflatedOccupied at each point of "
                            "the block (" + setting + ")"));
      RuleTally bytes(breach("inflatedOccupancyBlock writes size.prod() bytes of 0 or 1 (" +
                             setting + ")"));
      std::size_t occupied = 0, free_inside = 0, outside = 0;
      constexpr std::uint8_t kUntouched = 0xa5;
      constexpr std::size_t kGuard = 16;
      for (int b = 0; b < 400; ++b) {
        const Vec3i size(extent(rng), extent(rng), extent(rng));
        // The centre of voxel v (inside the box or up to 8 voxels beyond it), or a point off
        // a centre by up to half a voxel per axis (1 block in 3), or on a voxel face.
        const Vec3i v(vx(rng), vy(rng), vz(rng));
        Vec3 first = (v.cast<double>() + Vec3::Constant(0.5)) * r;
        const int k = kind(rng);
        if (k < 2) first += r * Vec3(off(rng), off(rng), off(rng));
        if (k == 2) first = v.cast<double>() * r;
        const std::size_t n = static_cast<std::size_t>(size.prod());
        std::vector<std::uint8_t> out(n + kGuard, kUntouched);
        m->inflatedOccupancyBlock(first, size, out.data());
        const auto block = [&] { return "the block of " + std::to_string(size.x()) + " x " +
                                        std::to_string(size.y()) + " x " +
                                        std::to_string(size.z()) + " from " + str(first); };
        std::size_t q = 0;
        for (int z = 0; z < size.z(); ++z)
          for (int y = 0; y < size.y(); ++y)
            for (int x = 0; x < size.x(); ++x, ++q) {
              const Vec3 pt = first + r * Vec3(x, y, z);
              const bool want = m->isInflatedOccupied(pt);
              bytes.check(out[q] <= 1, [&] {
                return block() + ": byte " + std::to_string(q) + " is " + std::to_string(out[q]);
              });
              same.check((out[q] != 0) == want, [&] {
                return block() + ", point (" + std::to_string(x) + ", " + std::to_string(y) +
                       ", " + std::to_string(z) + ") at " + str(pt) + ": the block says " +
                       (out[q] ? "occupied" : "free") + ", isInflatedOccupied " +
                       (want ? "occupied" : "free");
              });
              if (!kBounds.contains(pt)) ++outside;
              else if (want) ++occupied;
              else ++free_inside;
            }
        for (std::size_t g = n; g < out.size(); ++g)
          bytes.check(out[g] == kUntouched, [&] {
            return block() + ": wrote beyond its " + std::to_string(n) + " bytes";
          });
      }
      // The blocks saw both answers inside and points outside.
      EXPECT_GT(occupied, 500u) << setting;
      EXPECT_GT(free_inside, 500u) << setting;
      EXPECT_GT(outside, 1000u) << setting;
      // A block of no points writes nothing; one from a point that is not finite answers as
      // isInflatedOccupied there.
      std::vector<std::uint8_t> out(8, kUntouched);
      m->inflatedOccupancyBlock(Vec3(1, 1, 1), Vec3i(0, 3, 3), out.data());
      bytes.check(out[0] == kUntouched, [&] { return std::string("a block of 0 x 3 x 3 wrote"); });
      const Vec3 nan_first(std::nan(""), 1, 1);
      m->inflatedOccupancyBlock(nan_first, Vec3i(2, 2, 2), out.data());
      for (int q = 0; q < 8; ++q)
        same.check((out[q] != 0) == m->isInflatedOccupied(
                                        nan_first + r * Vec3(q % 2, (q / 2) % 2, q / 4)),
                   [&] { return "the block from (nan, 1, 1), point " + std::to_string(q); });
    }
  });
}

TEST_P(MapContract, OutOfBoundsQueriesAnswerUnknownAndNeverCrash) {
  contract::guarded(who(), [&] {
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const PointList outside = {Vec3(-0.01, 1, 1), Vec3(3.2, 1, 1), Vec3(1, 1, 1.6),
                               Vec3(1e12, 0, 0),  Vec3(nan, 1, 1), Vec3(1, inf, 1)};
    const auto check = [&](const MapQueries& m) {
      for (const Vec3& p : outside) {
        EXPECT_EQ(m.occupancy(p), Occupancy::kOutOfBounds) << p.transpose();
        EXPECT_FALSE(m.distance(p).valid);
        EXPECT_EQ(m.distance(p).source, DistanceSource::kNone);
        EXPECT_FALSE(m.longTermDistance(p).valid);
        EXPECT_FALSE(m.closestObstacle(p));
        EXPECT_FALSE(m.isInflatedOccupied(p));
      }
    };
    const auto unset = make(params());  // never reset: nothing is in bounds
    EXPECT_EQ(unset->occupancy(Vec3(1, 1, 1)), Occupancy::kOutOfBounds);
    unset->insertObstacles({Vec3(1, 1, 1)});
    SensorFrame f;
    f.points_W = {Vec3(1, 1, 1)};
    unset->insertFrame(f);
    remember(*unset, {Vec3(1, 1, 1)});
    check(*unset);

    const auto m = make();
    m->insertObstacles({Vec3(0.05, 0.05, 0.05), Vec3(-1, 0, 0), Vec3(nan, 0, 0)});
    f.T_W_S.translation() = Vec3(-2, -2, -2);  // sensor outside the map
    f.points_W = {Vec3(5, 5, 5), Vec3(1, 1, 1), Vec3(nan, 0, 0)};
    m->insertFrame(f);
    remember(*m, outside);
    check(*m);
    EXPECT_EQ(m->stats().voxels, 32u * 24u * 16u);
    EXPECT_TRUE(m->bounds().isApprox(kBounds));
    // Just inside the faces everything answers.
    EXPECT_NE(m->occupancy(Vec3(3.1999, 2.3999, 1.5999)), Occupancy::kOutOfBounds);
    EXPECT_TRUE(m->distance(Vec3(0.0, 0.0, 0.0)).valid);
  });
}

TEST_P(MapContract, BadParametersAreRefusedWithAClearMessage) {
  contract::guarded(who(), [&] {
    const auto refused = [&](const std::string& key, double value, const std::string& expect) {
      ParamSet p = params();
      p.set(key, value);
      try {
        make(p);
        ADD_FAILURE() << key << " = " << value << " was accepted";
      } catch (const ConfigError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find(plugin()), std::string::npos) << m;
        EXPECT_NE(m.find(expect), std::string::npos) << m;
      }
    };
    // The bundled maps' occupancy model checks its parameters against each other.
    if (contract::bundledRun()) {
      refused("p_hit", 0.4, "p_hit = 0.4");
      refused("p_occupied", 0.98, "p_occupied = 0.98");
      refused("clamp_max", 0.75, "clamp_max = 0.75");
      if (registry().find(PluginKind::kMap, plugin()).descriptor.schema.find("blend_width"))
        refused("blend_width", 0.7, "blend_width = 0.7 m exceeds d_map = 0.5 m");
    }

    const auto m = make(params());
    try {
      m->reset(Box3(Vec3(0, 0, 0), Vec3(1, 1, 0)));
      ADD_FAILURE() << "an empty box was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
    }
    if (rollingVariant()) {
      // A rolling map holds its window only, whatever the box.
      m->reset(Box3(Vec3(0, 0, 0), Vec3(2000, 2000, 100)));
      EXPECT_EQ(m->stats().voxels, 32u * 32u * 1000u);
      return;
    }
    try {
      m->reset(Box3(Vec3(0, 0, 0), Vec3(2000, 2000, 100)));
      ADD_FAILURE() << "a grid of 4e10 voxels was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("voxels"), std::string::npos) << e.what();
    }
  });
}

std::vector<std::string> mapsToTest() {
  std::vector<std::string> maps =
      contract::pluginsToTest({"heuristic_map", "esdf_map", "point_map"});
  if (contract::bundledRun()) {
    const std::size_t n = maps.size();
    for (std::size_t i = 0; i < n; ++i) maps.push_back(maps[i] + kRollingSuffix);
  }
  return maps;
}

// No prefix: a check is MapContract.<check>/<map>.
INSTANTIATE_TEST_SUITE_P(, MapContract, ::testing::ValuesIn(mapsToTest()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string name = param_info.param;
                           const std::size_t plus = name.find('+');
                           if (plus != std::string::npos) name.replace(plus, 1, "_");
                           return name;
                         });

// A rolling window that moves (recentre on each frame's sensor) against a map built afresh
// over the window's box at each stop: the same occupancy where the window remembers, and
// the same distances, closest obstacles, inflation and POI distances everywhere in it.
// A reference map over the whole world gets the same calls; window voxels that never left
// the window must match it exactly. Bundled maps only (the rolling parameters are theirs).
class RollingWindow : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!contract::hasPlugin(registry(), PluginKind::kMap, GetParam()))
      GTEST_SKIP() << "map plugin '" << GetParam() << "' is not built";
  }
  ParamSet params(bool rolling) const {
    const ParamSchema& schema = registry().find(PluginKind::kMap, GetParam()).descriptor.schema;
    ParamSet p = ParamSet::defaults(schema, "map '" + GetParam() + "'");
    p.set("resolution", kRes);
    if (schema.find("d_map")) p.set("d_map", 0.5);
    p.set("rolling", rolling);
    p.set("window_xy", 3.2);
    p.set("window_recentre", 0.8);
    return p;
  }
  PluginPtr<Map> make(bool rolling) const {
    return registry().makeMap(GetParam(), params(rolling), {});
  }
};

TEST_P(RollingWindow, MovedWindowsMatchMapsBuiltAfreshAtTheirPosition) {
  contract::guarded("map '" + GetParam() + "'", [&] {
    const Box3 world(Vec3(0, 0, 0), Vec3(9.6, 8.0, 1.6));  // 96 x 80 x 16 voxels
    const Vec3i n_world(96, 80, 16);
    std::mt19937 rng(31);
    PointList obstacles;
    {
      std::uniform_int_distribution<int> ux(0, 95), uy(0, 79), uz(0, 15), ext(0, 3);
      std::set<std::tuple<int, int, int>> s;
      for (int b = 0; b < 160; ++b) {
        const Vec3i lo(ux(rng), uy(rng), uz(rng)), e(ext(rng), ext(rng), ext(rng));
        for (int z = lo.z(); z <= std::min(lo.z() + e.z(), 15); ++z)
          for (int y = lo.y(); y <= std::min(lo.y() + e.y(), 79); ++y)
            for (int x = lo.x(); x <= std::min(lo.x() + e.x(), 95); ++x) s.insert({x, y, z});
      }
      for (int k = 0; k < 400; ++k) s.insert({ux(rng), uy(rng), uz(rng)});
      obstacles = centresOf(s);
    }
    const auto rolling = make(true);
    const auto whole = make(false);
    rolling->reset(world);
    whole->reset(world);
    ASSERT_EQ(rolling->stats().voxels, 32u * 32u * 16u);
    const auto flat = [&](const Vec3i& c) {
      return std::size_t(c.x()) +
             std::size_t(n_world.x()) * (std::size_t(c.y()) + std::size_t(n_world.y()) * c.z());
    };
    // Voxels that were in the window and left it: the window forgot what it saw of them.
    std::vector<char> inside(std::size_t(n_world.prod()), 0), left(inside.size(), 0),
        entered(inside.size(), 0);
    const auto track = [&](const Box3& b) {
      for (int z = 0; z < n_world.z(); ++z)
        for (int y = 0; y < n_world.y(); ++y)
          for (int x = 0; x < n_world.x(); ++x) {
            const std::size_t i = flat(Vec3i(x, y, z));
            const bool now = b.contains(centreOf(Vec3i(x, y, z)));
            if (inside[i] && !now) left[i] = 1;
            entered[i] = now && !inside[i];
            inside[i] = now;
          }
    };
    PointList pois;
    // Small steps, a diagonal, a jump of more than a window, and back over old ground.
    const std::vector<Vec3> stops = {{1.6, 1.6, 0.8}, {2.5, 1.6, 0.8}, {3.4, 2.5, 0.8},
                                     {4.4, 3.6, 0.8}, {8.0, 6.4, 0.8}, {7.0, 6.0, 0.8},
                                     {4.0, 4.0, 0.8}, {1.0, 7.0, 0.8}, {2.2, 2.2, 0.8}};
    // A map built afresh over the window from what the window holds occupied, compared
    // right after the move (what stayed, and what the entering voxels see of it) and after
    // the inserts.
    const auto compare = [&](const std::string& where, bool just_moved) {
      const Box3 b = rolling->bounds();
      const auto fresh = make(false);
      fresh->reset(b);
      PointList occupied;
      int remembered = 0;
      for (int z = 0; z < n_world.z(); ++z)
        for (int y = 0; y < n_world.y(); ++y)
          for (int x = 0; x < n_world.x(); ++x) {
            const Vec3 c = centreOf(Vec3i(x, y, z));
            if (!b.contains(c)) continue;
            const Occupancy o = rolling->occupancy(c);
            if (o == Occupancy::kOccupied) occupied.push_back(c);
            const std::size_t i = flat(Vec3i(x, y, z));
            if (left[i]) continue;
            if (entered[i] && just_moved) {
              // Just entered: nothing known yet (the whole map has had the obstacles for long).
              ASSERT_EQ(o, Occupancy::kUnknown) << where << " at " << c.transpose();
              continue;
            }
            ++remembered;
            ASSERT_EQ(o, whole->occupancy(c)) << where << " at " << c.transpose();
          }
      if (!just_moved) {
        EXPECT_GT(remembered, 1000) << where;
      }
      fresh->insertObstacles(occupied);
      remember(*fresh, pois);
      EXPECT_EQ(rolling->stats().pois, fresh->stats().pois) << where;
      EXPECT_EQ(rolling->stats().occupied_voxels, occupied.size()) << where;
      std::uniform_real_distribution<double> pr(0.0, 2.0);
      for (int z = 0; z < n_world.z(); ++z)
        for (int y = 0; y < n_world.y(); ++y)
          for (int x = 0; x < n_world.x(); ++x) {
            const Vec3 c = centreOf(Vec3i(x, y, z));
            if (!b.contains(c)) continue;
            // The centre and a point off it, so that interpolating fields are compared too.
            for (const Vec3& p : {c, Vec3(c + Vec3(0.031, -0.027, 0.043))}) {
              const auto c0 = rolling->closestObstacle(p), c1 = fresh->closestObstacle(p);
              ASSERT_EQ(bool(c0), bool(c1)) << where << " at " << p.transpose();
              if (c0) {
                ASSERT_NEAR((*c0 - p).norm(), (*c1 - p).norm(), 1e-9) << where;
              }
              const DistanceResult d0 = rolling->distance(p), d1 = fresh->distance(p);
              ASSERT_EQ(d0.valid, d1.valid) << where << " at " << p.transpose();
              ASSERT_EQ(d0.source, d1.source) << where << " at " << p.transpose();
              if (d0.valid) {
                ASSERT_NEAR(d0.distance, d1.distance, 1e-9) << where << " at " << p.transpose();
                // Two obstacles equally far: the gradient may point from either; on an
                // obstacle's centre it is zero or a unit vector by a rounding of its centre.
                const bool tie = c0 && c1 && (*c0 - *c1).norm() > 1e-9;
                if (!tie && d0.distance > 1e-6) {
                  ASSERT_LE((d0.gradient - d1.gradient).norm(), 1e-9)
                      << where << " " << p.transpose();
                }
              }
              ASSERT_EQ(rolling->isInflatedOccupied(p), fresh->isInflatedOccupied(p)) << where;
              const double r = pr(rng);
              const auto w0 = rolling->closestObstacleWithin(p, r),
                         w1 = fresh->closestObstacleWithin(p, r);
              ASSERT_EQ(bool(w0), bool(w1)) << where << " at " << p.transpose() << " r " << r;
              if (w0) {
                ASSERT_NEAR((*w0 - p).norm(), (*w1 - p).norm(), 1e-9) << where;
              }
            }
          }
    };
    std::size_t moves_seen = 0;
    for (std::size_t k = 0; k < stops.size(); ++k) {
      const Vec3& at = stops[k];
      const std::string stop = "stop " + std::to_string(k);
      SensorFrame frame;
      frame.T_W_S.translation() = at;
      frame.max_range = 10.0;
      // An empty frame moves the window; then the known obstacles, then a frame whose rays
      // stay inside the window (half of them cut short by a 1 m range: misses only).
      rolling->insertFrame(frame);
      whole->insertFrame(frame);
      const Box3 b = rolling->bounds();
      ASSERT_TRUE(b.contains(at)) << stop;
      ASSERT_LE(((b.min() + b.max()) / 2 - at).head<2>().cwiseAbs().maxCoeff(), 0.8 + 1e-9)
          << stop << ": the window did not follow";
      track(b);
      // POIs that left the window are forgotten with it, even when it comes back.
      pois.erase(
          std::remove_if(pois.begin(), pois.end(), [&](const Vec3& p) { return !b.contains(p); }),
          pois.end());
      compare(stop + ", moved", true);
      if (HasFatalFailure()) return;
      rolling->insertObstacles(obstacles);
      whole->insertObstacles(obstacles);
      std::uniform_real_distribution<double> ux(b.min().x() + 0.01, b.max().x() - 0.01),
          uy(b.min().y() + 0.01, b.max().y() - 0.01), uz(0.01, 1.59);
      for (int r = 0; r < 400; ++r) frame.points_W.push_back(Vec3(ux(rng), uy(rng), uz(rng)));
      for (int pass = 0; pass < 2; ++pass) {
        frame.max_range = pass == 0 ? 10.0 : 1.0;
        rolling->insertFrame(frame);
        whole->insertFrame(frame);
      }
      for (int q = 0; q < 20; ++q) pois.push_back(Vec3(ux(rng), uy(rng), uz(rng)));
      remember(*rolling, pois);
      ASSERT_TRUE(rolling->bounds().isApprox(b)) << stop << ": a frame at the centre moved it";
      compare(stop + ", inserted", false);
      if (HasFatalFailure()) return;

      moves_seen = rolling->stats().window_moves;
    }
    EXPECT_GE(moves_seen, 7u);
    // The window's memory does not grow with the ground covered.
    EXPECT_EQ(rolling->stats().voxels, 32u * 32u * 16u);
  });
}

INSTANTIATE_TEST_SUITE_P(
    BundledMaps, RollingWindow,
    ::testing::ValuesIn(contract::bundledRun()
                            ? std::vector<std::string>{"heuristic_map", "esdf_map", "point_map"}
                            : std::vector<std::string>{}),
    [](const ::testing::TestParamInfo<std::string>& param_info) { return param_info.param; });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(RollingWindow);

}  // namespace
}  // namespace poiplan
