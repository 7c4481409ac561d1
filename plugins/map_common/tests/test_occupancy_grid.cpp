// Log-odds updates, raycasting rules and the reported state changes.
#include <gtest/gtest.h>

#include <cmath>

#include "occupancy_grid.hpp"
#include "poiplan/error.hpp"

namespace poiplan::map_common {
namespace {

SensorFrame frameFrom(const Vec3& origin, PointList points, double max_range = 5.0) {
  SensorFrame f;
  f.T_W_S.translation() = origin;
  f.points_W = std::move(points);
  f.max_range = max_range;
  return f;
}

class OccupancyGridTest : public ::testing::Test {
 protected:
  OccupancyGridTest() : grid_(OccupancyConfig{}) {
    grid_.reset(Box3(Vec3(0, 0, 0), Vec3(4, 2, 1)));
  }
  std::uint32_t at(const Vec3& p) const { return grid_.grid().indexOf(p); }
  OccupancyGrid grid_;
  OccupancyChanges changes_;
};

TEST_F(OccupancyGridTest, TwoHitsMakeAVoxelOccupiedAndRaysFreeSpace) {
  const Vec3 o(0.25, 0.25, 0.55), hit(3.05, 1.45, 0.35);
  const SensorFrame f = frameFrom(o, {hit});
  grid_.insertFrame(f, &changes_);
  EXPECT_EQ(grid_.occupancyAt(at(hit)), Occupancy::kFree);  // one hit: 0.7 < p_occupied
  EXPECT_TRUE(changes_.occupied.empty());
  grid_.insertFrame(f, &changes_);
  EXPECT_EQ(grid_.occupancyAt(at(hit)), Occupancy::kOccupied);
  ASSERT_EQ(changes_.occupied.size(), 1u);
  EXPECT_EQ(changes_.occupied[0], at(hit));
  for (double t = 0.0; t < 0.95; t += 0.01)
    EXPECT_EQ(grid_.occupancy(o + t * (hit - o)), Occupancy::kFree) << t;
  EXPECT_EQ(grid_.occupancy(Vec3(3.5, 0.2, 0.9)), Occupancy::kUnknown);
  EXPECT_EQ(grid_.occupancy(Vec3(4.5, 0.2, 0.9)), Occupancy::kOutOfBounds);
  EXPECT_EQ(grid_.occupiedCount(), 1u);
}

TEST_F(OccupancyGridTest, FourMissesClearAKnownObstacle) {
  const Vec3 obstacle(2.05, 1.05, 0.55);
  grid_.insertObstacles({obstacle}, &changes_);
  ASSERT_EQ(changes_.occupied.size(), 1u);
  changes_.clear();
  // Rays through the obstacle to a point behind it.
  const SensorFrame f = frameFrom(Vec3(0.55, 1.05, 0.55), {Vec3(3.55, 1.05, 0.55)});
  for (int k = 1; k <= 3; ++k) {
    grid_.insertFrame(f, &changes_);
    EXPECT_EQ(grid_.occupancyAt(at(obstacle)), Occupancy::kOccupied) << k << " misses";
  }
  grid_.insertFrame(f, &changes_);
  EXPECT_EQ(grid_.occupancyAt(at(obstacle)), Occupancy::kFree);
  ASSERT_EQ(changes_.freed.size(), 1u);
  EXPECT_EQ(changes_.freed[0], at(obstacle));
  EXPECT_EQ(grid_.occupiedCount(), 1u);  // the end point, hit four times
}

TEST_F(OccupancyGridTest, OneUpdatePerVoxelPerFrameAndHitsWin) {
  // Rays of different lengths along the same line, and one ending on the others' path.
  const Vec3 o(0.05, 0.05, 0.05);
  PointList pts;
  for (int k = 0; k < 5; ++k) pts.emplace_back(1.05 + 0.2 * k, 0.05, 0.05);
  pts.emplace_back(0.55, 0.05, 0.05);
  grid_.insertFrame(frameFrom(o, pts), &changes_);
  const double miss = std::log(0.35 / 0.65), hit = std::log(0.7 / 0.3);
  EXPECT_NEAR(grid_.logOdds(at(Vec3(0.35, 0.05, 0.05))), miss, 1e-3);
  EXPECT_NEAR(grid_.logOdds(at(Vec3(0.55, 0.05, 0.05))), hit, 1e-3);
  EXPECT_NEAR(grid_.logOdds(at(Vec3(1.05, 0.05, 0.05))), hit, 1e-3);
}

TEST_F(OccupancyGridTest, PointsBeyondRangeAreFreeSpaceAtMaxRange) {
  const Vec3 o(0.05, 0.55, 0.55);
  grid_.insertFrame(frameFrom(o, {Vec3(3.95, 0.55, 0.55)}, 2.0), &changes_);
  grid_.insertFrame(frameFrom(o, {Vec3(3.95, 0.55, 0.55)}, 2.0), &changes_);
  EXPECT_EQ(grid_.occupancy(Vec3(3.95, 0.55, 0.55)), Occupancy::kUnknown);
  EXPECT_EQ(grid_.occupancy(Vec3(2.0, 0.55, 0.55)), Occupancy::kFree);
  EXPECT_EQ(grid_.occupancy(Vec3(2.15, 0.55, 0.55)), Occupancy::kUnknown);
  EXPECT_TRUE(changes_.empty());
}

TEST_F(OccupancyGridTest, SensorOutsideTheGridAndJunkPointsAreHandled) {
  const double nan = std::nan("");
  grid_.insertFrame(frameFrom(Vec3(-1.0, 0.55, 0.55),
                              {Vec3(1.05, 0.55, 0.55), Vec3(nan, 0, 0), Vec3(-1.0, 0.55, 0.55)}),
                    &changes_);
  EXPECT_EQ(grid_.occupancy(Vec3(0.05, 0.55, 0.55)), Occupancy::kFree);
  EXPECT_EQ(grid_.occupancy(Vec3(0.95, 0.55, 0.55)), Occupancy::kFree);
  grid_.insertObstacles({Vec3(nan, 1, 1), Vec3(10, 10, 10)}, &changes_);
  EXPECT_TRUE(changes_.empty());
  OccupancyGrid unset{OccupancyConfig{}};
  unset.insertFrame(frameFrom(Vec3::Zero(), {Vec3::Ones()}), &changes_);
  EXPECT_EQ(unset.occupancy(Vec3::Zero()), Occupancy::kOutOfBounds);
}

TEST(OccupancyConfig, RefusesInconsistentProbabilities) {
  OccupancyConfig c;
  c.p_occupied = 0.98;
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("p_occupied = 0.98"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("clamp_max = 0.97"), std::string::npos) << e.what();
  }
  c = OccupancyConfig{};
  c.p_hit = 0.4;
  EXPECT_THROW(c.validate(), ConfigError);
  c = OccupancyConfig{};
  c.p_miss = 0.6;
  EXPECT_THROW(c.validate(), ConfigError);
  EXPECT_NO_THROW(OccupancyConfig{}.validate());
}

}  // namespace
}  // namespace poiplan::map_common
