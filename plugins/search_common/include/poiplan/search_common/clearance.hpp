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
// Paths are checked at samples no farther apart than half a voxel in travel. Without a POI
// recorder the samples are read ends first, then coarse to fine (the verdict is the same; a
// colliding segment is rejected after fewer reads); with one, from start to end, stopping at
// the first sample that is not free (its POI still recorded).
#pragma once

#include "poiplan/map.hpp"
#include "poiplan/search_common/poi_recorder.hpp"
#include "poiplan/trajectory.hpp"

namespace poiplan::search {

/// Thread safety: const methods may run concurrently if the map's queries may.
class ClearanceChecker {
 public:
  ClearanceChecker(const Map& map, double d_sear);

  /// The feasibility test of one position; records c_oc(p) into `pois` when p is in the band,
  /// and tells whether it is in `in_band`.
  bool isFree(const Vec3& p, PoiRecorder* pois = nullptr, bool* in_band = nullptr) const;
  /// Every sample of the straight segment (spacing() apart, ends included) is free.
  /// Stops at the first sample that is not (its POI is still recorded).
  bool isSegmentFree(const Vec3& a, const Vec3& b, PoiRecorder* pois = nullptr) const;
  /// Every sample of the polynomial segment is free; samples are uniform in time,
  /// spacing() apart in travel given `max_speed` (an upper bound of |v| on the segment).
  bool isSegmentFree(const PolySegment& segment, double max_speed, PoiRecorder* pois = nullptr) const;

  const Map& map() const { return map_; }
  double dSear() const { return d_sear_; }
  double spacing() const { return spacing_; }
  bool inBounds(const Vec3& p) const { return bounds_.contains(p); }

 private:
  const Map& map_;
  double d_sear_;
  double spacing_;
  double band_;
  Box3 bounds_;
};

}  // namespace poiplan::search
