// Storage helpers for the maps' large per-voxel arrays.
//
// releaseStorage(): `v = {}` picks the initializer-list assignment, which empties the
// vector but keeps its capacity; swapping with a fresh vector frees it.
//
// VoxelVector: a std::vector whose storage, when it spans at least half a 2 MiB page, is
// aligned to 2 MiB and offered to the kernel for transparent huge pages
// (madvise(MADV_HUGEPAGE); in Linux's THP mode "madvise", Debian's default, only memory
// that asks gets them). A 40 x 40 x 5 m map at 0.1 m is 24 to 32 MB per array: with 4 KiB
// pages, its first fill after a reset takes 14,000 page faults, which on a virtual machine
// cost more than the map's whole distance computation (docs/performance.md "Maps"). Where
// THP is off the advice is a no-op and nothing changes.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace poiplan::map_common {

template <class T, class A>
void releaseStorage(std::vector<T, A>& v) {
  std::vector<T, A>().swap(v);
}

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = std::size_t(2) << 20;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T) - kHugePage) throw std::bad_alloc();
    const std::size_t bytes = n * sizeof(T);
    void* p = nullptr;
    // From half a huge page up: rounding up wastes at most half of what was asked for.
    if (bytes >= kHugePage / 2) {
      const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
      p = std::aligned_alloc(kHugePage, rounded);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
      if (p) madvise(p, rounded, MADV_HUGEPAGE);  // advice only: a failure changes nothing
#endif
    } else {
      p = std::malloc(bytes > 0 ? bytes : 1);
    }
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept {
    std::free(p);
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const noexcept {
    return false;
  }
};

/// Per-voxel arrays of a map.
template <class T>
using VoxelVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace poiplan::map_common
