#include <gtest/gtest.h>

#include "jps_rules.hpp"

namespace poiplan::grid_search {
namespace {

TEST(JpsRules, NaturalNeighboursAreTheSubDirections) {
  const Directions& dirs = Directions::get();
  for (int d = 0; d < 26; ++d) {
    const Vec3i D = dirs.offset[d];
    const auto& rules = jpsRules()[static_cast<std::size_t>(d)];
    // Natural: every non-zero offset whose components are a subset of D's with the same signs.
    std::vector<int> expected;
    for (int n = 0; n < 26; ++n) {
      const Vec3i N = dirs.offset[n];
      bool sub = true;
      for (int i = 0; i < 3; ++i) sub &= N[i] == 0 || N[i] == D[i];
      if (sub) expected.push_back(n);
    }
    EXPECT_EQ(rules.natural, expected) << "direction " << D.transpose();
    EXPECT_EQ(rules.sub_directions.size(), expected.size() - 1);
  }
}

TEST(JpsRules, StraightMovesHaveTheClassicForcedNeighbours) {
  const Directions& dirs = Directions::get();
  const int d = Directions::indexOf(Vec3i(1, 0, 0));
  const auto& rules = jpsRules()[static_cast<std::size_t>(d)];
  // One forced candidate per cell around the axis: o + d, blocked exactly by the cell o.
  ASSERT_EQ(rules.forced.size(), 8u);
  for (const auto& f : rules.forced) {
    const Vec3i N = dirs.offset[f.direction];
    EXPECT_EQ(N.x(), 1);
    ASSERT_EQ(f.blockers.size(), 1u) << N.transpose();
    EXPECT_EQ(f.blockers[0][1], -1);
    EXPECT_EQ(dirs.offset[f.blockers[0][0]], Vec3i(0, N.y(), N.z()));
  }
}

}  // namespace
}  // namespace poiplan::grid_search
