// The coarse distance-to-goal field against brute force: a fine-grid Dijkstra over the
// voxels the searchers may occupy, the exact straight-line distance on an empty map, and an
// exact lower bound of the path through a window.
#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

#include "poiplan/search_common/coarse_distance_field.hpp"
#include "reference_map.hpp"

namespace poiplan::search {
namespace {

using test::ReferenceMap;

// 26-connected Dijkstra over the voxels that are not inflated-occupied, from the goal's
// voxel, moves between voxel centres (as grid A*: only the target must be free).
struct FineDijkstra {
  Vec3i dims;
  Vec3 origin;
  double r;
  std::vector<double> dist;
  double at(const Vec3& p) const {
    const Vec3i c = ((p - origin) / r).array().floor().cast<int>();
    return dist[(static_cast<std::size_t>(c.z()) * dims.y() + c.y()) * dims.x() + c.x()];
  }
};

FineDijkstra fineDijkstra(const MapQueries& map, const Vec3& goal) {
  FineDijkstra f;
  f.r = map.resolution();
  f.origin = map.bounds().min();
  for (int a = 0; a < 3; ++a)
    f.dims[a] = static_cast<int>(std::ceil(map.bounds().sizes()[a] / f.r - 1e-9));
  const auto lin = [&](const Vec3i& c) {
    return (static_cast<std::size_t>(c.z()) * f.dims.y() + c.y()) * f.dims.x() + c.x();
  };
  const auto centre = [&](const Vec3i& c) {
    return Vec3(f.origin + (c.cast<double>() + Vec3::Constant(0.5)) * f.r);
  };
  f.dist.assign(static_cast<std::size_t>(f.dims.prod()), CoarseDistanceField::kInfinity);
  const Vec3i g = ((goal - f.origin) / f.r).array().floor().cast<int>();
  using E = std::pair<double, Vec3i>;
  auto cmp = [](const E& a, const E& b) { return a.first > b.first; };
  std::priority_queue<E, std::vector<E>, decltype(cmp)> open(cmp);
  f.dist[lin(g)] = 0.0;
  open.push({0.0, g});
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (d > f.dist[lin(c)]) continue;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Vec3i n = c + Vec3i(dx, dy, dz);
          if (n == c || (n.array() < 0).any() || (n.array() >= f.dims.array()).any()) continue;
          if (map.isInflatedOccupied(centre(n))) continue;
          const double nd = d + f.r * Vec3(dx, dy, dz).norm();
          if (nd < f.dist[lin(n)]) {
            f.dist[lin(n)] = nd;
            open.push({nd, n});
          }
        }
  }
  return f;
}

double octile(Vec3 d) {
  d = d.cwiseAbs();
  std::sort(d.data(), d.data() + 3);
  return std::sqrt(3.0) * d[0] + std::sqrt(2.0) * (d[1] - d[0]) + (d[2] - d[1]);
}

TEST(CoarseDistanceField, WalkRatioIsTheWorstStraightSegmentWalk) {
  // Per unit of the major axis, minor slopes s >= t: the steps where both minor axes advance
  // are at least s + t - 1 of them; the walk is longest when there are no more.
  double worst = 0.0;
  constexpr int kN = 500;
  for (int i = 0; i <= kN; ++i)
    for (int j = 0; j <= i; ++j) {
      const double s = double(i) / kN, t = double(j) / kN;
      const double both = std::max(0.0, s + t - 1.0), one = s + t - 2.0 * both,
                   none = 1.0 - s - t + both;
      const double walk = none + one * std::sqrt(2.0) + both * std::sqrt(3.0);
      worst = std::max(worst, walk / std::sqrt(1.0 + s * s + t * t));
    }
  EXPECT_LE(worst, CoarseDistanceField::kWalkRatio + 1e-9);
  EXPECT_GE(worst, CoarseDistanceField::kWalkRatio - 1e-3);  // not needlessly loose
}

TEST(CoarseDistanceField, EmptyMapIsTheOctileDistanceAndBelowTheStraightLine) {
  ReferenceMap map({0.1, 0.5, 0.0});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(6, 4, 3)));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.0, 6.0), uy(0.0, 4.0), uz(0.0, 3.0);
  for (int q = 0; q < 4; ++q) {
    const Vec3 goal(ux(rng), uy(rng), uz(rng));
    CoarseDistanceField field;
    field.build(map, Vec3(3, 2, 1.5), goal, {3, 10.0});
    const double h = field.cellSize();
    ASSERT_EQ(field.stats().blocked, 0u);
    const FineDijkstra fine = fineDijkstra(map, goal);
    for (int i = 0; i < 4000; ++i) {
      const Vec3 p(ux(rng), uy(rng), uz(rng));
      const Vec3 cp = ((p - field.region().min()) / h).array().floor();
      const Vec3 cg = ((goal - field.region().min()) / h).array().floor();
      // Dijkstra on an empty grid is the octile distance between the cells.
      ASSERT_NEAR(field.cellDistance(p), h * octile(cp - cg), 1e-4);
      // Equal to the fine grid's distance up to the cell slack (both octile; ends move by
      // at most half a cell diagonal each).
      EXPECT_LE(std::abs(field.cellDistance(p) - fine.at(p)), std::sqrt(3.0) * h + 1e-4);
      // Admissible against the straight line, the true distance here.
      ASSERT_LE(field.fieldBound(p), (p - goal).norm() + 1e-6) << p.transpose();
      EXPECT_GE(field.fieldBound(p),
                ((p - goal).norm() - std::sqrt(3.0) * h) / 1.159 - std::sqrt(3.0) * h - 1e-6);
    }
  }
}

TEST(CoarseDistanceField, NeverAboveTheFineGridDistanceOnRandomMaps) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t compared = 0, informative = 0;
  for (int trial = 0; trial < 12; ++trial) {
    ReferenceMap map({0.1, 0.5, trial % 2 == 0 ? 0.0 : 0.15});
    const Vec3 size(5.0, 4.0, 2.0);
    map.reset(Box3(Vec3::Zero(), size));
    // Random boxes and walls with holes: thin (a voxel or two) and thick, off the cell grid.
    for (int b = 0; b < 8; ++b) {
      const Vec3 c(size.x() * u(rng), size.y() * u(rng), size.z() * u(rng));
      const Vec3 e(0.05 + 0.8 * u(rng), 0.05 + 0.8 * u(rng), 0.05 + 0.8 * u(rng));
      map.insertBox(Box3(c - e, c + e));
    }
    const double wx = 1.0 + 3.0 * u(rng), t = 0.1 + 0.3 * u(rng);
    const double hy = 0.5 + 3.0 * u(rng), hz = 0.3 + 1.4 * u(rng), hw = 0.12 + 0.4 * u(rng);
    map.insertBox(Box3(Vec3(wx, 0, 0), Vec3(wx + t, hy - hw, size.z())));
    map.insertBox(Box3(Vec3(wx, hy + hw, 0), Vec3(wx + t, size.y(), size.z())));
    map.insertBox(Box3(Vec3(wx, hy - hw, 0), Vec3(wx + t, hy + hw, hz - hw)));
    map.insertBox(Box3(Vec3(wx, hy - hw, hz + hw), Vec3(wx + t, hy + hw, size.z())));
    Vec3 goal;
    do goal = Vec3(size.x() * u(rng), size.y() * u(rng), size.z() * u(rng));
    while (map.isInflatedOccupied(goal));
    const FineDijkstra fine = fineDijkstra(map, goal);
    for (int cells : {2, 3, 4}) {
      CoarseDistanceField field;
      field.build(map, goal, goal, {cells, 20.0});  // the region covers the map
      for (int i = 0; i < 3000; ++i) {
        const Vec3 p(size.x() * u(rng), size.y() * u(rng), size.z() * u(rng));
        if (map.isInflatedOccupied(p)) continue;
        const double truth = fine.at(p);
        const double bound = field.fieldBound(p);
        if (std::isinf(truth)) continue;  // unreachable: any bound is admissible
        ++compared;
        ASSERT_TRUE(std::isfinite(bound)) << "a reachable voxel's cell is cut off, p " << p.transpose();
        ASSERT_LE(bound, truth + 1e-6) << "trial " << trial << " cells " << cells << " p "
                                       << p.transpose() << " goal " << goal.transpose();
        if (bound > (p - goal).norm() + 0.3) ++informative;
      }
    }
  }
  EXPECT_GT(compared, 50000u);
  EXPECT_GT(informative, compared / 50);  // the obstacles do raise the bound
}

// Any path from p to g through a wall across the whole map crosses the wall's front plane in
// its hole: min over that rectangle of |p - w| + |w - g| (convex: nested ternary search).
double throughHole(const Vec3& p, const Vec3& g, double x, double y0, double y1, double z0,
                   double z1) {
  auto sum = [&](double y, double z) { return (p - Vec3(x, y, z)).norm() + (g - Vec3(x, y, z)).norm(); };
  auto overZ = [&](double y) {
    double a = z0, b = z1;
    for (int i = 0; i < 100; ++i) {
      const double m1 = a + (b - a) / 3, m2 = b - (b - a) / 3;
      (sum(y, m1) < sum(y, m2) ? b : a) = (sum(y, m1) < sum(y, m2) ? m2 : m1);
    }
    return sum(y, 0.5 * (a + b));
  };
  double a = y0, b = y1;
  for (int i = 0; i < 100; ++i) {
    const double m1 = a + (b - a) / 3, m2 = b - (b - a) / 3;
    (overZ(m1) < overZ(m2) ? b : a) = (overZ(m1) < overZ(m2) ? m2 : m1);
  }
  return overZ(0.5 * (a + b));
}

TEST(CoarseDistanceField, BelowTheExactBoundThroughAWindowAndAboveTheStraightLine) {
  ReferenceMap map({0.1, 0.5, 0.1});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(8, 6, 4)));
  // Wall at x in [4, 4.3] with a window y in [3.05, 3.95], z in [2.05, 2.85].
  map.insertBox(Box3(Vec3(4.0, 0, 0), Vec3(4.3, 3.0, 4)));
  map.insertBox(Box3(Vec3(4.0, 4.0, 0), Vec3(4.3, 6, 4)));
  map.insertBox(Box3(Vec3(4.0, 3.0, 0), Vec3(4.3, 4.0, 2.0)));
  map.insertBox(Box3(Vec3(4.0, 3.0, 2.9), Vec3(4.3, 4.0, 4)));
  const Vec3 goal(6.5, 1.0, 1.0);
  CoarseDistanceField field;
  field.build(map, Vec3(1.0, 1.0, 1.0), goal, {3, 20.0});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.2, 3.6), uy(0.2, 5.8), uz(0.2, 3.8);
  int raised = 0, detoured = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(ux(rng), uy(rng), uz(rng));
    if (map.isInflatedOccupied(p)) continue;
    // The geometric hole (larger than the free opening): a lower bound of every path.
    const double exact = throughHole(p, goal, 4.0, 3.0, 4.0, 2.0, 2.9);
    ASSERT_LE(field.lowerBound(p), exact + 1e-6) << p.transpose();
    const double detour = exact - (p - goal).norm();
    if (detour < 1.0) continue;
    ++detoured;
    if (field.lowerBound(p) - (p - goal).norm() >= 0.25 * detour) ++raised;
  }
  EXPECT_GT(detoured, 300);
  EXPECT_GT(raised, detoured * 6 / 10) << raised << " of " << detoured;  // much of the detour is seen
}

TEST(CoarseDistanceField, EnclosedGoalIsUnreachableAndOpenFacesBoundTheDetour) {
  ReferenceMap map({0.1, 0.5, 0.0});
  map.reset(Box3(Vec3(0, 0, 0), Vec3(4, 4, 2)));
  // A closed shell around the goal.
  // A closed shell two voxels thick, on the cells' boundaries (cells of two voxels).
  map.insertBox(Box3(Vec3(2.0, 2.0, 0.4), Vec3(3.2, 3.2, 0.6)));
  map.insertBox(Box3(Vec3(2.0, 2.0, 1.4), Vec3(3.2, 3.2, 1.6)));
  map.insertBox(Box3(Vec3(2.0, 2.0, 0.4), Vec3(2.2, 3.2, 1.6)));
  map.insertBox(Box3(Vec3(3.0, 2.0, 0.4), Vec3(3.2, 3.2, 1.6)));
  map.insertBox(Box3(Vec3(2.0, 2.0, 0.4), Vec3(3.2, 2.2, 1.6)));
  map.insertBox(Box3(Vec3(2.0, 3.0, 0.4), Vec3(3.2, 3.2, 1.6)));
  const Vec3 goal(2.65, 2.65, 1.05);
  CoarseDistanceField field;
  field.build(map, Vec3(0.5, 0.5, 1.0), goal, {2, 10.0});
  EXPECT_TRUE(std::isinf(field.lowerBound(Vec3(0.5, 0.5, 1.0))));
  EXPECT_TRUE(std::isfinite(field.lowerBound(Vec3(2.45, 2.45, 0.8))));  // inside the shell
  EXPECT_LT(field.cellDistance(Vec3(-1, 0, 0)), 0.0);                    // outside the region

  // A wall across the region but not across the map: the way around leaves the region, so
  // the bound falls back to the detour through the open face, still below the true distance.
  ReferenceMap wide({0.1, 0.5, 0.0});
  wide.reset(Box3(Vec3(0, 0, 0), Vec3(8, 12, 2)));
  wide.insertBox(Box3(Vec3(3.8, 2.0, 0), Vec3(4.2, 10.0, 2)));
  const Vec3 s(1.0, 6.0, 1.0), g(7.0, 6.0, 1.0);
  CoarseDistanceField narrow;
  narrow.build(wide, s, g, {2, 1.0});  // region y in [5, 7]
  const FineDijkstra fine = fineDijkstra(wide, g);
  ASSERT_TRUE(std::isfinite(fine.at(s)));
  EXPECT_TRUE(std::isfinite(narrow.lowerBound(s)));
  EXPECT_LE(narrow.lowerBound(s), fine.at(s));
  EXPECT_GT(narrow.lowerBound(s), (s - g).norm() + 0.3);  // the mirror image across y = 5 or 7
}

}  // namespace
}  // namespace poiplan::search
