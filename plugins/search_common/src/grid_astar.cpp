#include "poiplan/search_common/grid_astar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace poiplan::search {

int GridDirections::indexOf(const Vec3i& d) {
  if (d.cwiseAbs().maxCoeff() > 1 || d.isZero()) return -1;
  const int i = (d.z() + 1) * 9 + (d.y() + 1) * 3 + (d.x() + 1);
  return i < 13 ? i : i - 1;  // index 13 would be (0, 0, 0)
}

const GridDirections& GridDirections::get() {
  static const GridDirections dirs = [] {
    GridDirections d;
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          const Vec3i o(x, y, z);
          const int i = indexOf(o);
          if (i < 0) continue;
          d.offset[i] = o;
          d.nonzero[i] = std::abs(x) + std::abs(y) + std::abs(z);
          d.length[i] = std::sqrt(static_cast<double>(d.nonzero[i]));
        }
    return d;
  }();
  return dirs;
}

std::int64_t grid_cost::floorOf(double cells_) {
  if (!(cells_ > 0.0)) return 0;
  const double units = std::floor(cells_ * 1048576.0);
  if (!(units < static_cast<double>(kUnreachable))) return kUnreachable;
  return static_cast<std::int64_t>(units);
}

void MonotoneOpenList::clear() {
  for (auto& b : bucket_) b.clear();
  for (auto& l : least_) l = std::numeric_limits<std::uint64_t>::max();
  used_ = 0;
  last_ = 0;
  size_ = 0;
  seq_ = 0;
}

void MonotoneOpenList::refill() {
  // size_ > 0 and bucket 0 is empty: some bucket b > 0 holds an entry.
  const int i = __builtin_ctzll(used_) + 1;
  std::vector<Entry>& from = bucket_[i];
  last_ = least_[i];
  least_[i] = std::numeric_limits<std::uint64_t>::max();
  used_ &= ~(std::uint64_t{1} << (i - 1));
  // Every entry of bucket i agrees with the new last key above bit i - 1: it lands below i.
  for (const Entry& e : from) place(e);
  from.clear();
  // The entries of the new last key, in push order (sequence numbers are compared modulo 2^32).
  // An insertion sort: the moved entries come mostly in push order already (runs appended by
  // pushes and by earlier moves), so it costs little more than a pass.
  std::vector<Entry>& front = bucket_[0];
  Entry* a = front.data();
  const std::size_t n = front.size();
  for (std::size_t k = 1; k < n; ++k) {
    const Entry e = a[k];
    std::size_t j = k;
    while (j > 0 && static_cast<std::int32_t>(e.seq - a[j - 1].seq) < 0) {
      a[j] = a[j - 1];
      --j;
    }
    a[j] = e;
  }
}

void GridCells::reset(const Vec3i& dims) {
  const std::size_t n = static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) *
                        static_cast<std::size_t>(dims.z());
  if (dims != dims_ || state_.size() != n) {
    dims_ = dims;
    state_.assign(n, 0);
    node_.assign(n, -1);
    generation_ = 0;
  }
  for (int d = 0; d < 26; ++d) {
    const Vec3i& o = GridDirections::get().offset[d];
    delta_[d] = (static_cast<std::int64_t>(o.z()) * dims_.y() + o.y()) * dims_.x() + o.x();
  }
  if (++generation_ > kGenerations) {
    std::fill(state_.begin(), state_.end(), 0);
    generation_ = 1;
  }
}

}  // namespace poiplan::search
