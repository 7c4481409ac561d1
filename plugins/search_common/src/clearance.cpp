#include "poiplan/search_common/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace poiplan::search {
namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
Vec3 positionAt(const PolySegment& s, double t) {
  const auto& c = s.coeffs;
  return ((((c[5] * t + c[4]) * t + c[3]) * t + c[2]) * t + c[1]) * t + c[0];
}

}  // namespace

ClearanceChecker::ClearanceChecker(const MapQueries& map, double d_sear)
    : map_(map),
      d_sear_(std::min(std::max(0.0, d_sear), map.bandWidth())),
      spacing_(0.5 * map.resolution()),
      band_(map.bandWidth()),
      slack_(std::sqrt(3.0) * map.resolution() + 1e-9),
      bounds_(map.bounds()) {}

double ClearanceChecker::readCertifying(const Vec3& p) const {
  if (!bounds_.contains(p) || map_.isInflatedOccupied(p)) return -kInfinity;
  // Without a clearance the distance is not part of the test: nothing to read or certify.
  if (!(d_sear_ > 0.0)) return kInfinity;
  const DistanceResult d = map_.longTermDistance(p);
  if (d.valid && d.distance < d_sear_) return -kInfinity;
  // Premise M (header): D(p) >= dhat - e_hi with dhat the distance read, or the band width when
  // it is invalid. For |q - p| <= rho = dhat - slack - d_sear, D(q) >= D(p) - |q - p| (D is
  // 1-Lipschitz) >= d_sear + slack - e_hi >= d_sear + e_lo, so a valid d(q) >= D(q) - e_lo
  // >= d_sear: q passes the distance test without being read.
  const double dhat = d.valid ? d.distance : band_;
  return std::max(0.0, dhat - slack_ - d_sear_);
}

template <class At>
bool ClearanceChecker::allFreeCertified(int n, double step, At at) const {
  // The samples i = 0..n, at most `step` apart in travel, so |at(i) - at(j)| <= step |i - j|.
  // A read of sample m that certifies a radius rho covers i with |i - m| <= rho / step; those
  // still get the cheap tests (bounds, inflated occupancy). The ends are read first (a primitive
  // that runs into a wall usually ends in it), then the middle of what is left, depth first.
  auto cover = [&](double rho) {
    if (!(step > 0.0) || rho >= step * n) return n;
    return static_cast<int>(rho / step);
  };
  auto cheapFree = [&](int lo, int hi, int skip) {
    for (int i = lo; i <= hi; ++i) {
      if (i == skip) continue;
      const Vec3 q = at(i);
      if (!bounds_.contains(q) || map_.isInflatedOccupied(q)) return false;
    }
    return true;
  };
  const double r_end = readCertifying(at(n));
  if (r_end < 0.0) return false;
  const int k_end = cover(r_end);
  if (k_end >= n) return cheapFree(0, n - 1, n);
  const double r0 = readCertifying(at(0));
  if (r0 < 0.0) return false;
  const int k0 = cover(r0);
  if (!cheapFree(std::max(0, n - k_end), n - 1, n)) return false;
  if (!cheapFree(1, std::min(k0, n), 0)) return false;
  // Intervals of samples neither read nor covered; depth first, so at most 2 per level.
  struct Span { int lo, hi; };
  Span stack[2 * 32 + 2];
  int top = 0;
  if (k0 + 1 <= n - k_end - 1) stack[top++] = {k0 + 1, n - k_end - 1};
  while (top > 0) {
    const Span s = stack[--top];
    const int m = s.lo + (s.hi - s.lo) / 2;
    const double rho = readCertifying(at(m));
    if (rho < 0.0) return false;
    const int k = cover(rho);
    const int lo = std::max(s.lo, m - k), hi = std::min(s.hi, m + k);
    if (!cheapFree(lo, hi, m)) return false;
    if (hi + 1 <= s.hi) stack[top++] = {hi + 1, s.hi};
    if (s.lo <= lo - 1) stack[top++] = {s.lo, lo - 1};
  }
  return true;
}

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
  if (!pois)  // nothing to record: certified blocks, the same verdict as every sample
    return allFreeCertified(n, length / n, [&](int i) {
      return Vec3(a + (static_cast<double>(i) / n) * (b - a));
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
  if (!pois)  // nothing to record: certified blocks, the same verdict as every sample
    return allFreeCertified(n, max_speed * T / n, [&](int i) {
      return positionAt(segment, T * static_cast<double>(i) / n);
    });
  for (int i = 0; i <= n; ++i) {
    if (!isFree(positionAt(segment, T * static_cast<double>(i) / n), pois)) return false;
  }
  return true;
}

}  // namespace poiplan::search
