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
  const MapQueries& map = checker.map();
  origin_ = map.bounds().min();
  resolution_ = map.resolution();
  Vec3i dims;
  for (int i = 0; i < 3; ++i)
    dims[i] = std::max(1, static_cast<int>(std::ceil(map.bounds().sizes()[i] / resolution_ - 1e-9)));
  const std::size_t cells = static_cast<std::size_t>(dims.x()) * dims.y() * dims.z();
  if (dims != dims_ || state_.size() != cells) {
    dims_ = dims;
    state_.assign(cells, 0);
    node_.assign(cells, -1);
    generation_ = 0;
  }
  for (int d = 0; d < 26; ++d) {
    const Vec3i& o = Directions::get().offset[d];
    delta_[d] = (static_cast<std::int64_t>(o.z()) * dims_.y() + o.y()) * dims_.x() + o.x();
  }
  band_ = map.bandWidth();
  d_sear_ = checker.dSear();
  open_test_ = map.bandWidth() - std::sqrt(3.0) * resolution_ >= checker.dSear() &&
               std::isfinite(map.bandWidth());
  if (++generation_ > kGenerations) {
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
  std::uint8_t s = static_cast<std::uint8_t>(generation_ << kGenerationShift);
  // Blocked by the bounds or the inflated occupancy: the same verdict as isFree() without the
  // distance read (its band membership is not needed: such a cell is never expanded, except
  // the start or the goal, which evaluateFully() reads in full).
  const MapQueries& map = checker_->map();
  if (!checker_->inBounds(p) || map.isInflatedOccupied(p)) return s | kBlocked;
  // The rest of ClearanceChecker::isFree: the distance test and the band membership.
  const DistanceResult d = map.longTermDistance(p);
  if (d.valid && d.distance < band_) s |= kInBand;
  if (d_sear_ > 0.0 && d.valid && d.distance < d_sear_) s |= kBlocked;
  return s;
}

void SearchGrid::evaluateFully(const Vec3i& c) {
  if (!inside(c)) return;
  const Vec3 p = centre(c);
  std::uint8_t s = static_cast<std::uint8_t>(generation_ << kGenerationShift);
  bool in_band = false;
  if (!checker_->isFree(p, nullptr, &in_band)) s |= kBlocked;
  if (in_band) s |= kInBand;
  state_[static_cast<std::size_t>(linear(c))] = s;
}

}  // namespace poiplan::grid_search
