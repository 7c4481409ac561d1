// OpenList against std::push_heap / std::pop_heap with the comparator the grid searchers used
// before it: with many equal keys, every pop must return the same node, since ties are what
// decides the order of expansion (and with it the expansions and the path) in a grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "open_list.hpp"

namespace poiplan::grid_search {
namespace {

struct StdEntry {
  std::uint64_t key;
  std::int32_t node;
};
struct StdLess {
  bool operator()(const StdEntry& a, const StdEntry& b) const { return a.key > b.key; }
};

TEST(OpenList, PopsInTheOrderOfStdHeapWithTies) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 60; ++trial) {
    // Few distinct keys (ties everywhere), mixed pushes and pops, as in a search.
    const int distinct = 1 + trial % 7;
    std::uniform_int_distribution<int> key(0, distinct);
    std::uniform_int_distribution<int> action(0, 9);
    OpenList list;
    std::vector<StdEntry> ref;
    std::int32_t next = 0;
    int compared = 0;
    for (int step = 0; step < 3000; ++step) {
      const bool pop = !ref.empty() && action(rng) < 4;
      if (pop) {
        std::pop_heap(ref.begin(), ref.end(), StdLess{});
        const StdEntry want = ref.back();
        ref.pop_back();
        const OpenList::Entry got = list.pop();
        ASSERT_EQ(got.key, want.key) << "trial " << trial << " step " << step;
        ASSERT_EQ(got.node, want.node) << "trial " << trial << " step " << step;
        ++compared;
      } else {
        // Keys that rise slowly, as f does in A*, with repeats.
        const std::uint64_t k = static_cast<std::uint64_t>(step / 50 + key(rng));
        ref.push_back({k, next});
        std::push_heap(ref.begin(), ref.end(), StdLess{});
        list.push(k, next);
        ++next;
      }
      ASSERT_EQ(list.size(), ref.size());
    }
    while (!ref.empty()) {
      std::pop_heap(ref.begin(), ref.end(), StdLess{});
      const OpenList::Entry got = list.pop();
      ASSERT_EQ(got.node, ref.back().node) << "trial " << trial << " draining";
      ref.pop_back();
      ++compared;
    }
    EXPECT_TRUE(list.empty());
    EXPECT_GT(compared, 1000);
  }
}

TEST(OpenList, SortsDistinctKeys) {
  std::mt19937_64 rng(3);
  OpenList list;
  std::vector<std::uint64_t> keys(5000);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    keys[i] = rng();
    list.push(keys[i], static_cast<std::int32_t>(i));
  }
  std::sort(keys.begin(), keys.end());
  for (const std::uint64_t k : keys) ASSERT_EQ(list.pop().key, k);
  EXPECT_TRUE(list.empty());
}

}  // namespace
}  // namespace poiplan::grid_search
