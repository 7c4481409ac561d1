#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "poiplan/sim/ground_truth.hpp"
#include "poiplan/map.hpp"
#include "test_support.hpp"

using namespace poiplan;
using namespace poiplan::sim;

namespace {

PointList randomPoints(std::size_t n, unsigned seed, double half_extent) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half_extent, half_extent);
  PointList out;
  for (std::size_t i = 0; i < n; ++i) out.emplace_back(u(rng), u(rng), u(rng));
  return out;
}

double bruteForce(const PointList& points, const Vec3& q, std::size_t* index = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = (points[i] - q).norm();
    if (d < best) {
      best = d;
      if (index) *index = i;
    }
  }
  return best;
}

/// A map whose estimate is the truth shifted by `offset` and with its gradient turned
/// about z by `angle`; invalid farther than `band` from the obstacles.
class SkewedMap final : public Map {
 public:
  SkewedMap(const GroundTruth& truth, double offset, double angle, double band)
      : truth_(truth), offset_(offset), angle_(angle), band_(band) {}
  void reset(const Box3& b) override { bounds_ = b; }
  void insertFrame(const SensorFrame&) override {}
  void insertObstacles(const PointList&) override {}
  Occupancy occupancy(const Vec3&) const override { return Occupancy::kUnknown; }
  bool isInflatedOccupied(const Vec3&) const override { return false; }
  DistanceResult distance(const Vec3& p) const override {
    const NearestObstacle n = truth_.nearest(p);
    DistanceResult r;
    if (n.distance > band_) return r;
    r.valid = true;
    r.distance = n.distance + offset_;
    r.gradient = Eigen::AngleAxisd(angle_, Vec3::UnitZ()) * n.gradient;
    r.source = DistanceSource::kField;
    return r;
  }
  std::optional<Vec3> closestObstacle(const Vec3&) const override { return std::nullopt; }
  double resolution() const override { return 0.1; }
  Box3 bounds() const override { return bounds_; }
  double bandWidth() const override { return band_; }
  MapStats stats() const override { return {}; }

 private:
  const GroundTruth& truth_;
  double offset_, angle_, band_;
  Box3 bounds_;
};

}  // namespace

TEST(GroundTruth, DistanceEqualsBruteForceOnRandomQueries) {
  const PointList points = randomPoints(4000, 1, 5.0);
  const GroundTruth truth(points);
  ASSERT_EQ(truth.size(), points.size());
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-7.0, 7.0);
  for (int i = 0; i < 500; ++i) {
    const Vec3 q(u(rng), u(rng), u(rng));
    std::size_t want_index = 0;
    const double want = bruteForce(points, q, &want_index);
    const NearestObstacle got = truth.nearest(q);
    ASSERT_DOUBLE_EQ(got.distance, want) << q.transpose();
    EXPECT_DOUBLE_EQ((points[got.index] - q).norm(), want);
    EXPECT_EQ(got.point, points[got.index]);
    EXPECT_NEAR(got.gradient.norm(), 1.0, 1e-12);
    EXPECT_LT((got.gradient - (q - points[want_index]) / want).norm(), 1e-9);
  }
}

TEST(GroundTruth, GradientMatchesFiniteDifferences) {
  const PointList points = randomPoints(300, 3, 3.0);
  const GroundTruth truth(points);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  const double h = 1e-6;
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    const Vec3 q(u(rng), u(rng), u(rng));
    Vec3 fd;
    bool same_nearest = true;  // away from Voronoi boundaries, where d is not differentiable
    const std::size_t idx = truth.nearest(q).index;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = Vec3::Unit(k) * h;
      same_nearest = same_nearest && truth.nearest(q + e).index == idx && truth.nearest(q - e).index == idx;
      fd[k] = (truth.distance(q + e) - truth.distance(q - e)) / (2 * h);
    }
    if (!same_nearest) continue;
    ++checked;
    EXPECT_LT((fd - truth.gradient(q)).norm(), 1e-6);
  }
  EXPECT_GT(checked, 150);
}

TEST(GroundTruth, EmptyAndMoved) {
  const GroundTruth empty(PointList{});
  EXPECT_TRUE(std::isinf(empty.distance(Vec3(1, 2, 3))));
  EXPECT_EQ(empty.gradient(Vec3(1, 2, 3)), Vec3::Zero());

  GroundTruth a(PointList{Vec3(0, 0, 0), Vec3(10, 0, 0)});
  GroundTruth b(std::move(a));  // the tree follows its points
  EXPECT_DOUBLE_EQ(b.distance(Vec3(9, 0, 0)), 1.0);
  GroundTruth c(PointList{Vec3(5, 5, 5)});
  c = std::move(b);
  EXPECT_DOUBLE_EQ(c.distance(Vec3(1, 0, 0)), 1.0);
  EXPECT_EQ(c.gradient(Vec3(0, 0, 0)), Vec3::Zero());  // at a point: undefined, zero
}

TEST(FieldErrors, Equations14And15) {
  EXPECT_DOUBLE_EQ(distanceError(1.5, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(distanceError(0.7, 1.0), 0.3);
  EXPECT_NEAR(*gradientError(Vec3(1, 0, 0), Vec3(2, 0, 0)), 0.0, 1e-15);
  EXPECT_NEAR(*gradientError(Vec3(1, 0, 0), Vec3(0, 3, 0)), 1.0, 1e-15);
  EXPECT_NEAR(*gradientError(Vec3(1, 0, 0), Vec3(-1, 0, 0)), 2.0, 1e-15);
  EXPECT_NEAR(*gradientError(Vec3(1, 1, 0), Vec3(1, 0, 0)), 1.0 - std::sqrt(0.5), 1e-15);
  EXPECT_FALSE(gradientError(Vec3::Zero(), Vec3(1, 0, 0)).has_value());

  const GroundTruth truth(randomPoints(200, 7, 2.0));
  const SkewedMap map(truth, 0.25, M_PI / 3, 1.0);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  int valid = 0, invalid = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 q(u(rng), u(rng), u(rng));
    const FieldError e = fieldError(map, truth, q);
    if (truth.distance(q) > 1.0) {
      EXPECT_FALSE(e.e_d.has_value());
      EXPECT_FALSE(e.e_g.has_value());
      ++invalid;
      continue;
    }
    ++valid;
    ASSERT_TRUE(e.e_d.has_value());
    EXPECT_NEAR(*e.e_d, 0.25, 1e-12);
    // Turning by 60 degrees about z: 1 - cos(60) times the horizontal share of the gradient.
    const Vec3 g = truth.gradient(q);
    const double horizontal = g.head<2>().squaredNorm();
    ASSERT_TRUE(e.e_g.has_value());
    EXPECT_NEAR(*e.e_g, (1.0 - std::cos(M_PI / 3)) * horizontal, 1e-9);
  }
  EXPECT_GT(valid, 20);
  EXPECT_GT(invalid, 5);
}

TEST(FieldErrors, ZeroAgainstAnExactMap) {
  // The brute-force test map measures to the centres of occupied voxels; given
  // voxel centres as obstacles, it is exact and both errors vanish.
  auto registry = test::testRegistry();
  const auto& info = registry->find(PluginKind::kMap, "test_map");
  auto map = registry->makeMap("test_map", ParamSet::defaults(info.descriptor.schema, "m"), {});
  map->reset(Box3(Vec3(-2, -2, -2), Vec3(2, 2, 2)));
  const PointList centres{Vec3(0.05, 0.05, 0.05), Vec3(1.05, -0.55, 0.35), Vec3(-1.25, 0.85, -0.65)};
  map->insertObstacles(centres);
  const GroundTruth truth(centres);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 q(u(rng), u(rng), u(rng));
    const FieldError e = fieldError(*map, truth, q);
    ASSERT_TRUE(e.e_d && e.e_g);
    EXPECT_LT(*e.e_d, 1e-12);
    EXPECT_LT(*e.e_g, 1e-12);
  }
}
