// The ESDF map's local recomputation against a whole-map transform and brute force.
#include <gtest/gtest.h>

#include <random>

#include "esdf_map.hpp"
#include "poiplan/error.hpp"

namespace poiplan::esdf_map {
namespace {

EsdfMapConfig config(double d_map) {
  EsdfMapConfig c;
  c.d_map = d_map;
  return c;
}

PointList randomBoxes(std::mt19937& rng, const Box3& bounds, int boxes) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointList pts;
  for (int b = 0; b < boxes; ++b) {
    const Vec3 lo =
        bounds.min() + (bounds.max() - bounds.min()).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
    for (double x = 0; x < 0.25; x += 0.1)
      for (double y = 0; y < 0.35; y += 0.1)
        for (double z = 0; z < 0.15; z += 0.1)
          if (bounds.contains(lo + Vec3(x, y, z))) pts.push_back(lo + Vec3(x, y, z));
  }
  return pts;
}

/// Brute-force distance from every voxel centre to the occupied centres, capped.
std::vector<double> truth(const EsdfMap& m, double cap) {
  const auto& g = m.occupancyGrid().grid();
  std::vector<Vec3> occ;
  for (std::uint32_t i = 0; i < g.size(); ++i)
    if (m.occupancyGrid().isOccupied(i)) occ.push_back(g.centre(i));
  std::vector<double> d(g.size(), cap);
  for (std::uint32_t i = 0; i < g.size(); ++i)
    for (const Vec3& o : occ) d[i] = std::min(d[i], (g.centre(i) - o).norm());
  return d;
}

TEST(EsdfMap, LocalRecomputationEqualsTheWholeTransform) {
  const Box3 bounds(Vec3(0, 0, 0), Vec3(3.2, 2.4, 1.2));
  for (const double d_map : {0.5, 0.0}) {
    std::mt19937 rng(3);
    EsdfMap m(config(d_map));
    m.reset(bounds);
    for (int batch = 0; batch < 4; ++batch) {
      m.insertObstacles(randomBoxes(rng, bounds, 3));
      // Clear a slab with rays so that the batch also frees voxels.
      SensorFrame f;
      f.T_W_S.translation() = Vec3(0.05, 0.05 + 0.6 * batch, 0.55);
      for (int k = 0; k < 5; ++k) f.points_W.emplace_back(3.15, 0.05 + 0.6 * batch, 0.55);
      for (int k = 0; k < 4; ++k) m.insertFrame(f);
      const double cap = d_map > 0 ? d_map : INFINITY;
      const auto expect = truth(m, cap);
      const auto& g = m.occupancyGrid().grid();
      for (std::uint32_t i = 0; i < g.size(); ++i)
        ASSERT_NEAR(m.voxelDistance(i), expect[i], 1e-5)
            << "d_map " << d_map << " batch " << batch << " voxel " << i;
    }
    if (d_map > 0) {
      EXPECT_LT(m.lastRecomputedVoxels(), m.occupancyGrid().grid().size() * 2);
    }
  }
}

TEST(EsdfMap, InterpolatesWithItsGradient) {
  EsdfMap m(config(1.0));
  m.reset(Box3(Vec3(0, 0, 0), Vec3(2, 2, 2)));
  m.insertObstacles({Vec3(1.05, 1.05, 1.05)});
  const Vec3 p(1.08, 1.43, 1.12);  // off the cell faces: there the gradient jumps
  const DistanceResult r = m.distance(p);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.source, DistanceSource::kField);
  EXPECT_NEAR(r.distance, (p - Vec3(1.05, 1.05, 1.05)).norm(), 0.05);
  const double h = 1e-6;
  for (int a = 0; a < 3; ++a) {
    const Vec3 e = Vec3::Unit(a) * h;
    EXPECT_NEAR(r.gradient[a], (m.distance(p + e).distance - m.distance(p - e).distance) / (2 * h),
                1e-5);
  }
  // Beyond the truncation: d_map, flat.
  const DistanceResult far = m.distance(Vec3(0.15, 0.15, 1.95));
  EXPECT_TRUE(far.valid);
  EXPECT_NEAR(far.distance, 1.0, 1e-6);
  EXPECT_EQ(far.gradient, Vec3::Zero());
  EXPECT_DOUBLE_EQ(m.bandWidth(), 1.0);
  EXPECT_EQ(*m.closestObstacle(p), Vec3(1.05, 1.05, 1.05));
  EXPECT_FALSE(m.closestObstacle(Vec3(0.15, 0.15, 1.95)));
}

TEST(EsdfMap, UntruncatedWithoutObstaclesKnowsNothing) {
  EsdfMap m(config(0.0));
  m.reset(Box3(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  EXPECT_FALSE(m.distance(Vec3(0.5, 0.5, 0.5)).valid);
  EXPECT_TRUE(std::isinf(m.bandWidth()));
}

TEST(EsdfMap, RefusesInflationTheTruncationCannotShow) {
  ParamSet p = ParamSet::defaults(esdfMapSchema(), "");
  EXPECT_NO_THROW(esdfMapConfig(p));
  p.set("inflation", 1.0);
  try {
    esdfMapConfig(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("inflation = 1 m"), std::string::npos) << e.what();
  }
  p.set("d_map", 0.0);
  EXPECT_NO_THROW(esdfMapConfig(p));
}

}  // namespace
}  // namespace poiplan::esdf_map
