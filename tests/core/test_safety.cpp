#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <random>

#include "poiplan/safety.hpp"
#include "test_support.hpp"

using namespace poiplan;

namespace {
PluginPtr<Map> mapWithVoxelAt(PluginRegistry& registry, const Vec3& p) {
  const auto& info = registry.find(PluginKind::kMap, "test_map");
  auto map = registry.makeMap("test_map", ParamSet::defaults(info.descriptor.schema, "m"), {});
  map->reset(Box3(Vec3(-5, -5, 0), Vec3(5, 5, 3)));
  map->insertObstacles({p});
  return map;
}
PolyTrajectory line(const Vec3& a, const Vec3& b, double T) {
  PolyTrajectory t;
  t.append(PolySegment::minimumJerk(State{a}, State{b}, T));
  return t;
}
}  // namespace

TEST(Safety, DetectsSampleInsideObstacle) {
  auto registry = test::testRegistry();
  auto map = mapWithVoxelAt(*registry, Vec3(0.05, 0.05, 1.05));
  Vehicle v;
  v.radius = 0.0;
  const auto r = checkSafety(line(Vec3(-2, 0.05, 1.05), Vec3(2, 0.05, 1.05), 4.0), *map, v);
  EXPECT_FALSE(r.collision_free);
  EXPECT_NE(r.reason.find("inflated occupancy"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.first_unsafe_p.x(), 0.0, 0.06);  // entering the voxel [0, 0.1]
}

TEST(Safety, BodySweepAgainstGroundTruthGeometry) {
  auto registry = test::testRegistry();
  // Voxel [0, 0.1]^2 x [1, 1.1]; the path runs along x at y = 0.05 + offset.
  auto map = mapWithVoxelAt(*registry, Vec3(0.05, 0.05, 1.05));
  Vehicle v;
  v.radius = 0.15;
  // Gap between the body and the voxel face: offset - 0.05 - 0.15.
  const auto near = checkSafety(line(Vec3(-2, 0.05 + 0.17, 1.05), Vec3(2, 0.22, 1.05), 4.0), *map, v);
  EXPECT_FALSE(near.collision_free) << "0.03 m of overlap must be found";
  EXPECT_NE(near.reason.find("vehicle body"), std::string::npos) << near.reason;
  const auto far = checkSafety(line(Vec3(-2, 0.05 + 0.23, 1.05), Vec3(2, 0.28, 1.05), 4.0), *map, v);
  EXPECT_TRUE(far.collision_free) << far.reason;
  SafetyOptions no_body;
  no_body.check_body = false;
  EXPECT_TRUE(checkSafety(line(Vec3(-2, 0.22, 1.05), Vec3(2, 0.22, 1.05), 4.0), *map, v, no_body)
                  .collision_free);
}

TEST(Safety, DynamicLimitsAndLeavingTheMap) {
  auto registry = test::testRegistry();
  auto map = mapWithVoxelAt(*registry, Vec3(4, 4, 2));
  Vehicle v;  // 3 m/s, 2 m/s^2
  // Minimum-jerk rest to rest over 4 m in 1 s: peak speed 7.5 m/s.
  const auto fast = checkSafety(line(Vec3(-2, 0, 1), Vec3(2, 0, 1), 1.0), *map, v);
  EXPECT_TRUE(fast.collision_free);
  EXPECT_FALSE(fast.dynamics_ok);
  EXPECT_NEAR(fast.max_speed, 7.5, 0.01);
  const auto slow = checkSafety(line(Vec3(-2, 0, 1), Vec3(2, 0, 1), 4.0), *map, v);
  EXPECT_TRUE(slow.safe()) << slow.reason;
  const auto out = checkSafety(line(Vec3(0, 0, 1), Vec3(0, 0, 6), 10.0), *map, v);
  EXPECT_NE(out.reason.find("leaves the map"), std::string::npos);
}

// ---------------------------------------------------------------- segmentBoxDistance ---

namespace {

/// Distance from p to the box [lo, hi].
double pointBoxDistance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
}

/// FCL's verdict on a capsule of radius r around a-b against the box [lo, hi].
bool fclCapsuleTouchesBox(const Vec3& a, const Vec3& b, double r, const Vec3& lo, const Vec3& hi) {
  const Vec3 d = b - a;
  const double len = d.norm();
  fcl::Transform3d capsule_tf = fcl::Transform3d::Identity();
  capsule_tf.translation() = 0.5 * (a + b);
  if (len > 1e-12)
    capsule_tf.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), d / len).toRotationMatrix();
  fcl::CollisionObjectd capsule(std::make_shared<fcl::Capsuled>(r, len), capsule_tf);
  const Vec3 size = hi - lo;
  fcl::Transform3d box_tf = fcl::Transform3d::Identity();
  box_tf.translation() = 0.5 * (lo + hi);
  fcl::CollisionObjectd box(std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()), box_tf);
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(&capsule, &box, request, result) > 0;
}

}  // namespace

TEST(SegmentBoxDistance, MatchesDenseSamplingAlongTheSegment) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), half(0.02, 0.6);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 a(u(rng), u(rng), u(rng)), b = trial % 10 == 0 ? a : Vec3(u(rng), u(rng), u(rng));
    const Vec3 c(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)), h(half(rng), half(rng), half(rng));
    const double exact = segmentBoxDistance(a, b, c - h, c + h);
    double sampled = std::numeric_limits<double>::infinity();
    const int n = 4000;
    for (int i = 0; i <= n; ++i)
      sampled = std::min(sampled, pointBoxDistance(a + (b - a) * (double(i) / n), c - h, c + h));
    // The exact minimum is never above a sample, and the samples (spaced |b - a| / n, the
    // distance 1-Lipschitz along the segment) come within half a spacing of it.
    EXPECT_LE(exact, sampled + 1e-12) << "trial " << trial;
    EXPECT_GE(exact, sampled - 0.5 * (b - a).norm() / n - 1e-12) << "trial " << trial;
  }
}

TEST(SegmentBoxDistance, AgreesWithFclCapsuleBoxCollision) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), half(0.02, 0.3), radius(0.01, 0.4);
  int touching = 0, apart = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const Vec3 c(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)), h(half(rng), half(rng), half(rng));
    const double r = radius(rng);
    const double gap = segmentBoxDistance(a, b, c - h, c + h) - r;
    if (std::abs(gap) < 1e-4) continue;  // grazing: FCL's GJK tolerance decides
    const bool ours = gap <= 0.0;
    EXPECT_EQ(ours, fclCapsuleTouchesBox(a, b, r, c - h, c + h))
        << "trial " << trial << ": gap " << gap;
    (ours ? touching : apart)++;
  }
  // Both verdicts occur often enough for the comparison to mean something.
  EXPECT_GT(touching, 300);
  EXPECT_GT(apart, 300);
}

// The body check reads the map's distance only where a ball of proven clearance around the last
// read ends (safety.cpp, BodyClearance). Against a brute force that sweeps the capsule of every
// pair of consecutive samples against every occupied voxel's box: the same verdict and the same
// first unsafe sample, on random curves through random voxels.
TEST(Safety, BodyCheckAgreesWithABruteForceSweepOfEverySample) {
  auto registry = test::testRegistry();
  const auto& info = registry->find(PluginKind::kMap, "test_map");
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vehicle v;
  v.radius = 0.15;
  v.max_vel = 2.0;
  std::size_t unsafe = 0, safe = 0;
  for (int trial = 0; trial < 60; ++trial) {
    auto map = registry->makeMap("test_map", ParamSet::defaults(info.descriptor.schema, "m"), {});
    map->reset(Box3(Vec3(-5, -5, 0), Vec3(5, 5, 3)));
    PointList voxels;
    for (int k = 0; k < 25; ++k) {
      const Vec3 p(2.0 * u(rng), 1.5 * u(rng), 1.5 + 0.6 * u(rng));
      voxels.push_back(map->voxelCenter(p));
    }
    map->insertObstacles(voxels);
    State a, b, c;
    a.p = Vec3(-3.0, 1.2 * u(rng), 1.5 + 0.5 * u(rng));
    b.p = Vec3(0.3 * u(rng), 1.2 * u(rng), 1.5 + 0.5 * u(rng));
    b.v = Vec3(1.5, 0.5 * u(rng), 0.0);
    c.p = Vec3(3.0, 1.2 * u(rng), 1.5 + 0.5 * u(rng));
    const PolyTrajectory traj({PolySegment::minimumJerk(a, b, 2.5), PolySegment::minimumJerk(b, c, 2.5)});
    const SafetyReport report = checkSafety(traj, *map, v);
    // The reference, at the check's own sampling.
    const double dt = std::min(0.01, 0.25 * map->resolution() / v.max_vel);
    const auto s = traj.sampleEvery(dt);
    const Vec3 half = Vec3::Constant(0.5 * map->resolution());
    double first = -1.0;
    for (std::size_t i = 0; i < s.size() && first < 0.0; ++i) {
      if (map->isInflatedOccupied(s[i].p)) first = s[i].t;
      for (std::size_t k = 0; i + 1 < s.size() && k < voxels.size() && first < 0.0; ++k)
        if (segmentBoxDistance(s[i].p, s[i + 1].p, voxels[k] - half, voxels[k] + half) <= v.radius)
          first = s[i].t;
    }
    ASSERT_EQ(report.collision_free, first < 0.0) << "trial " << trial << ": " << report.reason;
    if (first >= 0.0) {
      EXPECT_DOUBLE_EQ(report.first_unsafe_t, first) << "trial " << trial;
      ++unsafe;
    } else {
      ++safe;
    }
  }
  // Both verdicts occur, so the comparison means something.
  EXPECT_GT(unsafe, 5u);
  EXPECT_GT(safe, 5u);
}
