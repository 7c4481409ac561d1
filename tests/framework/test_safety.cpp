#include <gtest/gtest.h>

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
