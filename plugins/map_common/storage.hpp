// Releasing a vector's storage. `v = {}` picks the initializer-list assignment, which
// empties the vector but keeps its capacity; swapping with a fresh vector frees it.
#pragma once

#include <vector>

namespace poiplan::map_common {

template <class T>
void releaseStorage(std::vector<T>& v) {
  std::vector<T>().swap(v);
}

}  // namespace poiplan::map_common
