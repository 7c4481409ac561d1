#include <gtest/gtest.h>

#include "poiplan/search_common/clearance.hpp"
#include "poiplan/search_common/poi_recorder.hpp"
#include "reference_map.hpp"

namespace poiplan::search {
namespace {

using test::ReferenceMap;

TEST(PoiRecorder, RecordsEachClosestVoxelOnceAndOnlyInsideTheBand) {
  ReferenceMap map({0.1, 0.5, 0.0});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(4, 4, 2)));
  map.insertObstacles({Vec3(2.05, 2.05, 1.05), Vec3(2.05, 2.15, 1.05)});
  PoiRecorder rec(map);
  EXPECT_FALSE(rec.recordNear(Vec3(0.5, 0.5, 0.5)));  // outside the band
  EXPECT_TRUE(rec.recordNear(Vec3(2.05, 1.75, 1.05)));
  EXPECT_FALSE(rec.recordNear(Vec3(2.05, 1.75, 1.05)));
  EXPECT_FALSE(rec.recordNear(Vec3(2.0, 1.8, 1.0)));  // same closest voxel
  EXPECT_TRUE(rec.recordNear(Vec3(2.05, 2.45, 1.05)));
  ASSERT_EQ(rec.size(), 2u);
  EXPECT_LT((rec.pois()[0] - Vec3(2.05, 2.05, 1.05)).norm(), 1e-9);
  EXPECT_LT((rec.pois()[1] - Vec3(2.05, 2.15, 1.05)).norm(), 1e-9);
}

TEST(ClearanceChecker, FreeMeansBoundsOccupancyAndDSear) {
  ReferenceMap map({0.1, 0.5, 0.15});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(4, 4, 2)));
  map.insertObstacles({Vec3(2.05, 2.05, 1.05)});
  const ClearanceChecker none(map, 0.0), some(map, 0.3), huge(map, 3.0);
  EXPECT_FALSE(none.isFree(Vec3(-0.1, 1, 1)));
  EXPECT_FALSE(none.isFree(Vec3(2.05, 2.05, 1.05)));
  EXPECT_FALSE(none.isFree(Vec3(2.15, 2.05, 1.05)));  // inflated
  EXPECT_TRUE(none.isFree(Vec3(2.25, 2.05, 1.05)));
  EXPECT_FALSE(some.isFree(Vec3(2.25, 2.05, 1.05)));
  EXPECT_TRUE(some.isFree(Vec3(2.35, 2.05, 1.05)));
  EXPECT_TRUE(some.isFree(Vec3(3.5, 3.5, 1.5)));  // beyond the band: free
  // d_sear beyond the band is clamped to it.
  EXPECT_DOUBLE_EQ(huge.dSear(), 0.5);
  PoiRecorder rec(map);
  EXPECT_FALSE(some.isSegmentFree(Vec3(1.0, 2.05, 1.05), Vec3(3.0, 2.05, 1.05), &rec));
  EXPECT_EQ(rec.size(), 1u);
}

}  // namespace
}  // namespace poiplan::search
