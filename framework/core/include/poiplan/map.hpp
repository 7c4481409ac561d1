// The Map interfaces (DESIGN.md "The three interfaces"; paper §3.2).
//
// A map plugin has three faces, each its own interface:
// - `MapQueries`: the read-only questions (occupancy, inflated occupancy, distance and gradient,
//   closest obstacle, layout). Searchers, optimizers, the safety check and the renderers take
//   `const MapQueries&`, so nothing they are given can change the map.
// - `MapUpdates`: the fusion. A map is built empty from its parameters, then `reset(bounds)`
//   allocates it over a box of the world; it fuses sensor frames (`insertFrame`, raycasting) or a
//   known scene (`insertObstacles`).
// - `PoiMemory`, optional: the short-term POI set of maps that keep one (the heuristic map),
//   reached through `Map::pois()`, which is nullptr for the others; the sequential planner then
//   runs a single pass.
// `Map` is the plugin's type: a Component with the first two faces, its statistics and `pois()`.
//
// Thread safety: const queries may run concurrently with each other, never with a mutating call.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "poiplan/component.hpp"
#include "poiplan/types.hpp"

namespace poiplan {

enum class Occupancy : std::uint8_t { kUnknown, kFree, kOccupied, kOutOfBounds };
const char* toString(Occupancy occupancy);

/// One sensor measurement: sensor pose in the world and the measured end points.
struct SensorFrame {
  Eigen::Isometry3d T_W_S = Eigen::Isometry3d::Identity();
  PointList points_W;       ///< ray end points in the world frame (hits)
  double max_range = 5.0;   ///< [m] a point farther than this is a miss at max_range
};

/// Where a distance answer came from.
enum class DistanceSource : std::uint8_t {
  kNone,      ///< nothing known here: distance invalid, gradient zero
  kLongTerm,  ///< the long-term band d_L (exact inside d_map)
  kBlended,   ///< Eq. (3) blend of long-term and short-term
  kShortTerm, ///< POI proxy d_S
  kField,     ///< a full distance field (ESDF, point map)
};
const char* toString(DistanceSource source);

struct DistanceResult {
  double distance = 0.0;         ///< [m] distance to the nearest obstacle (when valid)
  Vec3 gradient{Vec3::Zero()};   ///< d distance / d x, unit length where exact
  bool valid = false;
  DistanceSource source = DistanceSource::kNone;
};

/// Counters a map reports for benchmarks and reports.
struct MapStats {
  std::size_t voxels = 0;
  std::size_t occupied_voxels = 0;
  std::size_t pois = 0;
  std::size_t memory_bytes = 0;
  double last_update_ms = 0.0;
  /// The parts of last_update_ms (0 where a map does not split them): the occupancy update
  /// (raycasting a frame, or setting the points of a known scene) and the distance layer's
  /// upkeep (band, ESDF or points, and the brick index) for what changed.
  double last_occupancy_ms = 0.0;
  double last_distance_ms = 0.0;
  std::size_t last_changed_voxels = 0;  ///< voxels whose occupied state flipped in that update
  /// A rolling map's window: the part of last_update_ms spent moving it (clearing what left,
  /// updating the distance layer for it; 0 when it did not move), and moves since reset.
  double last_move_ms = 0.0;
  std::size_t window_moves = 0;
};

/// Calls `visit(name, value)` for each field of `s` in the order above: the one list every
/// writer of map statistics uses (the plan and fly summaries, the Python module), so that a new
/// field reaches all of them.
template <class Visitor>
void forEachField(const MapStats& s, Visitor&& visit) {
  visit("voxels", s.voxels);
  visit("occupied_voxels", s.occupied_voxels);
  visit("pois", s.pois);
  visit("memory_bytes", s.memory_bytes);
  visit("last_update_ms", s.last_update_ms);
  visit("last_occupancy_ms", s.last_occupancy_ms);
  visit("last_distance_ms", s.last_distance_ms);
  visit("last_changed_voxels", s.last_changed_voxels);
  visit("last_move_ms", s.last_move_ms);
  visit("window_moves", s.window_moves);
}

/// The read-only questions a map answers. Every answer is in the world frame.
class MapQueries {
 public:
  virtual ~MapQueries();

  virtual Occupancy occupancy(const Vec3& p_W) const = 0;
  /// True when p lies in an occupied voxel after inflation (the collision check).
  virtual bool isInflatedOccupied(const Vec3& p_W) const = 0;
  /// isInflatedOccupied at a block of points in one call, for a caller that reads many voxels
  /// (a searcher's free-space field): the points first_W + resolution() * (i, j, k) for
  /// 0 <= i < size.x(), 0 <= j < size.y(), 0 <= k < size.z(), answered as 0 or 1 in
  /// out[i + size.x() * (j + size.y() * k)] (out holds size.prod() bytes). `first_W` is
  /// normally a voxel centre (voxelCenter()). The answers equal the one-point calls exactly,
  /// outside the bounds too; the default makes those calls, and a map that keeps its
  /// occupancy in rows overrides it to read them directly.
  virtual void inflatedOccupancyBlock(const Vec3& first_W, const Vec3i& size,
                                      std::uint8_t* out) const;
  /// Distance and gradient the optimizer uses (for the heuristic map: d_hat, Eq. 2-3).
  virtual DistanceResult distance(const Vec3& p_W) const = 0;
  /// Distance known to the long-term map only (no POIs); defaults to distance().
  virtual DistanceResult longTermDistance(const Vec3& p_W) const { return distance(p_W); }
  /// Centre of the occupied voxel closest to p, where the map knows it (c_oc, inside the band).
  virtual std::optional<Vec3> closestObstacle(const Vec3& p_W) const = 0;
  /// Centre of the occupied voxel closest to p among those whose centre lies within
  /// `radius_m` of p, at any distance from obstacles (the planner's POIs out to d_opt);
  /// nothing when there is none. The maps of map_common answer exactly; this default only
  /// knows what closestObstacle() knows (the band).
  virtual std::optional<Vec3> closestObstacleWithin(const Vec3& p_W, double radius_m) const {
    auto c = closestObstacle(p_W);
    if (c && (*c - p_W).norm() <= radius_m) return c;
    return std::nullopt;
  }

  virtual double resolution() const = 0;
  virtual Box3 bounds() const = 0;
  /// Centre of the voxel containing p. The default assumes voxels of size
  /// resolution() anchored at bounds().min(); a map with another layout overrides it.
  virtual Vec3 voxelCenter(const Vec3& p_W) const {
    const double r = resolution();
    const Vec3 o = bounds().min();
    return o + (((p_W - o) / r).array().floor() + 0.5).matrix() * r;
  }
  /// Width of the band where distances are known exactly (d_map); infinity for a full field.
  virtual double bandWidth() const = 0;
};

/// How a map learns the world.
class MapUpdates {
 public:
  virtual ~MapUpdates();

  /// Allocates the map over `bounds_W`; everything unknown, no POIs.
  /// @throw ConfigError when the box is empty or too large for the resolution.
  virtual void reset(const Box3& bounds_W) = 0;
  /// Fuses one sensor frame by raycasting from the sensor origin.
  virtual void insertFrame(const SensorFrame& frame) = 0;
  /// Marks the voxels containing `points_W` occupied (a known scene); others stay as they are.
  virtual void insertObstacles(const PointList& points_W) = 0;
};

/// The short-term POI set d_S (paper §3.2, Eq. 1-3) of a map that keeps one. Its POIs shape
/// the map's distance() beyond the band; they are not occupancy.
class PoiMemory {
 public:
  virtual ~PoiMemory();

  /// Adds obstacle points to the set; returns how many were new.
  virtual std::size_t addPois(const PointList& pois_W) = 0;
  /// Empties the set.
  virtual void clearPois() = 0;
};

/// A map plugin: queries, updates, statistics and, optionally, a POI memory.
class Map : public Component, public MapQueries, public MapUpdates {
 public:
  ~Map() override;

  virtual MapStats stats() const = 0;
  /// The map's POI memory, or nullptr when it keeps none (the default). A map that keeps one
  /// derives from PoiMemory as well and returns `this`.
  virtual PoiMemory* pois() { return nullptr; }
};

}  // namespace poiplan
