#include "search_grid.hpp"

#include <algorithm>
#include <cmath>

namespace poiplan::grid_search {

void SearchGrid::reset(const search::ClearanceChecker& checker, search::GridCells& cells) {
  checker_ = &checker;
  cells_ = &cells;
  const MapQueries& map = checker.map();
  origin_ = map.bounds().min();
  resolution_ = map.resolution();
  Vec3i dims;
  for (int i = 0; i < 3; ++i)
    dims[i] = std::max(1, static_cast<int>(std::ceil(map.bounds().sizes()[i] / resolution_ - 1e-9)));
  cells.reset(dims);
  band_ = map.bandWidth();
  d_sear_ = checker.dSear();
  open_test_ = map.bandWidth() - std::sqrt(3.0) * resolution_ >= checker.dSear() &&
               std::isfinite(map.bandWidth());
}

Vec3i SearchGrid::cellOf(const Vec3& p) const {
  Vec3i c;
  for (int i = 0; i < 3; ++i)
    c[i] = std::clamp(static_cast<int>(std::floor((p[i] - origin_[i]) / resolution_)), 0,
                      dims()[i] - 1);
  return c;
}

std::uint8_t SearchGrid::evaluate(const Vec3i& c) const {
  const Vec3 p = centre(c);
  // Blocked by the bounds or the inflated occupancy: the same verdict as isFree() without the
  // distance read (its band membership is not needed: such a cell is never expanded, except
  // the start or the goal, which evaluateFully() reads in full).
  const MapQueries& map = checker_->map();
  if (!checker_->inBounds(p) || map.isInflatedOccupied(p)) return kBlocked;
  // The rest of ClearanceChecker::isFree: the distance test and the band membership.
  std::uint8_t s = 0;
  const DistanceResult d = map.longTermDistance(p);
  if (d.valid && d.distance < band_) s |= kInBand;
  if (d_sear_ > 0.0 && d.valid && d.distance < d_sear_) s |= kBlocked;
  return s;
}

void SearchGrid::evaluateFully(const Vec3i& c) {
  if (!inside(c)) return;
  std::uint8_t s = 0;
  bool in_band = false;
  if (!checker_->isFree(centre(c), nullptr, &in_band)) s |= kBlocked;
  if (in_band) s |= kInBand;
  cells_->store(linear(c), s);
}

}  // namespace poiplan::grid_search
