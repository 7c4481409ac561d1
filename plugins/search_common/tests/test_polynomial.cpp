#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "poiplan/search_common/polynomial.hpp"

namespace poiplan::search {
namespace {

Polynomial fromRoots(const std::vector<double>& roots, double lead) {
  Polynomial p;
  p.degree = 0;
  p.c[0] = lead;
  for (double r : roots) {
    Polynomial q;
    q.degree = p.degree + 1;
    for (int k = 0; k <= p.degree; ++k) {
      q.c[static_cast<std::size_t>(k + 1)] += p.c[static_cast<std::size_t>(k)];
      q.c[static_cast<std::size_t>(k)] -= r * p.c[static_cast<std::size_t>(k)];
    }
    p = q;
  }
  return p;
}

TEST(Polynomial, FindsEverySimpleRootOfRandomPolynomials) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> root(-5.0, 5.0), lead(0.1, 10.0);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = 1 + trial % 7;
    std::vector<double> roots;
    for (int i = 0; i < n; ++i) roots.push_back(root(rng));
    std::sort(roots.begin(), roots.end());
    // Skip near-double roots: their separation is below what the test can ask for.
    bool separated = true;
    for (int i = 0; i + 1 < n; ++i) separated &= roots[i + 1] - roots[i] > 1e-2;
    if (!separated) continue;
    const Polynomial p = fromRoots(roots, (trial % 2 ? 1 : -1) * lead(rng));
    const RootList found = realRoots(p, -6.0, 6.0);
    ASSERT_EQ(found.count, n) << "trial " << trial;
    for (int i = 0; i < n; ++i) EXPECT_NEAR(found.values[static_cast<std::size_t>(i)], roots[static_cast<std::size_t>(i)], 1e-7);
  }
}

TEST(Polynomial, RestrictsToTheInterval) {
  const Polynomial p = fromRoots({-2.0, 0.5, 3.0}, 1.0);
  const RootList found = realRoots(p, 0.0, 2.0);
  ASSERT_EQ(found.count, 1);
  EXPECT_NEAR(found.values[0], 0.5, 1e-12);
}

TEST(Polynomial, ReportsADoubleRootOnce) {
  const Polynomial p = fromRoots({1.0, 1.0, -1.0}, 2.0);
  const RootList found = realRoots(p, -3.0, 3.0);
  ASSERT_EQ(found.count, 2);
  EXPECT_NEAR(found.values[0], -1.0, 1e-9);
  EXPECT_NEAR(found.values[1], 1.0, 1e-6);
}

TEST(Polynomial, NoRealRoots) {
  Polynomial p;
  p.degree = 2;
  p.c = {{1.0, 0.0, 1.0}};  // t^2 + 1
  EXPECT_EQ(realRoots(p, -10, 10).count, 0);
  Polynomial c;  // a constant
  c.c[0] = 3.0;
  EXPECT_EQ(realRoots(c, -10, 10).count, 0);
}

}  // namespace
}  // namespace poiplan::search
