// The Felzenszwalb-Huttenlocher transform against brute force.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "edt.hpp"

namespace poiplan::esdf_map {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(Edt, OneDimensionalMatchesBruteForce) {
  std::mt19937 rng(1);
  EdtScratch s;
  for (const int n : {1, 2, 5, 17, 64}) {
    s.reserve(n);
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<float> f(static_cast<std::size_t>(n)), d(static_cast<std::size_t>(n));
      for (auto& v : f) v = (rng() % 3 == 0) ? float(rng() % 40) : kInf;
      distanceTransform1d(f.data(), d.data(), n, s);
      for (int q = 0; q < n; ++q) {
        float best = kInf;
        for (int p = 0; p < n; ++p) best = std::min(best, float((q - p) * (q - p)) + f[p]);
        EXPECT_EQ(d[std::size_t(q)], best) << "n " << n << " q " << q;
      }
    }
  }
}

TEST(Edt, ThreeDimensionalMatchesBruteForce) {
  std::mt19937 rng(2);
  const Vec3i size(13, 9, 7);
  std::vector<float> grid(std::size_t(size.prod()), kInf);
  std::vector<Vec3i> obstacles;
  for (int k = 0; k < 12; ++k) {
    const Vec3i c(int(rng() % 13), int(rng() % 9), int(rng() % 7));
    obstacles.push_back(c);
    grid[std::size_t(c.x() + size.x() * (c.y() + size.y() * c.z()))] = 0.0f;
  }
  EdtScratch s;
  squaredDistanceTransform3d(grid, size, s);
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x) {
        int best = 1 << 30;
        for (const Vec3i& o : obstacles) best = std::min(best, (o - Vec3i(x, y, z)).squaredNorm());
        EXPECT_EQ(grid[std::size_t(x + size.x() * (y + size.y() * z))], float(best));
      }
  std::vector<float> empty(std::size_t(size.prod()), kInf);
  squaredDistanceTransform3d(empty, size, s);
  for (const float v : empty) EXPECT_EQ(v, kInf);
}

}  // namespace
}  // namespace poiplan::esdf_map
