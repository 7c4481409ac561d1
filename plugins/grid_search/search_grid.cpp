#include "search_grid.hpp"

#include <algorithm>
#include <cmath>

namespace poiplan::grid_search {

int Directions::indexOf(const Vec3i& d) {
  if (d.cwiseAbs().maxCoeff() > 1 || d.isZero()) return -1;
  const int i = (d.z() + 1) * 9 + (d.y() + 1) * 3 + (d.x() + 1);
  return i < 13 ? i : i - 1;  // index 13 would be (0, 0, 0)
}

const Directions& Directions::get() {
  static const Directions dirs = [] {
    Directions d;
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

void SearchGrid::reset(const search::ClearanceChecker& checker) {
  checker_ = &checker;
  const Map& map = checker.map();
  origin_ = map.bounds().min();
  resolution_ = map.resolution();
  Vec3i dims;
  for (int i = 0; i < 3; ++i)
    dims[i] = std::max(1, static_cast<int>(std::ceil(map.bounds().sizes()[i] / resolution_ - 1e-9)));
  const std::size_t cells = static_cast<std::size_t>(dims.x()) * dims.y() * dims.z();
  if (dims != dims_ || state_.size() != cells) {
    dims_ = dims;
    state_.assign(cells, 0);
    generation_ = 0;
  }
  open_test_ = map.bandWidth() - std::sqrt(3.0) * resolution_ >= checker.dSear() &&
               std::isfinite(map.bandWidth());
  if (++generation_ > 63) {
    std::fill(state_.begin(), state_.end(), 0);
    generation_ = 1;
  }
}

Vec3i SearchGrid::cellOf(const Vec3& p) const {
  Vec3i c;
  for (int i = 0; i < 3; ++i)
    c[i] = std::clamp(static_cast<int>(std::floor((p[i] - origin_[i]) / resolution_)), 0,
                      dims_[i] - 1);
  return c;
}

std::uint8_t SearchGrid::evaluate(const Vec3i& c) const {
  const Vec3 p = centre(c);
  std::uint8_t s = static_cast<std::uint8_t>(generation_ << 2);
  bool in_band = false;
  if (!checker_->isFree(p, nullptr, &in_band)) s |= kBlocked;
  if (in_band) s |= kInBand;
  return s;
}

std::size_t CellTable::slotOf(std::int64_t key) const {
  // Fibonacci hashing of the linear index.
  return static_cast<std::size_t>((static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ull) >> 20) & mask_;
}

void CellTable::grow() {
  const std::size_t capacity = keys_.empty() ? 4096 : 2 * keys_.size();
  std::vector<std::int64_t> keys(capacity, -1);
  std::vector<std::int32_t> values(capacity, -1);
  keys.swap(keys_);
  values.swap(values_);
  mask_ = capacity - 1;
  std::vector<std::size_t> used;
  used.reserve(used_.size());
  for (std::size_t old : used_) {
    std::size_t s = slotOf(keys[old]);
    while (keys_[s] != -1) s = (s + 1) & mask_;
    keys_[s] = keys[old];
    values_[s] = values[old];
    used.push_back(s);
  }
  used_.swap(used);
}

std::int32_t& CellTable::at(std::int64_t key, bool* inserted) {
  if (2 * (used_.size() + 1) > keys_.size()) grow();
  std::size_t s = slotOf(key);
  while (keys_[s] != -1 && keys_[s] != key) s = (s + 1) & mask_;
  *inserted = keys_[s] == -1;
  if (*inserted) {
    keys_[s] = key;
    values_[s] = -1;
    used_.push_back(s);
  }
  return values_[s];
}

void CellTable::clear() {
  for (std::size_t s : used_) keys_[s] = -1;
  used_.clear();
}

}  // namespace poiplan::grid_search
