// The paper's heuristic map (§3.2): a long-term log-odds occupancy grid with an
// incrementally updated distance band of width d_map (DistanceBand), and a
// short-term set of POIs (PoiSet) that supplies distance beyond the band.
//
// distance(p) is the fused d_hat of Eq. (2) with the blend of Eq. (3):
//   d_L(p) = min |p - c_oc(v)| over the 8 voxels v whose centres surround p, where
//            c_oc(v) is the closest obstacle voxel centre the band stores for v; it
//            exists where d_L(p) <= d_map (source kLongTerm);
//   alpha  = clip((d_map - d_L) / w, 0, 1); d_hat = alpha d_L + (1 - alpha) d_S where
//            d_S is the distance to the nearest POI (kBlended, or kLongTerm when
//            alpha = 1 or there are no POIs);
//   beyond the band d_hat = d_S (kShortTerm); with no POIs nothing is known there:
//            invalid, zero gradient, kNone. Out of the grid: invalid too.
// Gradients are analytic everywhere: (p - c) / |p - c| for each part, and the
// product rule through alpha inside the blend (grad alpha = -grad d_L / w).
//
// Memory: 3 bytes of occupancy + 4 bytes of band per voxel = 7 bytes.
//
// Thread safety: const queries may run concurrently with each other, never with
// a mutating call (as every Map).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "distance_band.hpp"
#include "map_params.hpp"
#include "occupancy_grid.hpp"
#include "occupancy_map.hpp"
#include "poi_set.hpp"
#include "poiplan/map.hpp"
#include "poiplan/params.hpp"

namespace poiplan::heuristic_map {

/// Parameters of the heuristic map (declared in heuristicMapSchema(); docs/maps.md).
struct HeuristicMapConfig {
  map_common::OccupancyConfig occupancy;
  double d_map = 0.5;        ///< [m] band width: the paper's value (Table 1)
  double blend_width = 0.1;  ///< [m] w of Eq. (3): one voxel, the narrowest band that blends
  double inflation = 0.1;    ///< [m] collision-check inflation, one voxel
  /// POI counts up to this are answered by the scan, larger ones by the k-d tree.
  std::size_t poi_scan_max = 512;

  /// @throw ConfigError naming the values that do not fit together and the fix.
  void validate() const;
};

ParamSchema heuristicMapSchema();
/// @throw ConfigError from validate().
HeuristicMapConfig heuristicMapConfig(const ParamSet& params);

class HeuristicMap final : public map_common::OccupancyMap, public PoiMemory {
 public:
  static constexpr double kBandEdgeTolerance = 1e-9;  ///< [m]

  HeuristicMap(const ParamSet& params, const PluginContext& context);
  explicit HeuristicMap(const HeuristicMapConfig& config);

  void reset(const Box3& bounds_W) override;
  bool isInflatedOccupied(const Vec3& p_W) const override;
  /// Reads the band's rows directly (VoxelGrid::forEachBlockVoxel): the same answers as
  /// isInflatedOccupied at every point, at a few instructions a voxel.
  void inflatedOccupancyBlock(const Vec3& first_W, const Vec3i& size,
                              std::uint8_t* out) const override;
  DistanceResult distance(const Vec3& p_W) const override;
  DistanceResult longTermDistance(const Vec3& p_W) const override;
  std::optional<Vec3> closestObstacle(const Vec3& p_W) const override;

  std::size_t addPois(const PointList& pois_W) override;
  void clearPois() override { pois_.clear(); }
  PoiMemory* pois() override { return this; }

  double bandWidth() const override { return config_.d_map; }
  MapStats stats() const override;

  /// d_S of Eq. (1) alone: the nearest POI (kShortTerm), invalid without POIs.
  DistanceResult shortTermDistance(const Vec3& p_W) const;
  /// longTermDistance() computed by the plain loop over the 8 corners, never vectorised: the
  /// reference the fast query is tested against bit for bit.
  DistanceResult longTermDistanceByPlainLoop(const Vec3& p_W) const;
  const HeuristicMapConfig& config() const { return config_; }
  const DistanceBand& band() const { return band_; }
  /// Forces how the band applies changes (tests, benchmarks); kAuto by default.
  void setBandMethod(DistanceBand::Method method) { band_.setMethod(method); }
  const PoiSet& pois() const { return pois_; }

 private:
  /// isInflatedOccupied of voxel `index`: in the band within the inflation radius.
  bool inflatedAt(std::uint32_t index) const {
    const DistanceBand::Cell& c = band_.cell(index);
    return c.known() && c.sqDistance() <= inflationSq();
  }
  struct BandHit {
    double distance = 0.0;  ///< [m]
    Vec3 obstacle{Vec3::Zero()};
  };
  /// The cell of the band's lattice around a query: p in voxel units, its first corner and
  /// that corner's index, and p relative to the corner's centre.
  struct QueryCell {
    double ux, uy, uz;
    int x0, y0, z0;
    std::uint32_t base;
    float fx, fy, fz;
  };
  /// False when p is outside the grid (or not finite).
  [[gnu::always_inline]] inline bool queryCell(const Vec3& p_W, QueryCell* q) const;
  /// The answer for corner `winner` of q's cell, whose band cell is c: the distance in double.
  [[gnu::always_inline]] inline std::optional<BandHit> hitOf(const QueryCell& q, int winner,
                                                             DistanceBand::Cell c) const;
  /// d_L(p) and its c_oc where d_L(p) <= d_map; kPlain: by the plain loop over the corners
  /// (what the vectorised path must equal bit for bit).
  template <bool kPlain>
  [[gnu::always_inline]] inline std::optional<BandHit> nearestInBand(const Vec3& p_W) const;
  /// The plain loop (out of line: the fast path then needs fewer registers).
  [[gnu::noinline]] std::optional<BandHit> nearestInBandPlain(const Vec3& p_W) const;
  /// longTermDistance() (kPlain = false, inlined into distance() too) or the plain loop's.
  template <bool kPlain>
  [[gnu::always_inline]] inline DistanceResult longTermDistanceImpl(const Vec3& p_W) const;
  void applyChanges(const map_common::OccupancyChanges& changes) override;
  void shiftLayers(const map_common::VoxelGrid& before, const Vec3i& shift) override;

  HeuristicMapConfig config_;
  DistanceBand band_;
  PoiSet pois_;
  /// nearestInBand(): the 8 corners' coordinates relative to the first and their index steps.
  std::array<std::array<int, 3>, 8> corner_offsets_{};
  std::array<std::uint32_t, 8> corner_steps_{};
  alignas(16) std::array<std::int32_t, 24> corner_lanes_{};  ///< corner_offsets_ as SSE lanes
  double inv_resolution_ = 1.0;
  std::array<double, 3> dims_{};     ///< the grid's dims as doubles (nearestInBand's bounds test)
  std::array<int, 3> corner_max_{};  ///< the largest first corner per axis: max(dim - 2, 0)
  bool quad_loads_ = false;          ///< corners k and k + 1 adjacent in storage (dims.x > 1)
};

}  // namespace poiplan::heuristic_map
