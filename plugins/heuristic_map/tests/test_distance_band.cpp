// The incremental band against brute force and against a rebuild from scratch.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <random>
#include <set>
#include <vector>

#include "distance_band.hpp"
#include "poiplan/error.hpp"

namespace poiplan::heuristic_map {
namespace {

/// Squared voxel distance from every voxel to the nearest obstacle, or INT_MAX.
std::vector<int> bruteForce(const VoxelGrid& g, const std::set<std::uint32_t>& obstacles,
                            int band_sq) {
  std::vector<int> sq(g.size(), INT_MAX);
  std::vector<Vec3i> obs;
  for (const auto i : obstacles) obs.push_back(g.coord(i));
  for (std::uint32_t i = 0; i < g.size(); ++i) {
    const Vec3i c = g.coord(i);
    for (const Vec3i& o : obs) sq[i] = std::min(sq[i], (c - o).squaredNorm());
    if (sq[i] > band_sq) sq[i] = INT_MAX;
  }
  return sq;
}

std::vector<int> bandOf(const DistanceBand& band) {
  std::vector<int> sq(band.grid().size());
  for (std::uint32_t i = 0; i < sq.size(); ++i)
    sq[i] = band.cell(i).known() ? band.cell(i).sqDistance() : INT_MAX;
  return sq;
}

/// Random boxes and single voxels: the shapes a scene has, and thin ones that stress the waves.
std::set<std::uint32_t> randomObstacles(const VoxelGrid& g, std::mt19937& rng, int boxes,
                                        int singles) {
  std::set<std::uint32_t> s;
  std::uniform_int_distribution<int> ux(0, g.dims().x() - 1), uy(0, g.dims().y() - 1),
      uz(0, g.dims().z() - 1), ext(0, 3);
  for (int b = 0; b < boxes; ++b) {
    const Vec3i lo(ux(rng), uy(rng), uz(rng)), e(ext(rng), ext(rng), ext(rng));
    for (int z = lo.z(); z <= lo.z() + e.z(); ++z)
      for (int y = lo.y(); y <= lo.y() + e.y(); ++y)
        for (int x = lo.x(); x <= lo.x() + e.x(); ++x)
          if (g.contains(x, y, z)) s.insert(g.index(x, y, z));
  }
  for (int k = 0; k < singles; ++k) s.insert(g.index(ux(rng), uy(rng), uz(rng)));
  return s;
}

using Method = DistanceBand::Method;

class DistanceBandTest : public ::testing::TestWithParam<Method> {
 protected:
  DistanceBandTest() : grid_(Box3(Vec3(0, 0, 0), Vec3(2.4, 2.0, 1.2)), 0.1) {}
  VoxelGrid grid_;
};

TEST_P(DistanceBandTest, MatchesBruteForceEveryVoxel) {
  for (const double d_map : {0.3, 0.5, 0.8}) {
    std::mt19937 rng(11);
    DistanceBand band;
    band.reset(grid_, d_map);
    band.setMethod(GetParam());
    const auto obstacles = randomObstacles(grid_, rng, 12, 20);
    for (const auto i : obstacles) band.setObstacle(i);
    band.update();
    const auto expect = bruteForce(grid_, obstacles, band.bandSq());
    const auto got = bandOf(band);
    int mismatches = 0;
    for (std::uint32_t i = 0; i < grid_.size(); ++i) mismatches += got[i] != expect[i];
    EXPECT_EQ(mismatches, 0) << "d_map " << d_map;
    // The stored offset really points at an obstacle.
    for (std::uint32_t i = 0; i < grid_.size(); ++i) {
      const auto& c = band.cell(i);
      if (!c.known()) continue;
      const Vec3i o = grid_.coord(i) + Vec3i(c.dx, c.dy, c.dz);
      ASSERT_TRUE(grid_.contains(o));
      EXPECT_TRUE(obstacles.count(grid_.index(o)));
    }
  }
}

TEST_P(DistanceBandTest, IncrementalEqualsRebuildAfterEveryBatch) {
  std::mt19937 rng(5);
  DistanceBand band;
  band.reset(grid_, 0.5);
  band.setMethod(GetParam());
  std::set<std::uint32_t> current;
  for (int batch = 0; batch < 12; ++batch) {
    // Remove about a third of the obstacles and add new ones in the same batch.
    std::vector<std::uint32_t> removed;
    for (const auto i : current)
      if (rng() % 3 == 0) removed.push_back(i);
    const auto added = randomObstacles(grid_, rng, 3, 6);
    for (const auto i : removed) {
      current.erase(i);
      band.removeObstacle(i);
    }
    for (const auto i : added) {
      if (current.insert(i).second) band.setObstacle(i);
    }
    band.update();

    // The rebuild from scratch goes the other way than the band under test.
    DistanceBand fresh;
    fresh.reset(grid_, 0.5);
    fresh.setMethod(GetParam() == Method::kWavefront ? Method::kRebuild : Method::kWavefront);
    for (const auto i : current) fresh.setObstacle(i);
    fresh.update();
    const auto got = bandOf(band), rebuilt = bandOf(fresh);
    const auto truth = bruteForce(grid_, current, band.bandSq());
    int vs_rebuild = 0, vs_truth = 0;
    for (std::uint32_t i = 0; i < grid_.size(); ++i) {
      vs_rebuild += got[i] != rebuilt[i];
      vs_truth += got[i] != truth[i];
    }
    EXPECT_EQ(vs_rebuild, 0) << "batch " << batch;
    EXPECT_EQ(vs_truth, 0) << "batch " << batch;
  }
}

TEST(DistanceBand, BoxRebuildsOfEveryWidthEqualAWholeRebuildCellForCell) {
  // rebuild() runs boxes up to two chunks of 32 voxels wide row run by row run, wider ones
  // chunk by chunk. Batches confined to x ranges of several widths (boxes 11 to 110 voxels
  // wide once grown by the radius) are rebuilt in a 160-voxel-long band, and every cell
  // (distance and offset, so the ties too) must equal a rebuild of the whole grid from
  // scratch, and the distances brute force.
  const VoxelGrid g(Box3(Vec3(0, 0, 0), Vec3(16.0, 2.0, 1.2)), 0.1);
  std::mt19937 rng(17);
  DistanceBand band;
  band.reset(g, 0.5);
  band.setMethod(Method::kRebuild);
  std::set<std::uint32_t> current = randomObstacles(g, rng, 60, 80);
  for (const auto i : current) band.setObstacle(i);
  band.update();
  for (const int width : {1, 10, 22, 23, 40, 54, 55, 90, 100}) {
    const int x0 = int(rng() % std::uint32_t(g.dims().x() - width));
    std::uniform_int_distribution<int> ux(x0, x0 + width - 1), uy(0, g.dims().y() - 1),
        uz(0, g.dims().z() - 1);
    for (int k = 0; k < 12; ++k) {
      const std::uint32_t i = g.index(ux(rng), uy(rng), uz(rng));
      if (current.erase(i)) {
        band.removeObstacle(i);
      } else {
        current.insert(i);
        band.setObstacle(i);
      }
    }
    band.update();
    ASSERT_TRUE(band.lastUpdateRebuilt());
    DistanceBand whole;
    whole.reset(g, 0.5);
    whole.setMethod(Method::kRebuild);
    for (const auto i : current) whole.setObstacle(i);
    whole.update();
    const auto truth = bruteForce(g, current, band.bandSq());
    int vs_whole = 0, vs_truth = 0;
    for (std::uint32_t i = 0; i < g.size(); ++i) {
      const auto &a = band.cell(i), &b = whole.cell(i);
      vs_whole += a.dx != b.dx || a.dy != b.dy || a.dz != b.dz || a.flags != b.flags;
      vs_truth += (a.known() ? a.sqDistance() : INT_MAX) != truth[i];
    }
    EXPECT_EQ(vs_whole, 0) << "changes " << width << " voxels wide";
    EXPECT_EQ(vs_truth, 0) << "changes " << width << " voxels wide";
  }
}

TEST_P(DistanceBandTest, RemovingEverythingEmptiesTheBand) {
  std::mt19937 rng(8);
  DistanceBand band;
  band.reset(grid_, 0.4);
  band.setMethod(GetParam());
  const auto obstacles = randomObstacles(grid_, rng, 8, 10);
  for (const auto i : obstacles) band.setObstacle(i);
  band.update();
  for (const auto i : obstacles) band.removeObstacle(i);
  band.update();
  for (std::uint32_t i = 0; i < grid_.size(); ++i) ASSERT_FALSE(band.cell(i).known()) << i;
}

INSTANTIATE_TEST_SUITE_P(Methods, DistanceBandTest,
                         ::testing::Values(Method::kWavefront, Method::kRebuild, Method::kAuto),
                         [](const ::testing::TestParamInfo<Method>& m) {
                           return m.param == Method::kWavefront ? std::string("Wavefront")
                                  : m.param == Method::kRebuild ? std::string("Rebuild")
                                                                : std::string("Auto");
                         });

TEST(DistanceBand, WavefrontWorkIsLocalToTheChange) {
  const VoxelGrid grid_(Box3(Vec3(0, 0, 0), Vec3(2.4, 2.0, 1.2)), 0.1);
  DistanceBand band;
  band.reset(grid_, 0.5);
  band.setMethod(Method::kWavefront);
  const std::uint32_t centre = grid_.index(12, 10, 6);
  band.setObstacle(centre);
  const std::size_t added = band.update();
  // A single obstacle reaches the voxels of a ball of radius 5: 515 of them.
  EXPECT_LE(added, 515u);
  EXPECT_GE(added, 400u);
  band.removeObstacle(centre);
  EXPECT_LE(band.update(), 2 * 515u);
}

TEST(DistanceBand, AutoRebuildsCompactBatchesAndRunsWavefrontsForScatteredOnes) {
  const VoxelGrid g(Box3(Vec3(0, 0, 0), Vec3(8, 8, 4)), 0.1);
  DistanceBand band;
  band.reset(g, 0.5);
  for (int y = 5; y < 35; ++y)
    for (int z = 2; z < 18; ++z) band.setObstacle(g.index(12, y, z));
  band.update();
  EXPECT_TRUE(band.lastUpdateRebuilt());
  // Two voxels at opposite corners: a box of the whole map for two small balls.
  band.setObstacle(g.index(2, 2, 2));
  band.setObstacle(g.index(77, 77, 37));
  band.update();
  EXPECT_FALSE(band.lastUpdateRebuilt());
}

TEST(DistanceBandConfig, RefusesBandsTheOffsetsCannotHold) {
  DistanceBand band;
  const VoxelGrid g(Box3(Vec3(0, 0, 0), Vec3(1, 1, 1)), 0.01);
  try {
    band.reset(g, 2.0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("d_map = 2 m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace poiplan::heuristic_map
