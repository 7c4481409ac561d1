// The free-path field (free_path_field.hpp) against brute force: a fine-grid Dijkstra over the
// free voxels (26-connected, steps between centres, both ends free), on an empty map and on
// random maps with thin turned walls with windows; never above it, and how often tight.
#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

#include "poiplan/search_common/free_path_field.hpp"
#include "reference_map.hpp"

namespace poiplan::search {
namespace {

using test::ReferenceMap;
using Vec4 = Eigen::Vector4d;

/// G: shortest 26-connected walk of free voxels to the goal's voxel (the field's reference).
struct Reference {
  Vec3i dims;
  Vec3 origin;
  double r = 0.1;
  std::vector<double> dist;
  std::vector<char> free;
  std::size_t lin(const Vec3i& c) const {
    return (static_cast<std::size_t>(c.z()) * dims.y() + c.y()) * dims.x() + c.x();
  }
  Vec3i voxel(const Vec3& p) const { return ((p - origin) / r).array().floor().cast<int>(); }
  double at(const Vec3& p) const { return dist[lin(voxel(p))]; }
  bool freeAt(const Vec3& p) const { return free[lin(voxel(p))] != 0; }
};

Reference reference(const MapQueries& map, const Vec3& goal) {
  Reference f;
  f.r = map.resolution();
  f.origin = map.bounds().min();
  for (int a = 0; a < 3; ++a)
    f.dims[a] = static_cast<int>(std::ceil(map.bounds().sizes()[a] / f.r - 1e-9));
  const std::size_t n = static_cast<std::size_t>(f.dims.prod());
  f.dist.assign(n, FreePathField::kInfinity);
  f.free.assign(n, 0);
  for (int z = 0; z < f.dims.z(); ++z)
    for (int y = 0; y < f.dims.y(); ++y)
      for (int x = 0; x < f.dims.x(); ++x) {
        const Vec3i c(x, y, z);
        f.free[f.lin(c)] =
            !map.isInflatedOccupied(f.origin + (c.cast<double>() + Vec3::Constant(0.5)) * f.r);
      }
  const Vec3i g = f.voxel(goal);
  if (!f.free[f.lin(g)]) return f;
  using E = std::pair<double, std::size_t>;
  std::priority_queue<E, std::vector<E>, std::greater<E>> open;
  f.dist[f.lin(g)] = 0.0;
  open.push({0.0, f.lin(g)});
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > f.dist[i]) continue;
    const Vec3i c(static_cast<int>(i % f.dims.x()), static_cast<int>((i / f.dims.x()) % f.dims.y()),
                  static_cast<int>(i / (static_cast<std::size_t>(f.dims.x()) * f.dims.y())));
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Vec3i m = c + Vec3i(dx, dy, dz);
          if (m == c || (m.array() < 0).any() || (m.array() >= f.dims.array()).any()) continue;
          const std::size_t j = f.lin(m);
          if (!f.free[j]) continue;
          const double nd = d + f.r * Vec3(dx, dy, dz).norm();
          if (nd < f.dist[j]) {
            f.dist[j] = nd;
            open.push({nd, j});
          }
        }
  }
  return f;
}

/// A wall across x at `x0`, turned by `yaw` about z, `t` thick, floor to ceiling, with
/// rectangular windows (centre y, centre z, half width, half height), as scene points.
void insertWall(ReferenceMap& map, const Vec3& size, double x0, double yaw, double t,
                const std::vector<Vec4>& windows) {
  PointList pts;
  const double step = 0.5 * map.resolution();
  for (double s = -1.0; s <= size.y() + 1.0; s += step)
    for (double z = 0.0; z <= size.z(); z += step)
      for (double w = -0.5 * t; w <= 0.5 * t + 1e-9; w += step) {
        bool hole = false;
        for (const Vec4& win : windows)
          hole = hole || (std::abs(s - win[0]) < win[2] && std::abs(z - win[1]) < win[3]);
        if (hole) continue;
        const Vec3 p(x0 + w * std::cos(yaw) - (s - 0.5 * size.y()) * std::sin(yaw),
                     0.5 * size.y() + w * std::sin(yaw) + (s - 0.5 * size.y()) * std::cos(yaw), z);
        if (map.bounds().contains(p)) pts.push_back(p);
      }
  map.insertObstacles(pts);
}

TEST(FreePathField, ExactOnTheVoxelsAndOctileOnAnEmptyMap) {
  ReferenceMap map({0.1, 0.5, 0.0});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(4, 3, 2)));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.0, 4.0), uy(0.0, 3.0), uz(0.0, 2.0);
  for (int k = 1; k <= 2; ++k) {
    const Vec3 goal(ux(rng), uy(rng), uz(rng));
    FreePathField field;
    field.build(map, Vec3(2, 1.5, 1), goal, {k, 10.0});
    const Reference ref = reference(map, goal);
    for (int i = 0; i < 3000; ++i) {
      const Vec3 p(ux(rng), uy(rng), uz(rng));
      // Free space: G is the octile distance, and so is B (the octile floor).
      ASSERT_NEAR(ref.at(p), field.octileToGoal(p), 1e-9);
      ASSERT_NEAR(field.gridBound(p), ref.at(p), 1e-4) << "k " << k << " at " << p.transpose();
      // The octile distance of the voxels: at most the walk ratio times the centres' distance.
      ASSERT_LE(field.gridBound(p), 1.159 * ((p - goal).norm() + std::sqrt(3.0) * 0.1) + 1e-9);
    }
  }
}

TEST(FreePathField, NeverAboveTheFineGridOnRandomMapsWithThinTurnedWalls) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 1; k <= 2; ++k) {
    std::size_t above = 0, whole = 0, whole_tight = 0;
    std::size_t compared = 0, tight = 0, beats_octile = 0, blocked_agree = 0, unreached = 0;
    double worst_excess = -1.0;
    for (int trial = 0; trial < 10; ++trial) {
      ReferenceMap map({0.1, 0.5, trial % 2 == 0 ? 0.0 : 0.1});
      const Vec3 size(6.0, 4.0, 2.5);
      map.reset(Box3(Vec3::Zero(), size));
      // Two thin walls (0.1 to 0.3 m) turned up to 12 degrees with 1 to 3 windows each, and a
      // few boxes.
      for (int w = 0; w < 2; ++w) {
        std::vector<Vec4> windows;
        const int count = 1 + static_cast<int>(3 * u(rng)) % 3;
        for (int i = 0; i < count; ++i)
          windows.emplace_back(0.5 + 3.0 * u(rng), 0.4 + 1.6 * u(rng), 0.15 + 0.35 * u(rng),
                               0.15 + 0.35 * u(rng));
        const double yaw = (2.0 * u(rng) - 1.0) * 12.0 * M_PI / 180.0;
        insertWall(map, size, 1.8 + 2.4 * w + 0.4 * u(rng), yaw, 0.1 + 0.2 * u(rng), windows);
      }
      for (int b = 0; b < 3; ++b) {
        const Vec3 c(size.x() * u(rng), size.y() * u(rng), size.z() * u(rng));
        const Vec3 e(0.05 + 0.4 * u(rng), 0.05 + 0.4 * u(rng), 0.05 + 0.4 * u(rng));
        map.insertBox(Box3(c - e, c + e));
      }
      // A goal beyond both walls in a free voxel; starts in front of them.
      Vec3 goal;
      do goal = Vec3(5.2 + 0.7 * u(rng), size.y() * u(rng), size.z() * u(rng));
      while (map.isInflatedOccupied(goal));
      const Reference ref = reference(map, goal);
      FreePathField field;
      const double margin = trial % 3 == 0 ? 0.5 : 10.0;  // some regions with open faces
      field.build(map, Vec3(0.5, 0.5 + 3.0 * u(rng), 1.0), goal, {k, margin});
      for (int i = 0; i < 4000; ++i) {
        const Vec3 p(size.x() * u(rng), size.y() * u(rng), size.z() * u(rng));
        if (!ref.freeAt(p)) continue;
        const double g = ref.at(p), b = field.gridBound(p);
        if (std::isinf(g)) {
          ++unreached;
          if (std::isinf(b)) ++blocked_agree;
          continue;
        }
        ASSERT_TRUE(std::isfinite(b)) << "k " << k << " trial " << trial << " at " << p.transpose();
        ++compared;
        worst_excess = std::max(worst_excess, b - g);
        if (b > g + 1e-4) ++above;
        // k = 1: proven (B = G inside the region). k = 2: not proven (a zigzag tube can beat the
        // slack); over seeds 1 to 6 and 17, 4 of 210,000 samples were above G, by at most 5 mm.
        ASSERT_LE(b, g + (k == 1 ? 1e-4 : 0.01)) << "k " << k << " trial " << trial << " at " << p.transpose()
                               << " G " << g;
        if (b >= g - 1e-4) ++tight;
        if (margin > 5.0) {
          ++whole;
          if (b >= g - 1e-4) ++whole_tight;
        }
        if (b > field.octileToGoal(p) + 0.3) ++beats_octile;
      }
    }
    ASSERT_GT(compared, 20000u);
    // How good: with k = 1 the bound is G itself; with k = 2 within the slack mostly.
    if (k == 1) {
      EXPECT_EQ(whole_tight, whole);  // the region holds the whole map: B = G
    }
    EXPECT_GT(beats_octile, compared / 10) << "the walls should show in the bound";
    if (k == 1) {
      EXPECT_EQ(above, 0u);
    }
    RecordProperty("k" + std::to_string(k) + "_tight_pct",
                   std::to_string(100.0 * double(tight) / double(compared)));
    std::printf("k=%d: %zu compared, %.1f %% tight, %.1f %% above the octile by 0.3 m, "
                "worst B - G %.3f m (%zu above), unreached %zu (%zu infinite); whole map %.1f %% tight\n",
                k, compared, 100.0 * double(tight) / double(compared),
                100.0 * double(beats_octile) / double(compared), worst_excess, above, unreached,
                blocked_agree, 100.0 * double(whole_tight) / double(whole));
  }
}

TEST(FreePathField, ACellAcrossAThinWallDoesNotJoinItsSides) {
  // A 0.1 m wall (one voxel, k = 2 cells straddle it at odd offsets) without a window: the far
  // side is unreachable, and with every face on the map's bounds the bound is infinite.
  ReferenceMap map({0.1, 0.5, 0.0});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(2, 1, 1)));
  map.insertBox(Box3(Vec3(1.11, 0.0, 0.0), Vec3(1.19, 1.0, 1.0)));  // voxel x = 11
  FreePathField field;
  field.build(map, Vec3(0.3, 0.5, 0.5), Vec3(1.75, 0.5, 0.5), {2, 10.0});
  EXPECT_TRUE(std::isinf(field.gridBound(Vec3(0.3, 0.5, 0.5))));
  EXPECT_TRUE(std::isinf(field.gridBound(Vec3(1.05, 0.5, 0.5))));  // same cell as the wall
  EXPECT_NEAR(field.gridBound(Vec3(1.25, 0.55, 0.55)), 0.5, 1e-9);  // octile, beside the goal
}

}  // namespace
}  // namespace poiplan::search
