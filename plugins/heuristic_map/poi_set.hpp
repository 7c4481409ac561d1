// The short-term map (paper §3.2.1): points of interest, deduplicated by voxel,
// with the nearest-POI query of Eq. (1), d_S(x) = min_i |x - i|.
//
// Two structures answer the query behind one interface, chosen by count: a
// vectorised linear scan over the POIs (structure of arrays, single precision,
// the winner decided in double) while there are at most `scan_max` POIs, and a
// nanoflann k-d tree above (benchmarks/bench_maps.cpp BM_PoiQuery; docs/maps.md
// gives the crossover). The paper rebuilds its k-d tree whenever POIs are added;
// so does commit() here.
//
// Thread safety: nearest() may run concurrently; the rest need exclusive access.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "point_kdtree.hpp"
#include "poiplan/types.hpp"

namespace poiplan::heuristic_map {

class PoiSet {
 public:
  enum class Method { kScan, kKdTree };
  struct Nearest {
    Vec3 point{Vec3::Zero()};  ///< the nearest POI
    double sq_distance = 0.0;  ///< [m^2]
  };

  /// `scan_max`: the largest count answered by the scan; `anchor_W`: a point near the
  /// POIs, subtracted before the single-precision scan so it keeps its accuracy.
  explicit PoiSet(std::size_t scan_max = 0, const Vec3& anchor_W = Vec3::Zero());

  /// Adds the POI `centre_W` of voxel `voxel`; false when that voxel is already a POI.
  /// Call commit() after a batch of inserts and before querying.
  bool insert(std::uint32_t voxel, const Vec3& centre_W);
  /// Rebuilds the search structure for the POIs inserted so far.
  void commit();
  void clear();
  /// Clears and moves the anchor.
  void reset(const Vec3& anchor_W) {
    clear();
    anchor_ = anchor_W;
  }

  std::size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }
  const PointList& points() const { return points_; }
  Method method() const { return points_.size() <= scan_max_ ? Method::kScan : Method::kKdTree; }
  /// False when there are no (committed) POIs.
  bool nearest(const Vec3& p_W, Nearest* out) const;
  std::size_t memoryBytes() const;

 private:
  std::size_t scan_max_;
  Vec3 anchor_;
  PointList points_;
  std::unordered_set<std::uint32_t> voxels_;
  std::vector<float> x_, y_, z_;  ///< anchor-relative, padded with +inf to the vector width
  map_common::PointKdTree tree_;
  std::size_t committed_ = 0;
};

/// Index of the point nearest to (px, py, pz) among n points in structure-of-arrays
/// form, n a multiple of 8 (pad with +inf); the lowest index wins ties. Exposed for tests
/// and benchmarks.
std::uint32_t nearestByScan(const float* x, const float* y, const float* z, std::size_t n, float px,
                            float py, float pz);

}  // namespace poiplan::heuristic_map
