#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "poiplan/assembly.hpp"
#include "poiplan/config.hpp"
#include "poiplan/error.hpp"
#include "poiplan/sim/ground_truth.hpp"
#include "poiplan/sim/scene.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::sim;

namespace {

SceneOptions smallForest(std::uint64_t seed, Density density = Density::kHigh) {
  SceneOptions o;
  o.generator = "forest";
  o.density = density;
  o.size = Vec3(12, 10, 4);
  o.seed = seed;
  return o;
}

/// Index of the lattice cell holding p, relative to the scene's lower corner.
std::tuple<long, long, long> cellOf(const Scene& s, const Vec3& p) {
  const Vec3 q = (p - s.bounds.min()) / s.resolution;
  return {std::lround(std::floor(q.x())), std::lround(std::floor(q.y())), std::lround(std::floor(q.z()))};
}

/// The centre of lattice cell (i, j, k).
Vec3 cellCentre(const Scene& s, long i, long j, long k) {
  return s.bounds.min() +
         (Vec3(double(i), double(j), double(k)) + Vec3::Constant(0.5)) * s.resolution;
}

/// The scene's points are exactly the lattice cells whose centres are inside a
/// primitive, by brute force over the whole lattice.
void expectExactlyTheCellsInside(const Scene& s) {
  std::set<std::tuple<long, long, long>> cells;
  for (const auto& p : s.points) {
    // On the lattice: centre of its cell, and inside an obstacle.
    const auto cell = cellOf(s, p);
    const Vec3 centre = cellCentre(s, std::get<0>(cell), std::get<1>(cell), std::get<2>(cell));
    ASSERT_LT((centre - p).norm(), 1e-9);
    EXPECT_EQ(s.primitiveDistance(p), 0.0);
    EXPECT_TRUE(cells.insert(cell).second) << "duplicate point";
  }
  // Conversely every cell centre inside an obstacle is a point (all of the lattice).
  const Vec3 extent = s.bounds.sizes() / s.resolution;
  const long nx = std::lround(extent.x()), ny = std::lround(extent.y()),
             nz = std::lround(extent.z());
  std::size_t inside = 0;
  for (long i = 0; i < nx; ++i)
    for (long j = 0; j < ny; ++j)
      for (long k = 0; k < nz; ++k) {
        const Vec3 c = cellCentre(s, i, j, k);
        if (s.primitiveDistance(c) > 0.0) continue;
        ++inside;
        EXPECT_TRUE(cells.count({i, j, k})) << c.transpose();
      }
  EXPECT_EQ(inside, s.points.size());
}

SceneOptions smallScene(const char* generator, std::uint64_t seed,
                        Density density = Density::kHigh) {
  SceneOptions o = smallForest(seed, density);
  o.generator = generator;
  return o;
}

/// Height of the ground slab's top.
double groundTop(const Scene& s) {
  return s.ground->centre.z() + s.ground->half.z();
}

/// The wires of a boulders scene: runs of capsules joined end to end.
std::vector<std::vector<Capsule>> wiresOf(const Scene& s) {
  std::vector<std::vector<Capsule>> wires;
  for (const auto& c : s.capsules) {
    if (wires.empty() || wires.back().back().b != c.a) wires.emplace_back();
    wires.back().push_back(c);
  }
  return wires;
}

/// Number of 26-connected components of a set of cells.
std::size_t components(const std::set<std::tuple<long, long, long>>& cells) {
  std::set<std::tuple<long, long, long>> seen;
  std::size_t count = 0;
  for (const auto& start : cells) {
    if (seen.count(start)) continue;
    ++count;
    std::vector<std::tuple<long, long, long>> stack{start};
    seen.insert(start);
    while (!stack.empty()) {
      const auto [i, j, k] = stack.back();
      stack.pop_back();
      for (long di = -1; di <= 1; ++di)
        for (long dj = -1; dj <= 1; ++dj)
          for (long dk = -1; dk <= 1; ++dk) {
            const std::tuple<long, long, long> n{i + di, j + dj, k + dk};
            if (cells.count(n) && seen.insert(n).second) stack.push_back(n);
          }
    }
  }
  return count;
}

}  // namespace

TEST(Scene, SameSeedSameCloudOtherSeedOtherCloud) {
  const Scene a = generateScene(smallForest(3));
  const Scene b = generateScene(smallForest(3));
  const Scene c = generateScene(smallForest(4));
  ASSERT_FALSE(a.points.empty());
  EXPECT_TRUE(a.points == b.points);
  EXPECT_FALSE(a.points == c.points);
  EXPECT_EQ(a.description, b.description);
  SceneOptions walls = smallForest(3);
  walls.generator = "buildings";
  EXPECT_TRUE(generateScene(walls).points == generateScene(walls).points);
  walls.seed = 9;
  EXPECT_FALSE(generateScene(walls).points == generateScene(smallForest(3)).points);
}

TEST(Scene, ObstacleCountsPerDensityAsSpecified) {
  const Vec3 paper(40, 40, 5);
  const auto low = obstacleCounts("forest", Density::kLow, paper);
  const auto medium = obstacleCounts("forest", Density::kMedium, paper);
  const auto high = obstacleCounts("forest", Density::kHigh, paper);
  EXPECT_EQ(std::make_pair(low.cylinders, low.rings), std::make_pair(std::size_t(40), std::size_t(30)));
  EXPECT_EQ(std::make_pair(medium.cylinders, medium.rings), std::make_pair(std::size_t(80), std::size_t(60)));
  EXPECT_EQ(std::make_pair(high.cylinders, high.rings), std::make_pair(std::size_t(120), std::size_t(90)));
  // Scaled with the area: 80 x 80 m (§4.1.3) has four times as many.
  const auto big = obstacleCounts("forest", Density::kMedium, Vec3(80, 80, 5));
  EXPECT_EQ(big.cylinders, 320u);
  EXPECT_EQ(big.rings, 240u);
  EXPECT_EQ(obstacleCounts("buildings", Density::kMedium, paper).walls, 40u);
  EXPECT_EQ(obstacleCounts("empty", Density::kHigh, paper).cylinders, 0u);
  EXPECT_THROW(obstacleCounts("jungle", Density::kLow, paper), ConfigError);

  // The generator places exactly that many (coarse lattice: counts do not depend on it).
  for (Density d : {Density::kLow, Density::kMedium, Density::kHigh}) {
    SceneOptions o;
    o.density = d;
    o.resolution = 0.5;
    const Scene s = generateScene(o);
    const auto want = obstacleCounts("forest", d, o.size);
    EXPECT_EQ(s.cylinders.size(), want.cylinders) << toString(d);
    EXPECT_EQ(s.rings.size(), want.rings) << toString(d);
    EXPECT_EQ(s.unplaced, 0u);
  }
}

TEST(Scene, ShapesStayInTheirRangesAndInsideTheScene) {
  const Scene s = generateScene(smallForest(11));
  for (const auto& c : s.cylinders) {
    EXPECT_GE(c.radius, 0.1);
    EXPECT_LE(c.radius, 0.5);
    EXPECT_LE(std::fabs(c.axis.x()) + c.radius, 6.0 + 1e-9);
    EXPECT_LE(std::fabs(c.axis.y()) + c.radius, 5.0 + 1e-9);
    EXPECT_EQ(c.z_min, 0.0);
    EXPECT_EQ(c.z_max, 4.0);
  }
  for (const auto& r : s.rings) {
    EXPECT_GE(r.radius, 0.5);
    EXPECT_LE(r.radius, 1.2);
    EXPECT_GE(r.centre.z() - r.radius - r.tube, -1e-9);  // above the ground
    EXPECT_LE(r.centre.z() + r.radius + r.tube, 4.0 + 1e-9);
    EXPECT_GE(r.centre.z(), 1.0);
    EXPECT_LE(r.centre.z(), 3.0);
  }
  SceneOptions o = smallForest(11);
  o.generator = "buildings";
  o.size = Vec3(30, 30, 6);
  const Scene b = generateScene(o);
  ASSERT_EQ(b.walls.size(), obstacleCounts("buildings", Density::kHigh, o.size).walls);
  for (const auto& w : b.walls) {
    EXPECT_GE(w.length, 2.0);
    EXPECT_LE(w.length, 10.0);
    EXPECT_GE(w.thickness, 0.1);
    EXPECT_LE(w.thickness, 0.6);
    EXPECT_GE(w.height, 3.0);
    EXPECT_LE(w.height, 5.0);
  }
  for (const auto& p : b.points) EXPECT_TRUE(b.bounds.contains(p));
}

TEST(Scene, PointsAreExactlyTheLatticeCellsInsideObstacles) {
  for (const char* generator : {"forest", "poles", "boulders", "hall", "canopy"}) {
    SCOPED_TRACE(generator);
    SceneOptions o = smallForest(5);
    o.generator = generator;
    o.size = Vec3(6, 6, 3);
    o.resolution = 0.1;
    if (o.generator == "boulders") o.size = Vec3(9, 9, 3);  // at least one of each kind
    if (o.generator == "hall") o.size = Vec3(8, 6, 4);     // room for windows up to 3.3 m
    const Scene s = generateScene(o);
    ASSERT_TRUE(s.hasPrimitives());
    expectExactlyTheCellsInside(s);
  }
}

TEST(Scene, NewGeneratorsAreDeterministic) {
  for (const char* generator : {"poles", "boulders", "hall", "canopy"}) {
    SCOPED_TRACE(generator);
    const Scene a = generateScene(smallScene(generator, 3));
    const Scene b = generateScene(smallScene(generator, 3));
    const Scene c = generateScene(smallScene(generator, 4));
    ASSERT_FALSE(a.points.empty());
    EXPECT_TRUE(a.points == b.points);
    EXPECT_EQ(a.description, b.description);
    EXPECT_FALSE(a.points == c.points);
    ASSERT_EQ(a.capsules.size(), b.capsules.size());
    for (std::size_t i = 0; i < a.capsules.size(); ++i) {
      EXPECT_EQ(a.capsules[i].a, b.capsules[i].a);
      EXPECT_EQ(a.capsules[i].b, b.capsules[i].b);
    }
  }
  // The new kinds are drawn after the old ones: the default forest is the cloud it was
  // before them (docs/scenes.md, the points of forest medium seed 7).
  SceneOptions forest;
  forest.keep_out = {Vec3(-18, 0, 1.5), Vec3(18, 0, 1.5)};
  EXPECT_EQ(generateScene(forest).points.size(), 142599u);
}

TEST(Scene, NewGeneratorCountsScaleWithDensityAndArea) {
  const Vec3 paper(40, 40, 5);
  const std::size_t level[] = {1, 2, 3};
  std::size_t previous_points = 0;
  for (Density d : {Density::kLow, Density::kMedium, Density::kHigh}) {
    SCOPED_TRACE(toString(d));
    const std::size_t n = level[static_cast<int>(d)];
    const auto poles = obstacleCounts("poles", d, paper);
    EXPECT_EQ(poles.poles, 60 * n);
    EXPECT_EQ(poles.cylinders + poles.rings + poles.walls + poles.boulders + poles.wires, 0u);
    const auto boulders = obstacleCounts("boulders", d, paper);
    EXPECT_EQ(boulders.boulders, 20 * n);
    EXPECT_EQ(boulders.wires, 8 * n);
    EXPECT_EQ(boulders.plates, 10 * n);
    EXPECT_EQ(obstacleCounts("poles", d, Vec3(80, 80, 5)).poles, 4 * 60 * n);
    EXPECT_EQ(obstacleCounts("boulders", d, Vec3(80, 40, 5)).wires, 2 * 8 * n);

    // The generators place exactly that many, at the default size (coarse lattice).
    SceneOptions o;
    o.density = d;
    o.resolution = 0.25;
    o.generator = "poles";
    const Scene p = generateScene(o);
    EXPECT_EQ(p.capsules.size(), poles.poles);
    EXPECT_TRUE(p.cylinders.empty() && p.ellipsoids.empty() && p.plates.empty());
    EXPECT_EQ(p.unplaced, 0u);
    o.generator = "boulders";
    const Scene b = generateScene(o);
    EXPECT_EQ(b.ellipsoids.size(), boulders.boulders);
    EXPECT_EQ(b.plates.size(), boulders.plates);
    EXPECT_EQ(b.cylinders.size(), 2 * boulders.wires);  // two posts each
    EXPECT_EQ(wiresOf(b).size(), boulders.wires);
    EXPECT_EQ(b.capsules.size(), 8 * boulders.wires);
    EXPECT_EQ(b.unplaced, 0u);
    // More obstacles, more points (the ground is the same in each).
    EXPECT_GT(p.points.size(), previous_points);
    previous_points = p.points.size();
  }
  EXPECT_THROW(obstacleCounts("boulder", Density::kLow, paper), ConfigError);
}

TEST(Scene, PolesAndBouldersStayInTheirRanges) {
  constexpr double kDeg = M_PI / 180.0;
  SceneOptions o = smallScene("poles", 11);
  o.size = Vec3(20, 16, 5);
  const Scene p = generateScene(o);
  ASSERT_TRUE(p.ground);
  EXPECT_NEAR(groundTop(p), 0.2, 1e-12);
  EXPECT_TRUE(p.ground->R_W_P.isIdentity());
  EXPECT_NEAR(p.ground->half.x(), 10.0, 1e-12);  // the whole footprint
  EXPECT_NEAR(p.ground->half.y(), 8.0, 1e-12);
  EXPECT_NEAR(p.ground->centre.z() - p.ground->half.z(), 0.0, 1e-12);
  ASSERT_FALSE(p.capsules.empty());
  double most_tilted = 0.0;
  for (const auto& c : p.capsules) {
    EXPECT_GE(c.radius, 0.1);
    EXPECT_LE(c.radius, 0.3);
    EXPECT_EQ(c.a.z(), 0.0);  // the foot in the ground
    EXPECT_NEAR(c.b.z(), 5.0, 1e-12);
    const Vec3 axis = c.b - c.a;
    const double tilt = std::acos(axis.z() / axis.norm()) / kDeg;
    EXPECT_LE(tilt, 35.0 + 1e-9);
    most_tilted = std::max(most_tilted, tilt);
    for (const Vec3& end : {c.a, c.b}) {
      EXPECT_LE(std::fabs(end.x()) + c.radius, 10.0 + 1e-9);
      EXPECT_LE(std::fabs(end.y()) + c.radius, 8.0 + 1e-9);
    }
  }
  EXPECT_GT(most_tilted, 20.0);  // the poles do lean

  o.generator = "boulders";
  o.size = Vec3(30, 30, 5);
  const Scene b = generateScene(o);
  ASSERT_TRUE(b.ground);
  const double top = groundTop(b);
  ASSERT_FALSE(b.ellipsoids.empty());
  for (const auto& e : b.ellipsoids) {
    for (int k = 0; k < 2; ++k) {
      EXPECT_GE(e.radii[k], 0.5);
      EXPECT_LE(e.radii[k], 1.5);
    }
    EXPECT_LE(e.radii.z(), e.radii.head<2>().minCoeff() + 1e-12);
    EXPECT_GE(e.radii.z(), 0.5 * e.radii.head<2>().minCoeff() - 1e-12);
    // Resting on the ground or sunk into it, at most half way.
    EXPECT_LE(e.centre.z() - e.radii.z(), top + 1e-12);
    EXPECT_GE(e.centre.z(), top - 1e-12);
  }
  const auto wires = wiresOf(b);
  ASSERT_EQ(wires.size(), b.cylinders.size() / 2);
  for (std::size_t w = 0; w < wires.size(); ++w) {
    ASSERT_EQ(wires[w].size(), 8u);
    // Strung between the tops of its two posts, within the flight band 0.8 to 3 m.
    const Cylinder& pa = b.cylinders[2 * w];
    const Cylinder& pb = b.cylinders[2 * w + 1];
    EXPECT_LT((wires[w].front().a - Vec3(pa.axis.x(), pa.axis.y(), pa.z_max)).norm(), 1e-12);
    EXPECT_LT((wires[w].back().b - Vec3(pb.axis.x(), pb.axis.y(), pb.z_max)).norm(), 1e-12);
    const double span = std::hypot(pa.axis.x() - pb.axis.x(), pa.axis.y() - pb.axis.y());
    EXPECT_GE(span, 3.0 - 1e-9);
    EXPECT_LE(span, 8.0 + 1e-9);
    for (const auto& c : wires[w]) {
      EXPECT_GE(c.radius, 0.05);
      EXPECT_GE(c.radius, 0.5 * std::sqrt(3.0) * b.resolution);  // see WiresAreContinuous
      EXPECT_LT(c.radius, 0.1);
      for (const Vec3& end : {c.a, c.b}) {
        EXPECT_GE(end.z(), 0.8 - 1e-12);
        EXPECT_LE(end.z(), 3.0 + 1e-12);
      }
    }
    // It sags: the middle hangs below the straight line between the tops.
    const Vec3 middle = wires[w][4].a;
    EXPECT_LT(middle.z(), 0.5 * (pa.z_max + pb.z_max) - 0.1);
  }
  ASSERT_FALSE(b.plates.empty());
  for (const auto& pl : b.plates) {
    EXPECT_GE(2 * pl.half.x(), 1.5);
    EXPECT_LE(2 * pl.half.x(), 3.0);
    EXPECT_GE(2 * pl.half.y(), 0.8);
    EXPECT_LE(2 * pl.half.y(), 1.5);
    EXPECT_GE(2 * pl.half.z(), 0.1);
    EXPECT_LE(2 * pl.half.z(), 0.2);
    EXPECT_TRUE((pl.R_W_P.transpose() * pl.R_W_P).isIdentity(1e-12));
    const double tilt = std::acos(std::min(1.0, pl.R_W_P(2, 2))) / kDeg;  // of its normal
    EXPECT_LE(tilt, 45.0 + 1e-9);
    // Clear of the ground and under the top.
    const Vec3 h = pl.R_W_P.cwiseAbs() * pl.half;
    EXPECT_GE(pl.centre.z() - h.z(), top - 1e-9);
    EXPECT_LE(pl.centre.z() + h.z(), 5.0 + 1e-9);
  }
  for (const auto& q : b.points) EXPECT_TRUE(b.bounds.contains(q));
}

TEST(Scene, WiresAreContinuous) {
  // The cells inside each wire (without its posts) form one 26-connected line, at the
  // default lattice and at a coarser one (the wire thickens with the lattice).
  for (const double resolution : {0.1, 0.25}) {
    SCOPED_TRACE(resolution);
    SceneOptions o = smallScene("boulders", 6);
    o.size = Vec3(30, 30, 4);
    o.resolution = resolution;
    const Scene s = generateScene(o);
    const auto wires = wiresOf(s);
    ASSERT_GE(wires.size(), 5u);
    for (const auto& wire : wires) {
      std::set<std::tuple<long, long, long>> cells;
      for (const Vec3& p : s.points)
        for (const auto& c : wire)
          if (c.distance(p) <= 0.0) cells.insert(cellOf(s, p));
      // At least one cell per cell diagonal along the wire, all joined.
      double length = 0.0;
      for (const auto& c : wire) length += (c.b - c.a).norm();
      EXPECT_GE(cells.size(), static_cast<std::size_t>(length / (std::sqrt(3.0) * resolution)));
      EXPECT_EQ(components(cells), 1u) << cells.size() << " cells";
    }
  }
  // The check can fail: a wire thinner than half a cell diagonal breaks up.
  Scene thin;
  thin.bounds = Box3(Vec3(-2, -2, 0), Vec3(2, 2, 2));
  thin.resolution = 0.1;
  // Along x midway between four rows of cell centres (0.0707 m from each): no cell at all,
  // and tilted slightly, a dotted line.
  const Capsule wire{Vec3(-1.5, 0.0, 1.0), Vec3(1.5, 0.12, 1.0 + 0.13), 0.05};
  std::set<std::tuple<long, long, long>> cells;
  for (long i = 0; i < 40; ++i)
    for (long j = 0; j < 40; ++j)
      for (long k = 0; k < 20; ++k)
        if (wire.distance(cellCentre(thin, i, j, k)) <= 0.0) cells.insert({i, j, k});
  EXPECT_GT(components(cells), 1u);
}

namespace {
/// A dense scene of `generator` keeps four keep-out points 0.75 m clear of every obstacle (the
/// ground and a ceiling too: they lie at least 1 m away).
void expectTheQueryKeptFree(const char* generator) {
  SCOPED_TRACE(generator);
  SceneOptions o;
  o.generator = generator;
  o.density = Density::kHigh;
  o.resolution = 0.2;
  o.keep_out = {Vec3(-18, 0, 1.5), Vec3(18, 0, 1.5), Vec3(0, 0, 1.0), Vec3(5, 5, 2.0)};
  o.keep_out_radius = 0.75;
  const Scene s = generateScene(o);
  EXPECT_EQ(s.unplaced, 0u);
  const GroundTruth truth(s.points);
  for (const auto& k : o.keep_out) {
    EXPECT_GE(s.primitiveDistance(k), 0.75) << k.transpose();
    EXPECT_GE(truth.distance(k), 0.75) << k.transpose();
  }
}
}  // namespace

TEST(Scene, NewGeneratorsKeepTheQueryFree) {
  for (const char* generator : {"poles", "boulders"}) {
    SCOPED_TRACE(generator);
    expectTheQueryKeptFree(generator);
    // A keep-out point that covers the whole scene leaves every obstacle unplaced, counted;
    // only the ground remains.
    SceneOptions blocked = smallScene(generator, 1);
    blocked.keep_out = {Vec3(0, 0, 2)};
    blocked.keep_out_radius = 50.0;
    const Scene none = generateScene(blocked);
    const auto want = obstacleCounts(generator, Density::kHigh, blocked.size);
    EXPECT_EQ(none.unplaced, want.poles + want.boulders + want.wires + want.plates);
    EXPECT_TRUE(none.capsules.empty() && none.ellipsoids.empty() && none.plates.empty() &&
                none.cylinders.empty());
    ASSERT_TRUE(none.ground);
    for (const auto& p : none.points) EXPECT_LT(p.z(), groundTop(none));
    EXPECT_EQ(none.points.size(), 120u * 100u * 2u);  // 12 x 10 m, two layers of 0.1 m
  }
}

// ------------------------------------------------------- 3-D structure ---

/// Is p inside one of the scene's openings (a window's free box)?
bool inAnOpening(const Scene& s, const Vec3& p) {
  for (const auto& w : s.openings) {
    const Vec3 local = w.R_W_P.transpose() * (p - w.centre);
    if ((local.cwiseAbs() - w.half).maxCoeff() <= 1e-9) return true;
  }
  return false;
}

TEST(Scene, HallWallsSpanTheHallAndOnlyTheirWindowsAreOpen) {
  const Vec3 paper(40, 40, 5);
  EXPECT_EQ(obstacleCounts("hall", Density::kLow, paper).hall_walls, 3u);
  EXPECT_EQ(obstacleCounts("hall", Density::kMedium, paper).hall_walls, 5u);
  EXPECT_EQ(obstacleCounts("hall", Density::kHigh, paper).hall_walls, 7u);
  EXPECT_EQ(obstacleCounts("hall", Density::kMedium, Vec3(80, 10, 5)).hall_walls, 10u);
  EXPECT_EQ(obstacleCounts("hall", Density::kLow, Vec3(2, 10, 5)).hall_walls, 1u);

  SceneOptions o = smallScene("hall", 9, Density::kMedium);
  o.size = Vec3(20, 12, 5);
  o.resolution = 0.2;
  const Scene s = generateScene(o);
  ASSERT_TRUE(s.ground);
  EXPECT_EQ(s.unplaced, 0u);
  const std::size_t walls = obstacleCounts("hall", Density::kMedium, o.size).hall_walls;
  ASSERT_EQ(walls, 3u);  // 5 per 40 m of length, rounded
  // 3 to 5 windows per wall, each 1.0 to 1.6 m wide and high, between 0.9 and 3.1 m above the
  // floor's top, clear of every obstacle by exactly its nearer half extent (the wall's pieces
  // touch its sides, nothing reaches into it).
  ASSERT_GE(s.openings.size(), 3 * walls);
  ASSERT_LE(s.openings.size(), 5 * walls);
  const double floor_top = groundTop(s);
  for (const auto& w : s.openings) {
    EXPECT_GE(2 * w.half.x(), 1.0 - 1e-9);
    EXPECT_LE(2 * w.half.x(), 1.6 + 1e-9);
    EXPECT_GE(2 * w.half.z(), 1.0 - 1e-9);
    EXPECT_LE(2 * w.half.z(), 1.6 + 1e-9);
    EXPECT_GE(w.centre.z() - w.half.z(), floor_top + 0.9 - 1e-9);
    EXPECT_LE(w.centre.z() + w.half.z(), floor_top + 3.1 + 1e-9);
    EXPECT_NEAR(s.primitiveDistance(w.centre), std::min(w.half.x(), w.half.z()), 1e-9);
  }
  // Brute force over each wall's middle plane inside the bounds: every point is either solid or
  // in a window, so the windows are the only way from one end of the hall to the other.
  ASSERT_GE(s.openings.size(), 1u);
  std::size_t solid = 0, open = 0;
  for (const auto& w : s.openings) {
    const Vec3 across = w.R_W_P.col(1), along = w.R_W_P.col(0);
    ASSERT_NEAR(across.z(), 0.0, 1e-12);
    // The wall's plane through this window; walk it across the hall from floor to ceiling.
    for (double t = -20.0; t <= 20.0; t += 0.05)
      for (double z = 0.05; z < o.size.z(); z += 0.1) {
        Vec3 p = w.centre + t * along;
        p.z() = z;
        if (!s.bounds.contains(p)) continue;
        if (inAnOpening(s, p)) {
          ++open;
          continue;
        }
        ++solid;
        ASSERT_EQ(s.primitiveDistance(p), 0.0) << "a gap in a hall wall at " << p.transpose();
      }
  }
  EXPECT_GT(open, 0u);
  EXPECT_GT(solid, 4 * open);  // windows are a small part of a wall
  // The ceiling: one lattice layer at the top over the whole footprint.
  EXPECT_EQ(s.primitiveDistance(Vec3(3.3, -4.1, o.size.z() - 0.05)), 0.0);
  EXPECT_GT(s.primitiveDistance(Vec3(3.3, -4.1, o.size.z() - 0.25)), 0.0);
}

TEST(Scene, CanopyBranchesLeaveTheirTrunksAcrossTheFlightHeights) {
  const Vec3 paper(40, 40, 5);
  for (Density d : {Density::kLow, Density::kMedium, Density::kHigh}) {
    const auto c = obstacleCounts("canopy", d, paper);
    EXPECT_EQ(c.branched_trunks, 15u * (static_cast<std::size_t>(d) + 1));
    EXPECT_EQ(c.cylinders, 0u);  // the trunks are counted once, as branched trunks
  }
  SceneOptions o = smallScene("canopy", 4, Density::kMedium);
  o.size = Vec3(30, 30, 5);
  o.resolution = 0.2;
  const Scene s = generateScene(o);
  ASSERT_TRUE(s.ground);
  ASSERT_EQ(s.cylinders.size(), obstacleCounts("canopy", Density::kMedium, o.size).branched_trunks);
  ASSERT_GE(s.capsules.size(), 2 * s.cylinders.size());
  ASSERT_LE(s.capsules.size(), 4 * s.cylinders.size());
  std::size_t low = 0, high = 0;
  for (const auto& b : s.capsules) {
    // Leaves a trunk's axis at 0.8 to 3 m, 1.5 to 4 m long, within 10 degrees of level.
    bool on_a_trunk = false;
    for (const auto& t : s.cylinders)
      on_a_trunk |= std::hypot(b.a.x() - t.axis.x(), b.a.y() - t.axis.y()) < 1e-12;
    EXPECT_TRUE(on_a_trunk);
    EXPECT_GE(b.a.z(), 0.8 - 1e-12);
    EXPECT_LE(b.a.z(), 3.0 + 1e-12);
    const Vec3 d = b.b - b.a;
    EXPECT_GE(d.norm(), 1.5 - 1e-9);
    EXPECT_LE(d.norm(), 4.0 + 1e-9);
    EXPECT_LE(std::fabs(std::asin(d.z() / d.norm())), 10.0 * M_PI / 180.0 + 1e-9);
    EXPECT_GE(b.radius, 0.09);
    EXPECT_LE(b.radius, 0.15);
    (b.a.z() < 1.5 ? low : high) += 1;
  }
  EXPECT_GT(low, 0u);  // below and above the middle of the flight band
  EXPECT_GT(high, 0u);
}

TEST(Scene, HallAndCanopyKeepTheQueryFree) {
  for (const char* generator : {"hall", "canopy"}) expectTheQueryKeptFree(generator);
}

TEST(Scene, RandomQueriesFitAboveTheGround) {
  SceneOptions o = smallScene("boulders", 2, Density::kMedium);
  o.size = Vec3(30, 30, 5);
  o.resolution = 0.2;
  const Scene s = generateScene(o);
  const GroundTruth truth(s.points);
  QueryOptions q;
  q.count = 10;
  // Found at all (the ground is 0.8 m or more below the band), and clear of everything.
  for (const auto& pair : sampleQueryPairs(s, truth, q))
    for (const Vec3& p : {pair.start, pair.goal}) {
      EXPECT_GE(s.primitiveDistance(p), 0.5);
      EXPECT_GE(p.z() - groundTop(s), 0.8 - 1e-12);
    }
}

TEST(Scene, PrimitiveDistancesAreAnalytic) {
  const Cylinder c{Vec3(1, 2, 0), 0.5, 0.0, 5.0};
  EXPECT_DOUBLE_EQ(c.distance(Vec3(3, 2, 1)), 1.5);
  EXPECT_DOUBLE_EQ(c.distance(Vec3(1, 2, 7)), 2.0);        // above the top
  EXPECT_DOUBLE_EQ(c.distance(Vec3(1, 2.2, 3)), 0.0);      // inside
  EXPECT_NEAR(c.distance(Vec3(1 + 3.5, 2, 9)), 5.0, 1e-12);  // 3 out, 4 up
  const Ring r{Vec3(0, 0, 2), 0.0, 1.0, 0.1};  // in the x-z plane
  EXPECT_NEAR(r.distance(Vec3(0, 0, 2)), 0.9, 1e-12);       // the hole's centre
  EXPECT_NEAR(r.distance(Vec3(1, 0.5, 2)), 0.4, 1e-12);     // beside the tube
  EXPECT_NEAR(r.distance(Vec3(0, 0, 3.05)), 0.0, 1e-12);    // in the tube at the top
  const Ring turned{Vec3(0, 0, 2), M_PI / 2, 1.0, 0.1};     // in the y-z plane
  EXPECT_NEAR(turned.distance(Vec3(0, 1, 2)), 0.0, 1e-12);
  EXPECT_NEAR(turned.distance(Vec3(0.5, 1, 2)), 0.4, 1e-12);
  const Wall w{Vec3(0, 0, 0), 0.0, 4.0, 0.2, 3.0};
  EXPECT_NEAR(w.distance(Vec3(0, 1.1, 1)), 1.0, 1e-12);
  EXPECT_NEAR(w.distance(Vec3(5, 0, 1)), 3.0, 1e-12);
  EXPECT_NEAR(w.distance(Vec3(2, 0.1, 4)), 1.0, 1e-12);
  EXPECT_EQ(w.distance(Vec3(1.9, 0.05, 2.9)), 0.0);

  const Capsule cap{Vec3(0, 0, 0), Vec3(0, 0, 2), 0.25};
  EXPECT_NEAR(cap.distance(Vec3(1, 0, 1)), 0.75, 1e-12);         // beside the segment
  EXPECT_NEAR(cap.distance(Vec3(0, 0, 3)), 0.75, 1e-12);         // beyond an end
  EXPECT_NEAR(cap.distance(Vec3(3, 0, -4)), 5.0 - 0.25, 1e-12);  // off the foot, at an angle
  EXPECT_EQ(cap.distance(Vec3(0.1, 0.1, 2.1)), 0.0);
  const Capsule point{Vec3(1, 1, 1), Vec3(1, 1, 1), 0.5};  // a ball
  EXPECT_NEAR(point.distance(Vec3(1, 1, 3)), 1.5, 1e-12);

  const Ellipsoid ball{Vec3(0, 0, 1), 0.3, Vec3::Constant(0.5)};
  EXPECT_NEAR(ball.distance(Vec3(2, 0, 1)), 1.5, 1e-12);
  const Ellipsoid e{Vec3(0, 0, 0), M_PI / 2, Vec3(2.0, 1.0, 0.5)};  // long axis along y
  EXPECT_NEAR(e.distance(Vec3(0, 5, 0)), 3.0, 1e-12);
  EXPECT_NEAR(e.distance(Vec3(3, 0, 0)), 2.0, 1e-12);
  EXPECT_NEAR(e.distance(Vec3(0, 0, -2)), 1.5, 1e-12);
  EXPECT_EQ(e.distance(Vec3(0.5, 1.0, 0.2)), 0.0);
  EXPECT_TRUE(e.contains(Vec3(0.5, 1.0, 0.2)));
  EXPECT_FALSE(e.contains(Vec3(0.0, 2.01, 0.0)));

  Plate plate;  // 2 x 1 x 0.2 m, turned 90 degrees about x: its thin side faces z
  plate.centre = Vec3(0, 0, 1);
  plate.half = Vec3(1.0, 0.5, 0.1);
  plate.R_W_P = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();
  EXPECT_NEAR(plate.distance(Vec3(0, 0, 2)), 0.5, 1e-12);  // its width is now vertical
  EXPECT_NEAR(plate.distance(Vec3(0, 1, 1)), 0.9, 1e-12);
  EXPECT_NEAR(plate.distance(Vec3(4, 0, 1)), 3.0, 1e-12);
  EXPECT_EQ(plate.distance(Vec3(0.9, 0.05, 1.4)), 0.0);
}

TEST(Scene, EllipsoidDistanceMatchesBruteForceOverItsSurface) {
  // Against the nearest of many surface samples: never below it, and not far above.
  const Ellipsoid e{Vec3(0.5, -0.3, 1.0), 0.7, Vec3(1.4, 0.6, 0.9)};
  const double c = std::cos(e.yaw), s = std::sin(e.yaw);
  PointList surface;
  constexpr int kSteps = 400;
  for (int i = 0; i <= kSteps; ++i)
    for (int j = 0; j < 2 * kSteps; ++j) {
      const double theta = M_PI * i / kSteps, phi = M_PI * j / kSteps;
      const Vec3 l(e.radii.x() * std::sin(theta) * std::cos(phi),
                   e.radii.y() * std::sin(theta) * std::sin(phi), e.radii.z() * std::cos(theta));
      surface.push_back(e.centre + Vec3(c * l.x() - s * l.y(), s * l.x() + c * l.y(), l.z()));
    }
  // Samples are at most ~ pi * 1.4 / 400 = 0.011 m apart along the surface.
  const double spacing = M_PI * e.radii.maxCoeff() / kSteps;
  std::uint64_t state = 12345;
  const auto next = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (int n = 0; n < 200; ++n) {
    const Vec3 p =
        e.centre + Vec3(next() - 0.5, next() - 0.5, next() - 0.5) * (n < 100 ? 4.0 : 12.0);
    if (e.contains(p)) {
      EXPECT_EQ(e.distance(p), 0.0);
      continue;
    }
    double brute = 1e9;
    for (const Vec3& q : surface) brute = std::min(brute, (q - p).norm());
    const double d = e.distance(p);
    EXPECT_GE(brute, d - 1e-9) << p.transpose();
    EXPECT_LE(brute, d + spacing) << p.transpose();
  }
}

TEST(Scene, KeepOutPointsStayClear) {
  SceneOptions o;
  o.density = Density::kHigh;
  o.resolution = 0.2;
  o.keep_out = {Vec3(-18, 0, 1.5), Vec3(18, 0, 1.5), Vec3(0, 0, 1.5)};
  o.keep_out_radius = 1.0;
  const Scene s = generateScene(o);
  EXPECT_EQ(s.cylinders.size(), 120u);
  EXPECT_EQ(s.rings.size(), 90u);
  const GroundTruth truth(s.points);
  for (const auto& k : o.keep_out) {
    EXPECT_GE(s.primitiveDistance(k), 1.0);
    EXPECT_GE(truth.distance(k), 1.0);
  }
  // A keep-out point that covers the whole scene leaves obstacles unplaced, counted.
  SceneOptions blocked = smallForest(1);
  blocked.keep_out = {Vec3(0, 0, 2)};
  blocked.keep_out_radius = 50.0;
  const Scene none = generateScene(blocked);
  EXPECT_TRUE(none.points.empty());
  EXPECT_EQ(none.unplaced, obstacleCounts("forest", Density::kHigh, blocked.size).cylinders +
                               obstacleCounts("forest", Density::kHigh, blocked.size).rings);
}

TEST(Scene, BadOptionsAreConfigErrors) {
  SceneOptions o = smallForest(1);
  o.size = Vec3(10, 0, 3);
  EXPECT_THROW(generateScene(o), ConfigError);
  o = smallForest(1);
  o.resolution = 0.0;
  EXPECT_THROW(generateScene(o), ConfigError);
  o = smallForest(1);
  o.size = Vec3(1000, 1000, 1000);
  o.resolution = 0.01;
  EXPECT_THROW(generateScene(o), ConfigError);  // far too many lattice cells
  EXPECT_THROW(parseDensity("dense"), ConfigError);
}

TEST(QueryPairs, DeterministicSeparatedAndClear) {
  SceneOptions o = smallForest(2, Density::kMedium);
  o.size = Vec3(30, 30, 5);
  o.resolution = 0.2;
  const Scene s = generateScene(o);
  const GroundTruth truth(s.points);
  QueryOptions q;
  q.count = 25;
  q.distance = 10.0;
  q.min_clearance = 0.5;
  q.seed = 8;
  const auto pairs = sampleQueryPairs(s, truth, q);
  ASSERT_EQ(pairs.size(), 25u);
  for (const auto& pair : pairs) {
    EXPECT_NEAR((pair.goal - pair.start).norm(), 10.0, 1e-9);
    for (const Vec3& p : {pair.start, pair.goal}) {
      EXPECT_GE(truth.distance(p), 0.5);
      EXPECT_GE(s.primitiveDistance(p), 0.5);
      EXPECT_GE(p.z(), 1.0);
      EXPECT_LE(p.z(), 2.0);
      EXPECT_LE(std::fabs(p.x()), 15.0 - 0.5);
      EXPECT_LE(std::fabs(p.y()), 15.0 - 0.5);
    }
  }
  const auto again = sampleQueryPairs(s, truth, q);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i].start, again[i].start);
    EXPECT_EQ(pairs[i].goal, again[i].goal);
  }
  q.seed = 9;
  EXPECT_NE(sampleQueryPairs(s, truth, q)[0].start, pairs[0].start);

  q.min_clearance = 8.0;  // nowhere in a forest this dense
  q.max_attempts = 2000;
  EXPECT_THROW(sampleQueryPairs(s, truth, q), InputError);
  q.min_clearance = 0.5;
  q.distance = 100.0;  // longer than the scene's diagonal
  EXPECT_THROW(sampleQueryPairs(s, truth, q), InputError);
}

