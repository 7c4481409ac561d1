#include "poiplan/search_common/clearance.hpp"

#include <algorithm>
#include <cmath>

namespace poiplan::search {
namespace {
Vec3 positionAt(const PolySegment& s, double t) {
  const auto& c = s.coeffs;
  return ((((c[5] * t + c[4]) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0];
}

/// free(i) for every i in 0..n, the ends first, then coarse to fine (the odd multiples of each
/// power of two, the largest first): the verdict needs every sample, but a segment that runs
/// into an obstacle meets it after a few reads instead of after half of them on average.
template <class Free>
bool allFreeCoarseToFine(int n, Free free) {
  if (!free(n) || !free(0)) return false;
  int step = 1;
  while (2 * step < n) step *= 2;
  for (; step >= 1; step /= 2)
    for (int i = step; i < n; i += 2 * step)
      if (!free(i)) return false;
  return true;
}
}  // namespace

ClearanceChecker::ClearanceChecker(const Map& map, double d_sear)
    : map_(map),
      d_sear_(std::min(std::max(0.0, d_sear), map.bandWidth())),
      spacing_(0.5 * map.resolution()),
      band_(map.bandWidth()),
      bounds_(map.bounds()) {}

bool ClearanceChecker::isFree(const Vec3& p, PoiRecorder* pois, bool* in_band) const {
  if (in_band) *in_band = false;
  if (!bounds_.contains(p)) return false;
  const DistanceResult d = map_.longTermDistance(p);
  // Inside the band (a truncated field reads exactly the band width beyond it): this sample
  // approaches obstacles, so its closest voxel is a POI.
  const bool near = d.valid && d.distance < band_;
  if (in_band) *in_band = near;
  if (near && pois) pois->recordNear(p);
  if (map_.isInflatedOccupied(p)) return false;
  if (d_sear_ > 0.0 && d.valid && d.distance < d_sear_) return false;
  return true;
}

bool ClearanceChecker::isSegmentFree(const Vec3& a, const Vec3& b, PoiRecorder* pois) const {
  const double length = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(length / spacing_)));
  if (!pois)  // nothing to record: any order gives the same verdict
    return allFreeCoarseToFine(n, [&](int i) {
      return isFree(a + (static_cast<double>(i) / n) * (b - a));
    });
  for (int i = 0; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    if (!isFree(a + f * (b - a), pois)) return false;
  }
  return true;
}

bool ClearanceChecker::isSegmentFree(const PolySegment& segment, double max_speed,
                                     PoiRecorder* pois) const {
  const double T = std::max(0.0, segment.duration);
  const int n = std::max(1, static_cast<int>(std::ceil(max_speed * T / spacing_)));
  if (!pois)  // nothing to record: any order gives the same verdict
    return allFreeCoarseToFine(n, [&](int i) {
      return isFree(positionAt(segment, T * static_cast<double>(i) / n));
    });
  for (int i = 0; i <= n; ++i) {
    if (!isFree(positionAt(segment, T * static_cast<double>(i) / n), pois)) return false;
  }
  return true;
}

}  // namespace poiplan::search
