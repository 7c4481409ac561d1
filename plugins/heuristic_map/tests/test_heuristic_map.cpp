// POI fusion (Eq. 1-3) of the heuristic map at known points, Eq. (5), and its parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "heuristic_map.hpp"
#include "poiplan/error.hpp"

namespace poiplan::heuristic_map {
namespace {

HeuristicMapConfig config(double d_map, double w) {
  HeuristicMapConfig c;
  c.d_map = d_map;
  c.blend_width = w;
  return c;
}

class FusionTest : public ::testing::Test {
 protected:
  FusionTest() : map_(config(0.5, 0.2)) {
    map_.reset(Box3(Vec3(0, 0, 0), Vec3(3, 3, 2)));
    map_.insertObstacles({obstacle_});
  }
  const Vec3 obstacle_{1.05, 1.05, 1.05};
  const Vec3 poi_{2.55, 1.05, 1.05};
  HeuristicMap map_;
};

TEST_F(FusionTest, NothingKnownBeyondTheBandWithoutPois) {
  const DistanceResult r = map_.distance(obstacle_ + Vec3(0, 0.7, 0));
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.source, DistanceSource::kNone);
  EXPECT_EQ(r.gradient, Vec3::Zero());
  EXPECT_FALSE(map_.closestObstacle(obstacle_ + Vec3(0, 0.7, 0)));
  // Inside the blend, without POIs the long-term distance is all there is.
  const DistanceResult b = map_.distance(obstacle_ + Vec3(0, 0.45, 0));
  EXPECT_TRUE(b.valid);
  EXPECT_EQ(b.source, DistanceSource::kLongTerm);
  EXPECT_NEAR(b.distance, 0.45, 1e-12);
}

TEST_F(FusionTest, Equations2And3AtKnownPoints) {
  ASSERT_EQ(map_.addPois({poi_}), 1u);
  const auto ds = [&](double dl) { return std::hypot(1.5, dl); };
  // Well inside the band: d_L alone (alpha = 1).
  DistanceResult r = map_.distance(obstacle_ + Vec3(0, 0.2, 0));
  EXPECT_EQ(r.source, DistanceSource::kLongTerm);
  EXPECT_NEAR(r.distance, 0.2, 1e-12);
  EXPECT_NEAR((r.gradient - Vec3(0, 1, 0)).norm(), 0.0, 1e-12);
  // In the blend: alpha = (0.5 - 0.4) / 0.2 = 0.5.
  r = map_.distance(obstacle_ + Vec3(0, 0.4, 0));
  EXPECT_EQ(r.source, DistanceSource::kBlended);
  EXPECT_NEAR(r.distance, 0.5 * 0.4 + 0.5 * ds(0.4), 1e-12);
  r = map_.distance(obstacle_ + Vec3(0, 0.48, 0));
  EXPECT_NEAR(r.distance, 0.1 * 0.48 + 0.9 * ds(0.48), 1e-12);
  // Beyond the band: d_S alone.
  r = map_.distance(obstacle_ + Vec3(0, 0.7, 0));
  EXPECT_EQ(r.source, DistanceSource::kShortTerm);
  EXPECT_NEAR(r.distance, ds(0.7), 1e-12);
  EXPECT_NEAR(r.gradient.norm(), 1.0, 1e-12);
  // The long-term part alone ignores the POIs.
  EXPECT_NEAR(map_.longTermDistance(obstacle_ + Vec3(0, 0.4, 0)).distance, 0.4, 1e-12);
  EXPECT_FALSE(map_.longTermDistance(obstacle_ + Vec3(0, 0.7, 0)).valid);
}

TEST_F(FusionTest, BlendGradientMatchesFiniteDifferences) {
  map_.addPois({poi_});
  const double h = 1e-6;
  for (const Vec3& off : {Vec3(0.03, 0.37, 0.02), Vec3(-0.2, 0.3, 0.1), Vec3(0.1, -0.1, 0.42)}) {
    const Vec3 p = obstacle_ + off;
    const DistanceResult r = map_.distance(p);
    ASSERT_EQ(r.source, DistanceSource::kBlended) << off.transpose();
    Vec3 fd;
    for (int a = 0; a < 3; ++a) {
      const Vec3 e = Vec3::Unit(a) * h;
      fd[a] = (map_.distance(p + e).distance - map_.distance(p - e).distance) / (2 * h);
    }
    EXPECT_NEAR((r.gradient - fd).norm(), 0.0, 1e-5) << off.transpose();
  }
}

TEST_F(FusionTest, HardSwitchWithZeroBlendWidth) {
  HeuristicMap m(config(0.5, 0.0));
  m.reset(Box3(Vec3(0, 0, 0), Vec3(3, 3, 2)));
  m.insertObstacles({obstacle_});
  m.addPois({poi_});
  EXPECT_NEAR(m.distance(obstacle_ + Vec3(0, 0.49, 0)).distance, 0.49, 1e-12);
  EXPECT_NEAR(m.distance(obstacle_ + Vec3(0, 0.51, 0)).distance, std::hypot(1.5, 0.51), 1e-12);
}

TEST_F(FusionTest, AddPoisCountsNewVoxelsOnly) {
  EXPECT_EQ(map_.addPois({poi_, poi_ + Vec3(0.01, 0.02, -0.03), Vec3(2.05, 0.55, 0.55)}), 2u);
  EXPECT_EQ(map_.addPois({poi_}), 0u);
  EXPECT_EQ(map_.addPois({Vec3(-5, 0, 0), Vec3(NAN, 0, 0)}), 0u);
  EXPECT_EQ(map_.stats().pois, 2u);
  map_.clearPois();
  EXPECT_EQ(map_.stats().pois, 0u);
  EXPECT_FALSE(map_.distance(obstacle_ + Vec3(0, 0.7, 0)).valid);
  EXPECT_EQ(map_.addPois({poi_}), 1u);
}

TEST(HeuristicMap, ShortTermDistanceFallsMonotonicallyTowardTheTruth) {
  std::mt19937 rng(9);
  HeuristicMap map(config(0.3, 0.1));
  const Box3 bounds(Vec3(0, 0, 0), Vec3(3, 3, 1.5));
  map.reset(bounds);
  std::uniform_real_distribution<double> ux(0.0, 3.0), uz(0.0, 1.5);
  PointList obstacles;
  for (int b = 0; b < 6; ++b) {
    const Vec3 lo(ux(rng), ux(rng), uz(rng));
    for (double x = 0; x < 0.3; x += 0.1)
      for (double y = 0; y < 0.2; y += 0.1)
        for (double z = 0; z < 0.4; z += 0.1) {
          const Vec3 p = lo + Vec3(x, y, z);
          if (bounds.contains(p)) obstacles.push_back(p);
        }
  }
  map.insertObstacles(obstacles);
  PointList centres;
  for (const Vec3& p : obstacles) centres.push_back(map.voxelCenter(p));
  PointList queries;
  for (int q = 0; q < 60; ++q) queries.emplace_back(ux(rng), ux(rng), uz(rng));
  const auto truth = [&](const Vec3& p) {
    double d = INFINITY;
    for (const Vec3& c : centres) d = std::min(d, (p - c).norm());
    return d;
  };
  std::vector<double> last(queries.size(), INFINITY);
  std::shuffle(centres.begin(), centres.end(), rng);
  for (const Vec3& poi : centres) {
    map.addPois({poi});
    for (std::size_t q = 0; q < queries.size(); ++q) {
      const DistanceResult s = map.shortTermDistance(queries[q]);
      ASSERT_TRUE(s.valid);
      EXPECT_LE(s.distance, last[q] + 1e-12);            // monotone in |I|
      EXPECT_GE(s.distance, truth(queries[q]) - 1e-12);  // Eq. (5): d_S >= d_O
      last[q] = s.distance;
    }
  }
  for (std::size_t q = 0; q < queries.size(); ++q) EXPECT_NEAR(last[q], truth(queries[q]), 1e-12);
}

TEST(HeuristicMap, FramesKeepTheBandExactWhicheverWayItIsUpdated) {
  using Method = DistanceBand::Method;
  for (const Method method : {Method::kWavefront, Method::kRebuild, Method::kAuto}) {
    std::mt19937 rng(17);
    HeuristicMap map(config(0.4, 0.1));
    map.setBandMethod(method);
    map.reset(Box3(Vec3(0, 0, 0), Vec3(2.4, 2.0, 1.2)));
    const auto& g = map.band().grid();
    const Vec3 sensor(1.25, 1.05, 0.65);
    std::uniform_int_distribution<int> ux(0, 23), uy(0, 19), uz(0, 11);
    std::vector<std::uint32_t> previous;
    for (int epoch = 0; epoch < 4; ++epoch) {
      std::vector<std::uint32_t> scene;
      for (const auto i : previous)
        if (rng() % 2) scene.push_back(i);
      for (int k = 0; k < 40; ++k) {
        const std::uint32_t i = g.index(ux(rng), uy(rng), uz(rng));
        if ((g.centre(i) - sensor).norm() > 0.3) scene.push_back(i);
      }
      SensorFrame f;
      f.T_W_S.translation() = sensor;
      for (const auto i : scene) f.points_W.push_back(g.centre(i));
      for (const auto i : previous)  // rays through what has gone, ending beyond range
        f.points_W.push_back(sensor + (g.centre(i) - sensor).normalized() * 12.0);
      for (int k = 0; k < 5; ++k) map.insertFrame(f);
      previous = scene;
      std::vector<Vec3i> occupied;
      for (std::uint32_t i = 0; i < g.size(); ++i)
        if (map.occupancyGrid().isOccupied(i)) occupied.push_back(g.coord(i));
      int wrong = 0;
      for (std::uint32_t i = 0; i < g.size(); ++i) {
        int best = INT_MAX;
        for (const Vec3i& o : occupied) best = std::min(best, (o - g.coord(i)).squaredNorm());
        const auto& c = map.band().cell(i);
        wrong += best <= map.band().bandSq() ? (!c.known() || c.sqDistance() != best) : c.known();
      }
      EXPECT_EQ(wrong, 0) << "method " << int(method) << " epoch " << epoch;
    }
  }
}

TEST(HeuristicMap, RefusesBadParameterCombinations) {
  ParamSet p = ParamSet::defaults(heuristicMapSchema(), "map 'heuristic_map'");
  EXPECT_NO_THROW(heuristicMapConfig(p));
  p.set("blend_width", 0.6);
  try {
    heuristicMapConfig(p);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("blend_width = 0.6 m"), std::string::npos) << m;
    EXPECT_NE(m.find("d_map = 0.5 m"), std::string::npos) << m;
    EXPECT_NE(m.find("set blend_width <= d_map"), std::string::npos) << m;
  }
  p = ParamSet::defaults(heuristicMapSchema(), "");
  p.set("inflation", 0.8);
  EXPECT_THROW(heuristicMapConfig(p), ConfigError);
  p = ParamSet::defaults(heuristicMapSchema(), "");
  p.set("resolution", 0.02);
  p.set("d_map", 3.0);
  p.set("blend_width", 0.1);
  EXPECT_THROW(heuristicMapConfig(p), ConfigError);  // 150 voxels do not fit 8-bit offsets
}

TEST(HeuristicMap, AtMostEightBytesPerVoxel) {
  EXPECT_LE(map_common::OccupancyGrid::kBytesPerVoxel + DistanceBand::kBytesPerVoxel, 8u);
  HeuristicMap map{HeuristicMapConfig{}};
  map.reset(Box3(Vec3(0, 0, 0), Vec3(10, 10, 3)));
  PointList pts;
  for (double z = 0.05; z < 3; z += 0.1) pts.emplace_back(5.05, 5.05, z);
  map.insertObstacles(pts);
  const MapStats s = map.stats();
  EXPECT_EQ(s.voxels, 100u * 100u * 30u);
  EXPECT_LE(double(s.memory_bytes) / double(s.voxels), 8.0);
}

}  // namespace
}  // namespace poiplan::heuristic_map

namespace poiplan::heuristic_map {
namespace {

/// nearestInBand() picks the nearest of the 8 corners' obstacles in float with SSE; this is the
/// straightforward version in double (the code before issue 23), to compare with.
struct BruteCorner {
  bool valid = false;
  double distance = 0.0;
  Vec3 obstacle{Vec3::Zero()};
};
BruteCorner bruteNearestInBand(const HeuristicMap& map, const Vec3& p) {
  const auto& g = map.band().grid();
  const Vec3 u = g.toVoxelUnits(p);
  const Vec3i& n = g.dims();
  BruteCorner out;
  if (!((u.array() >= 0.0).all() && (u.array() < n.cast<double>().array()).all())) return out;
  const auto corner = [](double v, int dim) {
    return std::clamp(int(v - 0.5), 0, std::max(dim - 2, 0));
  };
  const Vec3i c0(corner(u.x(), n.x()), corner(u.y(), n.y()), corner(u.z(), n.z()));
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_c = Vec3::Zero();
  for (int k = 0; k < 8; ++k) {
    const Vec3i kk((k & 1) * (n.x() > 1), ((k >> 1) & 1) * (n.y() > 1), (k >> 2) * (n.z() > 1));
    const Vec3i v = c0 + kk;
    const DistanceBand::Cell& cell = map.band().cell(g.index(v));
    if (!cell.known()) continue;
    const Vec3 c = (v + Vec3i(cell.dx, cell.dy, cell.dz)).cast<double>() + Vec3::Constant(0.5);
    const double sq = (u - c).squaredNorm();
    if (sq < best) {
      best = sq;
      best_c = c;
    }
  }
  const double d = std::sqrt(best) * g.resolution();
  if (!(d <= map.config().d_map + HeuristicMap::kBandEdgeTolerance)) return out;
  out.valid = true;
  out.distance = d;
  out.obstacle = g.origin() + best_c * g.resolution();
  return out;
}

TEST(HeuristicMap, BandQueryAgreesWithABruteForceOverTheEightCorners) {
  // Random obstacles in a rolling map whose window has moved (its indices wrap), queried at
  // random points, at voxel centres and on cell faces (where corners tie).
  HeuristicMapConfig c = config(0.5, 0.1);
  c.occupancy.rolling = true;
  c.occupancy.window_xy = 3.2;
  HeuristicMap map(c);
  map.reset(Box3(Vec3(0, 0, 0), Vec3(6.4, 6.4, 1.6)));
  map.moveWindow(Vec3i(8, 8, 0));
  map.moveWindow(Vec3i(8, -8, 0));
  ASSERT_TRUE(map.band().grid().wraps());
  const auto& g = map.band().grid();
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Vec3 lo = g.bounds().min(), extent = g.bounds().max() - lo;
  PointList obstacles;
  for (int k = 0; k < 60; ++k)
    obstacles.push_back(lo + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(extent));
  map.insertObstacles(obstacles);
  int compared = 0, valid = 0;
  for (int k = 0; k < 20000; ++k) {
    Vec3 p = lo + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(extent);
    if (k % 4 == 1) p = g.centre(g.coordOf(p));  // a voxel centre
    if (k % 4 == 2) p.x() = lo.x() + std::round((p.x() - lo.x()) / 0.1) * 0.1;  // a face
    const BruteCorner b = bruteNearestInBand(map, p);
    const DistanceResult r = map.longTermDistance(p);
    ASSERT_EQ(r.valid, b.valid) << p.transpose();
    ++compared;
    if (!b.valid) continue;
    ++valid;
    // The same distance; the obstacle may differ only between equidistant ones.
    EXPECT_NEAR(r.distance, b.distance, 1e-6) << p.transpose();
    const auto o = map.closestObstacle(p);
    ASSERT_TRUE(o);
    EXPECT_NEAR((p - *o).norm(), b.distance, 1e-6) << p.transpose();
    if ((*o - b.obstacle).norm() < 1e-9 && b.distance > 0.0) {
      EXPECT_LT((r.gradient - (p - b.obstacle) / b.distance).norm(), 1e-9) << p.transpose();
    }
  }
  EXPECT_EQ(compared, 20000);
  EXPECT_GT(valid, 2000);
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(a)) == 0; }

TEST(HeuristicMap, BandQueryIsThePlainLoopBitForBit) {
  // The query reads the corners four 8-byte loads at a time where they do not cross a moved
  // window's seam; elsewhere, and in grids one voxel thick along x, the plain loop. Both must
  // give the same bits: distance, gradient, validity and source, at random points, voxel
  // centres and faces (where corners tie and the first of them must win), in a fixed grid, in
  // windows whose indices wrap (the seam crosses the corners of some cells) and in thin grids.
  struct Case {
    Box3 box;
    Vec3i moves[2];
    bool rolling;
  };
  const Case cases[] = {
      {Box3(Vec3(0, 0, 0), Vec3(6.4, 6.4, 1.6)), {Vec3i::Zero(), Vec3i::Zero()}, false},
      {Box3(Vec3(0, 0, 0), Vec3(6.4, 6.4, 1.6)), {Vec3i(8, 8, 0), Vec3i(8, -8, 0)}, true},
      {Box3(Vec3(0, 0, 0), Vec3(6.4, 6.4, 1.6)), {Vec3i(-8, 16, 0), Vec3i(0, 0, 0)}, true},
      {Box3(Vec3(0, 0, 0), Vec3(0.1, 3.2, 1.6)), {Vec3i::Zero(), Vec3i::Zero()}, false},
      {Box3(Vec3(0, 0, 0), Vec3(3.2, 0.1, 0.1)), {Vec3i::Zero(), Vec3i::Zero()}, false},
  };
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (const Case& k : cases) {
    HeuristicMapConfig c = config(0.5, 0.1);
    c.occupancy.rolling = k.rolling;
    c.occupancy.window_xy = 3.2;
    HeuristicMap map(c);
    map.reset(k.box);
    for (const Vec3i& m : k.moves)
      if (m != Vec3i::Zero()) map.moveWindow(m);
    ASSERT_EQ(map.band().grid().wraps(), k.rolling);
    const auto& g = map.band().grid();
    const Vec3 lo = g.bounds().min(), extent = g.bounds().max() - lo;
    PointList obstacles;
    for (int i = 0; i < 80; ++i)
      obstacles.push_back(lo + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(extent));
    map.insertObstacles(obstacles);
    int valid = 0;
    for (int i = 0; i < 40000; ++i) {
      Vec3 p = lo + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(extent);
      if (i % 4 == 1) p = g.centre(g.coordOf(p));
      if (i % 4 == 2) p.y() = lo.y() + std::round((p.y() - lo.y()) / 0.1) * 0.1;
      if (i % 4 == 3) p.x() = lo.x() + std::round((p.x() - lo.x()) / 0.1) * 0.1;
      if (i % 97 == 0) p.z() = lo.z() - 0.01;  // outside
      const DistanceResult fast = map.longTermDistance(p),
                           plain = map.longTermDistanceByPlainLoop(p);
      ASSERT_EQ(fast.valid, plain.valid) << p.transpose();
      ASSERT_EQ(fast.source, plain.source) << p.transpose();
      ASSERT_TRUE(sameBits(fast.distance, plain.distance)) << p.transpose();
      for (int a = 0; a < 3; ++a)
        ASSERT_TRUE(sameBits(fast.gradient[a], plain.gradient[a])) << p.transpose();
      valid += fast.valid ? 1 : 0;
    }
    EXPECT_GT(valid, 2000);
  }
}

TEST(HeuristicMap, AMovedWindowEqualsAWindowBuiltAfreshWithTheSameFrames) {
  // A rolling window (32 x 32 x 16 voxels, rolling on all three axes) gets obstacles and
  // frames, moves, gets more, moves again; after each move every voxel's log-odds, band cell
  // and brick-index answer must equal those of a fixed map built from scratch over the new
  // window with the same inserts (the obstacles of voxels that have left a window since
  // dropped, as the window forgot them), and the band must equal a brute force over the
  // occupied voxels. Frames stay inside every window they will be compared in, so that their
  // rays are the same in both maps. Moves along x, y and z, both ways, diagonal, back over
  // the ground just left, and a jump beyond the window; the first window has already moved
  // (its indices wrap).
  struct Case {
    Vec3i start, s1, s2;
  };
  const std::vector<Case> cases = {
      {{16, 8, 0}, {8, 0, 0}, {-8, 0, 0}},      {{8, 8, 0}, {16, 0, 0}, {0, 8, 0}},
      {{32, 16, 8}, {-8, 8, 0}, {-16, -16, 0}}, {{0, 0, 0}, {0, 0, 8}, {8, 8, -8}},
      {{24, 8, 0}, {24, 0, 0}, {8, 0, 8}},      {{40, 16, 8}, {-40, 0, 0}, {8, 0, -8}}};
  HeuristicMapConfig c = config(0.5, 0.1);
  c.occupancy.rolling = true;
  c.occupancy.window_xy = 3.2;
  c.occupancy.window_z = 1.6;
  const Box3 world(Vec3(0, 0, 0), Vec3(9.6, 6.4, 3.2));
  std::mt19937 rng(41);
  int case_no = 0;
  for (const Case& k : cases) {
    const std::string where = "case " + std::to_string(case_no++);
    HeuristicMap rolling(c);
    rolling.reset(world);
    ASSERT_EQ(rolling.occupancyGrid().grid().dims(), Vec3i(32, 32, 16)) << where;
    rolling.moveWindow(k.start - rolling.occupancyGrid().grid().offset());
    ASSERT_TRUE(rolling.occupancyGrid().grid().wraps() || k.start == Vec3i::Zero()) << where;
    std::vector<Box3> windows = {rolling.bounds()};
    for (const Vec3i& s : {k.s1, k.s2}) {
      const Vec3 step = s.cast<double>() * 0.1;
      windows.push_back(Box3(windows.back().min() + step, windows.back().max() + step));
    }
    // One batch of inserts per window, replayed into the fresh maps.
    struct Batch {
      PointList obstacles;
      std::vector<SensorFrame> frames;
    };
    std::vector<Batch> batches;
    const auto randomBatch = [&](std::size_t w) {
      Batch b;
      const Box3& box = windows[w];
      std::uniform_real_distribution<double> u01(0.0, 1.0), ext(0.0, 0.3);
      for (int n = 0; n < 40; ++n) {
        const Vec3 lo = box.min() + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(box.sizes());
        const Vec3 e(ext(rng), ext(rng), ext(rng));
        for (double z = 0.0; z <= e.z(); z += 0.1)
          for (double y = 0.0; y <= e.y(); y += 0.1)
            for (double x = 0.0; x <= e.x(); x += 0.1) b.obstacles.push_back(lo + Vec3(x, y, z));
      }
      // Frames inside every window from this one to the last.
      Box3 common = box;
      for (std::size_t v = w; v < windows.size(); ++v) common = common.intersection(windows[v]);
      if (!common.isEmpty() && common.sizes().minCoeff() > 0.2) {
        const Box3 in(common.min() + Vec3::Constant(0.01), common.max() - Vec3::Constant(0.01));
        for (int f = 0; f < 3; ++f) {
          SensorFrame frame;
          frame.T_W_S.translation() = in.center();
          frame.max_range = f == 2 ? 0.6 : 10.0;
          for (int n = 0; n < 300; ++n)
            frame.points_W.push_back(in.min() +
                                     Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(in.sizes()));
          b.frames.push_back(frame);
        }
      }
      return b;
    };
    const auto insert = [](HeuristicMap& m, const Batch& b) {
      m.insertObstacles(b.obstacles);
      for (const SensorFrame& f : b.frames) m.insertFrame(f);
    };
    int framed = 0;
    for (std::size_t move = 1; move <= 2; ++move) {
      batches.push_back(randomBatch(move - 1));
      framed += int(batches.back().frames.size());
      insert(rolling, batches.back());
      rolling.moveWindow(move == 1 ? k.s1 : k.s2);
      const std::string at = where + ", move " + std::to_string(move);
      ASSERT_TRUE(rolling.bounds().isApprox(windows[move], 1e-9)) << at;
      const auto& g = rolling.occupancyGrid().grid();
      // The fresh map: a fixed grid over the window, the batches' obstacles that stayed in
      // every window since their insert, and the same frames.
      HeuristicMap fresh(config(0.5, 0.1));
      fresh.reset(rolling.bounds());
      const auto& fg = fresh.occupancyGrid().grid();
      ASSERT_EQ(fg.dims(), g.dims()) << at;
      for (std::size_t b = 0; b < batches.size(); ++b) {
        Batch kept;
        for (const Vec3& p : batches[b].obstacles) {
          bool stayed = true;
          for (std::size_t v = b; v <= move; ++v) stayed = stayed && windows[v].contains(p);
          if (stayed) kept.obstacles.push_back(p);
        }
        kept.frames = batches[b].frames;
        insert(fresh, kept);
      }
      std::vector<Vec3i> occupied;
      for (std::uint32_t i = 0; i < fg.size(); ++i)
        if (fresh.occupancyGrid().isOccupied(i)) occupied.push_back(fg.coord(i));
      // After the jump beyond the window nothing stays (and the counts below must say so).
      const Box3 overlap = windows[move].intersection(windows[move - 1]);
      const bool kept = !overlap.isEmpty() && overlap.sizes().minCoeff() > 0.0;
      if (kept) {
        ASSERT_GT(occupied.size(), 50u) << at;
      }
      EXPECT_EQ(rolling.stats().occupied_voxels, occupied.size()) << at;
      const auto& band = rolling.band();
      int wrong_voxels = 0, wrong_band = 0, wrong_brute = 0, wrong_bricks = 0, in_band = 0;
      std::uniform_real_distribution<double> radius(0.0, 2.0);
      for (int z = 0; z < g.dims().z(); ++z)
        for (int y = 0; y < g.dims().y(); ++y)
          for (int x = 0; x < g.dims().x(); ++x) {
            const Vec3i cv(x, y, z);
            const std::uint32_t i = g.index(cv), fi = fg.index(cv);
            ASSERT_LT((g.centre(i) - fg.centre(fi)).norm(), 1e-9) << at;
            const auto& ro = rolling.occupancyGrid();
            const auto& fo = fresh.occupancyGrid();
            wrong_voxels += ro.logOdds(i) != fo.logOdds(fi) || ro.occupancyAt(i) != fo.occupancyAt(fi);
            const auto& a = band.cell(i);
            const auto& f = fresh.band().cell(fi);
            wrong_band += a.known() != f.known() ||
                          (a.known() && a.sqDistance() != f.sqDistance()) ||
                          band.isObstacle(i) != fresh.band().isObstacle(fi);
            int best = INT_MAX;
            for (const Vec3i& o : occupied) best = std::min(best, (o - cv).squaredNorm());
            const bool expect_in = best <= band.bandSq();
            in_band += expect_in;
            bool ok = a.known() == expect_in && (!expect_in || a.sqDistance() == best);
            // The stored offset points at an occupied voxel of the window.
            if (ok && a.known()) {
              const Vec3i o = cv + Vec3i(a.dx, a.dy, a.dz);
              ok = g.contains(o) && ro.isOccupied(g.index(o));
            }
            wrong_brute += !ok;
            const Vec3 p = g.centre(i) + Vec3(0.013, -0.021, 0.017);
            const double r = radius(rng);
            const auto w0 = rolling.closestObstacleWithin(p, r);
            const auto w1 = fresh.closestObstacleWithin(p, r);
            wrong_bricks += bool(w0) != bool(w1) ||
                            (w0 && std::abs((*w0 - p).norm() - (*w1 - p).norm()) > 1e-9);
          }
      EXPECT_EQ(wrong_voxels, 0) << at;
      EXPECT_EQ(wrong_band, 0) << at;
      EXPECT_EQ(wrong_brute, 0) << at;
      EXPECT_EQ(wrong_bricks, 0) << at;
      if (kept) {
        EXPECT_GT(in_band, 500) << at;
      }
    }
    EXPECT_GT(framed, 0) << where;
  }
}

}  // namespace
}  // namespace poiplan::heuristic_map
