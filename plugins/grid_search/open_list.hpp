// The grid searchers' open list: a binary min-heap of (key, node) entries.
//
// It makes exactly the moves of libstdc++'s std::push_heap / std::pop_heap with the comparator
// `a.key > b.key` (sift-up on push; on pop, the hole left by the top sinks to a leaf along the
// smaller children, the right child on ties, and the last entry then rises from there), so
// entries with equal keys come out in the same order as they did from those calls: the grid
// searchers' expansions and paths are the ones of the std::push_heap version they replace
// (test_open_list.cpp checks that pop for pop against the std algorithms). Written out rather
// than calling std:: so that the order no longer depends on the standard library, and because
// the hot loop is tighter on raw indices (issue 24: the heap was about a third of an A*
// expansion's instructions).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace poiplan::grid_search {

class OpenList {
 public:
  struct Entry {
    std::uint64_t key;  ///< smaller first
    std::int32_t node;
  };

  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  void clear() { heap_.clear(); }
  /// The entries in heap order (tests).
  const std::vector<Entry>& entries() const { return heap_; }

  void push(std::uint64_t key, std::int32_t node) {
    heap_.push_back(Entry{key, node});
    Entry* a = heap_.data();
    std::size_t hole = heap_.size() - 1;
    siftUp(a, hole, 0, Entry{key, node});
  }

  /// Removes and returns the entry with the smallest key. Not on an empty list.
  Entry pop() {
    Entry* a = heap_.data();
    const std::size_t n = heap_.size();
    const Entry top = a[0];
    if (n > 1) {
      // std::pop_heap: the last entry is re-inserted from the hole the top leaves.
      const Entry value = a[n - 1];
      a[n - 1] = a[0];
      const std::size_t len = n - 1;
      std::size_t hole = 0, child = 0;
      while (child < (len - 1) / 2) {
        child = 2 * (child + 1);
        // The left child when the right one is greater (HeapLess(right, left)).
        if (a[child].key > a[child - 1].key) --child;
        a[hole] = a[child];
        hole = child;
      }
      if ((len & 1) == 0 && child == (len - 2) / 2) {
        child = 2 * (child + 1);
        a[hole] = a[child - 1];
        hole = child - 1;
      }
      siftUp(a, hole, 0, value);
    }
    heap_.pop_back();
    return top;
  }

 private:
  static void siftUp(Entry* a, std::size_t hole, std::size_t top, const Entry& value) {
    while (hole > top) {
      const std::size_t parent = (hole - 1) / 2;
      if (!(a[parent].key > value.key)) break;
      a[hole] = a[parent];
      hole = parent;
    }
    a[hole] = value;
  }

  std::vector<Entry> heap_;
};

}  // namespace poiplan::grid_search
