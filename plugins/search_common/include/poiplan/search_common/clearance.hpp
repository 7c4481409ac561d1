// The searchers' feasibility test against a Map with the clearance d_sear
// (paper §3.3.1, CheckFeasible), shared so that every searcher means the same.
//
// A position is free when it is inside the map bounds, not inflated-occupied,
// and, for d_sear > 0, its long-term distance is at least d_sear. An invalid
// distance means the position lies outside the band, i.e. farther than d_map
// from every obstacle, which counts as free. A position is inside the band
// when its distance is valid and below the band width (a truncated ESDF reads
// exactly the band width beyond it, which is not "near an obstacle"). Since nothing beyond the band is
// known, a d_sear larger than the band is clamped to the band width.
// Unknown voxels are free (optimistic search, as the paper's long-term map).
//
// Paths are checked at samples no farther apart than half a voxel in travel. With a POI
// recorder every sample is read from start to end, stopping at the first that is not free (its
// POI still recorded). Without one, a segment's distance reads certify blocks of samples:
//
// Premise M (what the certificate assumes of the map; r = resolution): there is a 1-Lipschitz
// function D (the Euclidean distance to the obstacles the map stands for) and e_lo, e_hi >= 0
// with e_lo + e_hi <= sqrt(3) r such that wherever longTermDistance(x) is valid,
// D(x) - e_lo <= d(x) <= D(x) + e_hi, and wherever it is invalid (beyond the band),
// D(x) >= bandWidth() - e_hi. The bundled maps meet it:
//  - heuristic_map: d(x) = |x - o| for an obstacle centre o, so d >= D (e_lo = 0); o is the
//    closest obstacle of the nearest of the 8 surrounding voxel centres v, |x - v| <= sqrt(3)/2 r,
//    so d(x) <= |x - v| + D(v) <= D(x) + 2 |x - v| (e_hi = sqrt(3) r); invalid means every v is
//    beyond d_map or d(x) > d_map, either way D(x) >= d_map - sqrt(3) r;
//  - the test ReferenceMap and voxel ESDFs answer D at the voxel centre (e_lo = e_hi =
//    sqrt(3)/2 r); esdf_map interpolates the centres' D trilinearly, whose weighted mean of
//    |v_k - x| is at most sqrt(sum_axis t (1 - t)) r <= sqrt(3)/2 r (e_lo = e_hi = sqrt(3)/2 r);
//  - point_map: the exact distance to its points (e_lo = e_hi = 0).
// (esdf_map within half a voxel of the map's border, where it extends the outer centres
// unchanged, is off by up to sqrt(3) r each way; there the certificate still keeps the true
// distance D(q) >= d_sear, but a certified sample may be one that reading would reject.)
// Then a sample p that reads dhat (its distance, or the band width when invalid) makes every
// q with |q - p| <= rho = dhat - sqrt(3) r - d_sear pass the distance test:
// D(q) >= D(p) - |q - p| >= dhat - e_hi - rho = d_sear + sqrt(3) r - e_hi >= d_sear + e_lo, and
// a valid d(q) >= D(q) - e_lo >= d_sear. Such q get only the cheap tests (bounds, inflated
// occupancy). The verdict is that of reading every sample
// (ClearanceChecker.SegmentVerdictsEqualReadingEverySampleInOrder); the ends are read first.
#pragma once

#include "poiplan/map.hpp"
#include "poiplan/search_common/poi_recorder.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan::search {

/// Thread safety: const methods may run concurrently if the map's queries may.
class ClearanceChecker {
 public:
  ClearanceChecker(const MapQueries& map, double d_sear);

  /// The feasibility test of one position; records c_oc(p) into `pois` when p is in the band,
  /// and tells whether it is in `in_band`.
  bool isFree(const Vec3& p, PoiRecorder* pois = nullptr, bool* in_band = nullptr) const;
  /// Every sample of the straight segment (spacing() apart, ends included) is free.
  /// Stops at the first sample that is not (its POI is still recorded).
  bool isSegmentFree(const Vec3& a, const Vec3& b, PoiRecorder* pois = nullptr) const;
  /// Every sample of the polynomial segment is free; samples are uniform in time,
  /// spacing() apart in travel given `max_speed` (an upper bound of |v| on the segment).
  bool isSegmentFree(const PolySegment& segment, double max_speed, PoiRecorder* pois = nullptr) const;

  const MapQueries& map() const { return map_; }
  double dSear() const { return d_sear_; }
  double spacing() const { return spacing_; }
  bool inBounds(const Vec3& p) const { return bounds_.contains(p); }

 private:
  /// One sample read in full: -infinity when it is not free, else the radius (>= 0) around it
  /// within which every position passes the distance test (premise M).
  double readCertifying(const Vec3& p) const;
  /// Samples at(0..n), at most `step` apart in travel: every one is free.
  template <class At>
  bool allFreeCertified(int n, double step, At at) const;

  const MapQueries& map_;
  double d_sear_;
  double spacing_;
  double band_;
  double slack_;  ///< sqrt(3) r: e_lo + e_hi of premise M
  Box3 bounds_;
};

}  // namespace poiplan::search
