// Log-odds updates, raycasting rules and the reported state changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "occupancy_grid.hpp"
#include "poiplan/error.hpp"
#include "raycast.hpp"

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

/// insertFrame's rules written out plainly (occupancy_grid.hpp): sets instead of frame flags, a
/// map of log-odds instead of the packed cells, raycast.hpp's generic walk instead of the
/// grid's own loop. The fast path must give the same log-odds in every voxel.
class PlainRaycaster {
 public:
  explicit PlainRaycaster(const OccupancyConfig& c) : c_(c) {
    const auto q = [](double p) { return int(std::lround(std::log(p / (1 - p)) * 1024.0)); };
    hit_ = q(c.p_hit);
    miss_ = q(c.p_miss);
    min_ = q(c.clamp_min);
    max_ = q(c.clamp_max);
  }
  void insertFrame(const VoxelGrid& g, const SensorFrame& f) {
    const Vec3 o = f.T_W_S.translation();
    const double range = std::min(f.max_range, c_.max_range);
    std::set<std::uint32_t> hits, misses, rays;
    PointList inside, outside;
    for (const Vec3& p : f.points_W) {
      if (!p.allFinite() || !((p - o).squaredNorm() > 0.0)) continue;
      const double len = (p - o).norm();
      const bool hit = len <= range;
      const Vec3 end = hit ? p : Vec3(o + (p - o) * (range / len));
      const std::uint32_t i = g.indexOf(end);
      if (i == kNoVoxel) {
        outside.push_back(end);
        continue;
      }
      if (hit && hits.insert(i).second) add(i, hit_);
      if (rays.insert(i).second) inside.push_back(end);
    }
    const auto cast = [&](const Vec3& end, bool from_outside) {
      ClippedSegment s;
      if (!clipSegment(g, end, o, &s)) return;
      if (from_outside && !rays.insert(g.index(s.first)).second) return;
      int run = 0;
      walkSegment(g, s, true, [&](std::uint32_t i) {
        if (misses.count(i)) {
          return c_.stopAfterTraversed() <= 0 || ++run < c_.stopAfterTraversed();
        }
        run = 0;
        if (!hits.count(i)) {
          misses.insert(i);
          add(i, miss_);
        }
        return true;
      });
    };
    for (const Vec3& e : inside) cast(e, false);
    for (const Vec3& e : outside) cast(e, true);
  }
  int logOdds(std::uint32_t i) const {
    const auto it = l_.find(i);
    return it == l_.end() ? 0 : it->second;
  }
  /// The window moves by `shift` from `before`: the voxels that leave it are forgotten.
  void moveWindow(const VoxelGrid& before, const Vec3i& shift) {
    for (auto it = l_.begin(); it != l_.end();)
      it = before.contains(before.coord(it->first) - shift) ? std::next(it) : l_.erase(it);
  }

 private:
  void add(std::uint32_t i, int delta) { l_[i] = std::clamp(logOdds(i) + delta, min_, max_); }
  OccupancyConfig c_;
  int hit_ = 0, miss_ = 0, min_ = 0, max_ = 0;
  std::map<std::uint32_t, int> l_;
};

TEST(OccupancyGridRaycasting, AgreesWithAPlainImplementationOnRandomFrames) {
  // Frames of rays in runs that end in the same voxel (as an image's neighbouring pixels),
  // some beyond range, some leaving the grid, some junk; a fixed grid and a moved window.
  for (const bool moved : {false, true}) {
    for (const int stop_after : {0, 1, 8}) {
      OccupancyConfig c;
      c.raycast = stop_after == 0 ? OccupancyConfig::Raycast::kExact : OccupancyConfig::Raycast::kMerge;
      c.merge_run = std::max(stop_after, 1);
      c.max_range = 2.5;
      c.rolling = moved;
      c.window_xy = 3.2;
      OccupancyGrid grid(c);
      grid.reset(Box3(Vec3(0, 0, 0), Vec3(3.2, 3.2, 1.6)));
      if (moved) {
        grid.moveWindow(Vec3i(24, 8, 0));
        ASSERT_TRUE(grid.grid().wraps());
      }
      const VoxelGrid& g = grid.grid();
      PlainRaycaster plain(c);
      std::mt19937 rng(31 + stop_after);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      const Vec3 lo = g.bounds().min(), extent = g.bounds().max() - lo;
      OccupancyChanges changes;
      for (int frame = 0; frame < 12; ++frame) {
        SensorFrame f;
        f.T_W_S.translation() = lo + Vec3(0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng), 0.5 * u(rng)).cwiseProduct(extent);
        f.max_range = 2.0 + u(rng);
        while (f.points_W.size() < 3000) {
          const Vec3 dir = Vec3(u(rng) - 0.5, u(rng) - 0.5, 0.6 * (u(rng) - 0.5)).normalized();
          // A run ends at one length, or straddles the range: hits and misses in one voxel.
          const bool straddle = rng() % 3 == 0;
          const double len = straddle ? std::min(f.max_range, c.max_range) : 0.2 + 3.5 * u(rng);
          const int run = 1 + int(rng() % 6);
          for (int k = 0; k < run; ++k)
            f.points_W.push_back(f.T_W_S.translation() +
                                 dir * (len + (straddle ? 0.04 * (u(rng) - 0.5) : 0.0)) +
                                 0.004 * Vec3(u(rng), u(rng), u(rng)));
          if (rng() % 97 == 0) f.points_W.push_back(Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
          if (rng() % 89 == 0) f.points_W.push_back(f.T_W_S.translation());
        }
        if (moved && frame == 6) {
          // Half way, the window moves again: what leaves is forgotten, and what stays keeps
          // its state (the grid's per-voxel bits included, occupancy_grid.hpp FrameBits).
          const VoxelGrid before = g;
          grid.clearLeaving(Vec3i(8, -8, 0));
          grid.moveWindow(Vec3i(8, -8, 0));
          plain.moveWindow(before, Vec3i(8, -8, 0));
        }
        grid.insertFrame(f, &changes);
        plain.insertFrame(g, f);
        int wrong = 0;
        for (std::uint32_t i = 0; i < g.size(); ++i)
          wrong += int(std::lround(grid.logOdds(i) * OccupancyGrid::kLogOddsScale)) != plain.logOdds(i);
        ASSERT_EQ(wrong, 0) << "moved " << moved << ", stop after " << stop_after << ", frame " << frame;
      }
      std::size_t occupied = 0;
      for (std::uint32_t i = 0; i < g.size(); ++i) occupied += grid.isOccupied(i);
      EXPECT_EQ(occupied, grid.occupiedCount());
      EXPECT_GT(occupied, 0u);  // some voxels were hit in two frames
    }
  }
}

/// One frame of a depth camera at `origin` looking along +x (w x h pixels, 60 x 45 degrees)
/// at a bumpy surface 1.2 to 2.6 m away with range noise: a dense fan of nearly parallel
/// rays, the frames the merge rule is for.
SensorFrame cameraFrame(const Vec3& origin, int w, int h, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double phase = 6.0 * u(rng), fx = 0.5 * w / std::tan(M_PI / 6), fy = 0.5 * h / std::tan(M_PI / 8);
  SensorFrame f;
  f.T_W_S.translation() = origin;
  f.max_range = 2.4;
  for (int v = 0; v < h; ++v)
    for (int x = 0; x < w; ++x) {
      const Vec3 dir = Vec3(1.0, -(x - 0.5 * w) / fx, -(v - 0.5 * h) / fy).normalized();
      const double depth = 1.9 + 0.7 * std::sin(phase + 0.09 * x) * std::cos(0.13 * v) +
                           0.01 * (u(rng) - 0.5);
      f.points_W.push_back(origin + dir * (depth / dir.x()));
    }
  return f;
}

/// Per voxel, the log-odds one frame leaves in a fresh grid: the frame's update, which under
/// each rule depends on the frame alone, not on the map's state (occupancy_grid.hpp).
std::vector<int> frameUpdate(const OccupancyConfig& c, const Box3& box, const SensorFrame& f) {
  OccupancyGrid grid(c);
  grid.reset(box);
  OccupancyChanges changes;
  grid.insertFrame(f, &changes);
  std::vector<int> l(grid.grid().size());
  for (std::uint32_t i = 0; i < l.size(); ++i)
    l[i] = int(std::lround(grid.logOdds(i) * OccupancyGrid::kLogOddsScale));
  return l;
}

TEST(OccupancyGridRaycasting, MergeUpdatesASubsetOfTheExactWalk) {
  // raycast merge stops walks early: every voxel it updates must get the exact walk's update
  // (a miss, or the same hit), and what it leaves out is bounded. Measured with this test's
  // frames (2026-12-21): merge_run 8 leaves out at most 0.51 % of a frame's updated voxels, 1
  // (Fast-Planner's rule) up to 27 %; docs/maps.md has the simulator's frames.
  const Box3 box(Vec3(0, 0, 0), Vec3(3.2, 3.2, 1.6));
  OccupancyConfig exact;
  exact.raycast = OccupancyConfig::Raycast::kExact;
  exact.max_range = 2.5;
  for (const int run : {1, 8}) {
    OccupancyConfig merge = exact;
    merge.raycast = OccupancyConfig::Raycast::kMerge;
    merge.merge_run = run;
    std::mt19937 rng(5 + run);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0.0;
    for (int frame = 0; frame < 8; ++frame) {
      const Vec3 o(0.1 + 0.3 * u(rng), 0.6 + 2.0 * u(rng), 0.3 + 1.0 * u(rng));
      const SensorFrame f = cameraFrame(o, 96, 72, rng);
      const std::vector<int> e = frameUpdate(exact, box, f), m = frameUpdate(merge, box, f);
      int updated = 0, left_out = 0, wrong = 0;
      for (std::size_t i = 0; i < e.size(); ++i) {
        updated += e[i] != 0;
        if (m[i] == 0) {
          left_out += e[i] != 0;
        } else {
          wrong += m[i] != e[i];  // an update the exact walk does not make
        }
      }
      ASSERT_GT(updated, 2000);
      EXPECT_EQ(wrong, 0) << "merge_run " << run << ", frame " << frame;
      worst = std::max(worst, double(left_out) / updated);
    }
    std::printf("merge_run %d: at most %.2f %% of a frame's updated voxels left out\n", run,
                100.0 * worst);
    if (run == 8) {
      EXPECT_LT(worst, 0.03);
    } else {
      EXPECT_GT(worst, 0.03);  // the bound above does tell the rules apart
    }
  }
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
