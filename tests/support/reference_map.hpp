// A header-only Map for tests: dense voxel grid, exact distances inside a band.
//
// Built from obstacle points (or boxes) with a resolution, a band d_map and an
// inflation radius. At insert time every voxel within max(d_map, inflation) of
// a new occupied voxel gets, by brute force over that neighbourhood, the exact
// Euclidean distance from its centre to the nearest occupied voxel centre and
// that voxel (ties: the first inserted). Queries answer for the voxel that
// contains p, the way a voxel EDT does:
//   distance(p) = |centre(p) - c_oc(p)|, valid when that is <= d_map,
//   closestObstacle(p) = c_oc(p) when valid,
//   isInflatedOccupied(p) = the voxel is within `inflation` of an occupied one.
// Everything not occupied is free (a known scene); sensor frames mark their hits.
//
// The searchers' tests rely on this map only, so they do not depend on the real map
// plugins. Thread safety: const queries may run concurrently.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "poiplan/error.hpp"
#include "poiplan/map.hpp"

namespace poiplan::test {

class ReferenceMap final : public Map {
 public:
  struct Config {
    double resolution = 0.1;  ///< [m]
    double d_map = 0.5;       ///< [m] band where distances are known
    double inflation = 0.0;   ///< [m] isInflatedOccupied radius around occupied voxels
  };

  explicit ReferenceMap(Config config) : config_(config) {
    if (!(config_.resolution > 0.0)) throw ConfigError("ReferenceMap: resolution must be > 0");
  }

  void reset(const Box3& bounds) override {
    if (bounds.isEmpty()) throw ConfigError("ReferenceMap: empty bounds");
    bounds_ = bounds;
    for (int i = 0; i < 3; ++i) {
      const double n = std::ceil(bounds.sizes()[i] / config_.resolution - 1e-9);
      if (n > 4096) throw ConfigError("ReferenceMap: bounds too large for the resolution");
      dims_[i] = std::max(1, static_cast<int>(n));
    }
    const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
    if (cells > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
      throw ConfigError("ReferenceMap: bounds too large for the resolution");
    occupied_.assign(cells, 0);
    inflated_.assign(cells, 0);
    distance_.assign(cells, std::numeric_limits<float>::infinity());
    closest_.assign(cells, -1);
    occupied_count_ = 0;
  }

  void insertFrame(const SensorFrame& frame) override { insertObstacles(frame.points_W); }

  void insertObstacles(const PointList& points) override {
    std::vector<std::int64_t> fresh;
    for (const auto& p : points) {
      const auto idx = index(p);
      if (!idx || occupied_[static_cast<std::size_t>(*idx)]) continue;
      occupied_[static_cast<std::size_t>(*idx)] = 1;
      fresh.push_back(*idx);
    }
    occupied_count_ += fresh.size();
    const auto offsets = bandOffsets();
    for (const std::int64_t o : fresh) {
      const Vec3i c = cellOf(o);
      // A voxel whose face neighbours are all occupied is never the closest one of a free
      // voxel (the neighbour towards it is closer), so only surface voxels spread distances.
      bool surface = false;
      for (int axis = 0; axis < 3 && !surface; ++axis)
        for (int s = -1; s <= 1 && !surface; s += 2) {
          Vec3i n = c;
          n[axis] += s;
          surface = inside(n) && !occupied_[static_cast<std::size_t>(linear(n))];
        }
      const auto self = static_cast<std::size_t>(o);
      inflated_[self] = 1;
      if (distance_[self] > 0.0f || closest_[self] < 0) {
        distance_[self] = 0.0f;
        closest_[self] = static_cast<std::int32_t>(o);
      }
      if (!surface) continue;
      for (const auto& off : offsets) {
        const Vec3i n = c + off.cell;
        if (!inside(n)) continue;
        const auto li = static_cast<std::size_t>(linear(n));
        if (off.distance <= config_.inflation + 1e-9) inflated_[li] = 1;
        if (off.distance < distance_[li]) {
          distance_[li] = static_cast<float>(off.distance);
          closest_[li] = static_cast<std::int32_t>(o);
        }
      }
    }
  }

  /// Fills every voxel whose centre lies in `box` (test scenes: walls, boxes).
  void insertBox(const Box3& box) { insertObstacles(boxPoints(box)); }

  /// The centres of the voxels of this map's grid inside `box`.
  PointList boxPoints(const Box3& box) const {
    PointList pts;
    const double r = config_.resolution;
    for (double z = firstCentre(box.min().z(), 2); z <= box.max().z() + 1e-9; z += r)
      for (double y = firstCentre(box.min().y(), 1); y <= box.max().y() + 1e-9; y += r)
        for (double x = firstCentre(box.min().x(), 0); x <= box.max().x() + 1e-9; x += r)
          pts.emplace_back(x, y, z);
    return pts;
  }

  Occupancy occupancy(const Vec3& p) const override {
    const auto idx = index(p);
    if (!idx) return Occupancy::kOutOfBounds;
    return occupied_[static_cast<std::size_t>(*idx)] ? Occupancy::kOccupied : Occupancy::kFree;
  }
  bool isInflatedOccupied(const Vec3& p) const override {
    const auto idx = index(p);
    if (!idx) return false;
    const auto i = static_cast<std::size_t>(*idx);
    return occupied_[i] || inflated_[i];
  }
  DistanceResult distance(const Vec3& p) const override {
    DistanceResult r;
    const auto idx = index(p);
    if (!idx) return r;
    const auto i = static_cast<std::size_t>(*idx);
    if (closest_[i] < 0 || distance_[i] > config_.d_map + 1e-6) return r;
    r.valid = true;
    r.distance = distance_[i];
    const Vec3 g = centre(cellOf(*idx)) - centre(cellOf(closest_[i]));
    if (g.norm() > 1e-12) r.gradient = g.normalized();
    r.source = DistanceSource::kLongTerm;
    return r;
  }
  std::optional<Vec3> closestObstacle(const Vec3& p) const override {
    const auto idx = index(p);
    if (!idx) return std::nullopt;
    const auto i = static_cast<std::size_t>(*idx);
    if (closest_[i] < 0 || distance_[i] > config_.d_map + 1e-6) return std::nullopt;
    return centre(cellOf(closest_[i]));
  }
  /// Brute force over every occupied voxel centre.
  std::optional<Vec3> closestObstacleWithin(const Vec3& p, double radius_m) const override {
    std::optional<Vec3> best;
    double best_d = radius_m;
    for (std::size_t i = 0; i < occupied_.size(); ++i) {
      if (!occupied_[i]) continue;
      const Vec3 c = centre(cellOf(static_cast<std::int64_t>(i)));
      const double d = (c - p).norm();
      if (d <= best_d) {
        best_d = d;
        best = c;
      }
    }
    return best;
  }
  double resolution() const override { return config_.resolution; }
  Box3 bounds() const override { return bounds_; }
  double bandWidth() const override { return config_.d_map; }
  MapStats stats() const override {
    MapStats s;
    s.voxels = occupied_.size();
    s.occupied_voxels = occupied_count_;
    s.memory_bytes = occupied_.size() * (2 + sizeof(float) + sizeof(std::int32_t));
    return s;
  }

  /// Centre of the voxel that contains p (p inside the bounds).
  Vec3 voxelCentre(const Vec3& p) const { return centre(cellOf(*index(p))); }
  /// True when p is (to 1e-6 m) the centre of one of this map's voxels.
  bool isVoxelCentre(const Vec3& p) const {
    const auto idx = index(p);
    return idx && (centre(cellOf(*idx)) - p).norm() < 1e-6;
  }
  /// Centres of all occupied voxels (the brute-force ground truth of the map).
  PointList occupiedCentres() const {
    PointList out;
    for (std::size_t i = 0; i < occupied_.size(); ++i)
      if (occupied_[i]) out.push_back(centre(cellOf(static_cast<std::int64_t>(i))));
    return out;
  }

 private:
  struct Offset {
    Vec3i cell;
    double distance;
  };
  // Voxel offsets within max(d_map, inflation), nearest first.
  std::vector<Offset> bandOffsets() const {
    const double reach = std::max(config_.d_map, config_.inflation);
    const int k = static_cast<int>(std::ceil(reach / config_.resolution)) + 1;
    std::vector<Offset> out;
    for (int dz = -k; dz <= k; ++dz)
      for (int dy = -k; dy <= k; ++dy)
        for (int dx = -k; dx <= k; ++dx) {
          const double d = Vec3(dx, dy, dz).norm() * config_.resolution;
          if (d <= reach + 1e-9) out.push_back({Vec3i(dx, dy, dz), d});
        }
    std::stable_sort(out.begin(), out.end(),
                     [](const Offset& a, const Offset& b) { return a.distance < b.distance; });
    return out;
  }
  double firstCentre(double lo, int axis) const {
    const double r = config_.resolution;
    const double m = bounds_.min()[axis];
    return m + (std::ceil((lo - m) / r - 0.5 - 1e-9) + 0.5) * r;
  }
  bool inside(const Vec3i& c) const {
    return c.x() >= 0 && c.y() >= 0 && c.z() >= 0 && c.x() < dims_[0] && c.y() < dims_[1] &&
           c.z() < dims_[2];
  }
  std::int64_t linear(const Vec3i& c) const {
    return (static_cast<std::int64_t>(c.z()) * dims_[1] + c.y()) * dims_[0] + c.x();
  }
  Vec3i cellOf(std::int64_t i) const {
    const auto x = static_cast<int>(i % dims_[0]);
    const auto y = static_cast<int>((i / dims_[0]) % dims_[1]);
    const auto z = static_cast<int>(i / (static_cast<std::int64_t>(dims_[0]) * dims_[1]));
    return {x, y, z};
  }
  Vec3 centre(const Vec3i& c) const {
    return bounds_.min() + (c.cast<double>() + Vec3::Constant(0.5)) * config_.resolution;
  }
  std::optional<std::int64_t> index(const Vec3& p) const {
    if (occupied_.empty() || !bounds_.contains(p)) return std::nullopt;
    Vec3i c;
    for (int i = 0; i < 3; ++i)
      c[i] = std::min(dims_[i] - 1,
                      static_cast<int>(std::floor((p[i] - bounds_.min()[i]) / config_.resolution)));
    return linear(c);
  }

  Config config_;
  Box3 bounds_;
  int dims_[3] = {0, 0, 0};
  std::vector<std::uint8_t> occupied_, inflated_;
  std::vector<float> distance_;
  std::vector<std::int32_t> closest_;  // linear index of c_oc, -1 outside the band
  std::size_t occupied_count_ = 0;
};

}  // namespace poiplan::test
