#include "point_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "poiplan/error.hpp"

namespace poiplan::point_map {

namespace {
/// point_map: the maps' shared parameters only (param_table.hpp).
const ParamTable<PointMapConfig>& table() {
  static const ParamTable<PointMapConfig> built = [] {
    ParamTable<PointMapConfig> t;
    map_common::includeOccupancy(t);
    return t;
  }();
  return built;
}
}  // namespace

void PointMapConfig::validate() const {
  table().check(*this, "map 'point_map'");
  occupancy.validate();
}

ParamSchema pointMapSchema() { return table().schema(); }

PointMapConfig pointMapConfig(const ParamSet& params) {
  PointMapConfig c = table().read(params);
  c.validate();
  return c;
}

PointMap::PointMap(const ParamSet& params, const PluginContext&)
    : PointMap(pointMapConfig(params)) {}

PointMap::PointMap(const PointMapConfig& config)
    : OccupancyMap(config.occupancy, config.inflation), config_(config) {
  config_.validate();
}

double PointMap::bandWidth() const {
  return std::numeric_limits<double>::infinity();
}

void PointMap::reset(const Box3& bounds_W) {
  resetOccupancy(bounds_W);
  occupied_.clear();
  tree_.clear();
}

void PointMap::applyChanges(const map_common::OccupancyChanges& changes) {
  if (changes.empty()) return;
  if (!changes.freed.empty()) {
    const std::unordered_set<std::uint32_t> freed(changes.freed.begin(), changes.freed.end());
    occupied_.erase(std::remove_if(occupied_.begin(), occupied_.end(),
                                   [&](std::uint32_t i) { return freed.count(i) != 0; }),
                    occupied_.end());
  }
  occupied_.insert(occupied_.end(), changes.occupied.begin(), changes.occupied.end());
  PointList centres;
  centres.reserve(occupied_.size());
  for (const std::uint32_t i : occupied_) centres.push_back(occupancyGrid().grid().centre(i));
  tree_.build(std::move(centres));
}

void PointMap::shiftLayers(const map_common::VoxelGrid&, const Vec3i&) {
  // The voxels that stay keep their index; those that left go (found by their centres, in
  // the tree's order: their indices now name entering voxels).
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  const PointList& centres = tree_.points();
  std::vector<std::uint32_t> kept;
  PointList kept_centres;
  kept.reserve(occupied_.size());
  kept_centres.reserve(occupied_.size());
  for (std::size_t k = 0; k < occupied_.size(); ++k) {
    if (g.indexOf(centres[k]) != occupied_[k]) continue;
    kept.push_back(occupied_[k]);
    kept_centres.push_back(centres[k]);
  }
  if (kept.size() == occupied_.size()) return;
  occupied_ = std::move(kept);
  tree_.build(std::move(kept_centres));
}

std::optional<Vec3> PointMap::nearest(const Vec3& p_W) const {
  if (occupancyGrid().grid().indexOf(p_W) == map_common::kNoVoxel) return std::nullopt;
  std::uint32_t i = 0;
  double sq = 0.0;
  if (!tree_.nearest(p_W, &i, &sq)) return std::nullopt;
  return tree_.points()[i];
}

bool PointMap::isInflatedOccupied(const Vec3& p_W) const {
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  const std::uint32_t i = g.indexOf(p_W);
  if (i == map_common::kNoVoxel) return false;
  return inflatedAt(i);
}

bool PointMap::inflatedAt(std::uint32_t index) const {
  if (inflationSq() == 0) return occupancyGrid().isOccupied(index);
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  const Vec3 c = g.centre(index);
  const auto o = nearest(c);
  if (!o) return false;
  const double sq = (c - *o).squaredNorm() / (g.resolution() * g.resolution());
  return sq <= inflationSq() + 1e-6;
}

void PointMap::inflatedOccupancyBlock(const Vec3& first_W, const Vec3i& size,
                                      std::uint8_t* out) const {
  // Without inflation a row read; with it, one nearest-neighbour search per voxel as before
  // (no virtual call or bounds test, though).
  occupancyGrid().grid().forEachBlockVoxel(first_W, resolution(), size, out,
                                           [this](std::uint32_t i) { return inflatedAt(i); });
}

DistanceResult PointMap::distance(const Vec3& p_W) const {
  DistanceResult r;
  const auto o = nearest(p_W);
  if (!o) return r;
  r.distance = (p_W - *o).norm();
  if (r.distance > 0.0) r.gradient = (p_W - *o) / r.distance;
  r.valid = true;
  r.source = DistanceSource::kField;
  return r;
}

std::optional<Vec3> PointMap::closestObstacle(const Vec3& p_W) const {
  return nearest(p_W);
}

MapStats PointMap::stats() const {
  MapStats s = occupancyStats();
  s.memory_bytes += occupied_.capacity() * sizeof(std::uint32_t) + tree_.memoryBytes();
  return s;
}

}  // namespace poiplan::point_map
