#include "occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "poiplan/error.hpp"
#include "raycast.hpp"
#include "storage.hpp"

namespace poiplan::map_common {

namespace {
double logit(double p) {
  return std::log(p / (1.0 - p));
}
int quantise(double log_odds) {
  return int(std::lround(log_odds * OccupancyGrid::kLogOddsScale));
}
}  // namespace

void OccupancyConfig::validate() const {
  std::ostringstream s;
  if (!(p_hit > 0.5 && p_hit < 1.0))
    s << "p_hit = " << p_hit << " must be in (0.5, 1): a hit has to raise the occupancy; ";
  if (!(p_miss > 0.0 && p_miss < 0.5))
    s << "p_miss = " << p_miss << " must be in (0, 0.5): a miss has to lower the occupancy; ";
  if (!(clamp_min > 0.0 && clamp_min < 0.5 && clamp_max > 0.5 && clamp_max < 1.0))
    s << "clamp_min = " << clamp_min << " and clamp_max = " << clamp_max
      << " must satisfy 0 < clamp_min < 0.5 < clamp_max < 1; ";
  if (!(p_occupied > clamp_min && p_occupied < clamp_max))
    s << "p_occupied = " << p_occupied << " must lie strictly between clamp_min = " << clamp_min
      << " and clamp_max = " << clamp_max << ", or no voxel could ever be "
      << (p_occupied >= clamp_max ? "occupied" : "free") << "; ";
  if (!(max_range > 0.0)) s << "max_range = " << max_range << " m must be positive; ";
  if (!(resolution > 0.0)) s << "resolution = " << resolution << " m must be positive; ";
  const std::string text = s.str();
  if (!text.empty()) throw ConfigError(text.substr(0, text.size() - 2));
}

OccupancyGrid::OccupancyGrid(const OccupancyConfig& config) : config_(config) {
  config_.validate();
  hit_ = quantise(logit(config_.p_hit));
  miss_ = quantise(logit(config_.p_miss));
  min_ = quantise(logit(config_.clamp_min));
  max_ = quantise(logit(config_.clamp_max));
  occupied_above_ = quantise(logit(config_.p_occupied));
}

void OccupancyGrid::reset(const Box3& bounds_W) {
  VoxelGrid grid(bounds_W, config_.resolution);
  // Release before allocating, so that a reset never holds two grids at once.
  releaseStorage(cells_);
  grid_ = grid;
  cells_.assign(grid_.size(), Cell{});
  occupied_count_ = 0;
  frame_touched_.clear();
}

Occupancy OccupancyGrid::occupancyAt(std::uint32_t index) const {
  const std::uint8_t f = cells_[index].flags;
  if (f & kOccupied) return Occupancy::kOccupied;
  return (f & kObserved) ? Occupancy::kFree : Occupancy::kUnknown;
}

Occupancy OccupancyGrid::occupancy(const Vec3& p_W) const {
  const std::uint32_t i = grid_.indexOf(p_W);
  return i == kNoVoxel ? Occupancy::kOutOfBounds : occupancyAt(i);
}

std::size_t OccupancyGrid::memoryBytes() const {
  return cells_.capacity() * sizeof(Cell) + frame_touched_.capacity() * sizeof(std::uint32_t);
}

void OccupancyGrid::setState(std::uint32_t index, int log_odds, OccupancyChanges* changes) {
  Cell& c = cells_[index];
  c.log_odds = std::int16_t(log_odds);
  c.flags |= kObserved;
  const bool occupied = log_odds > occupied_above_;
  if (occupied == ((c.flags & kOccupied) != 0)) return;
  c.flags ^= kOccupied;
  if (occupied) {
    ++occupied_count_;
    changes->occupied.push_back(index);
  } else {
    --occupied_count_;
    changes->freed.push_back(index);
  }
}

void OccupancyGrid::update(std::uint32_t index, int delta, OccupancyChanges* changes) {
  setState(index, std::clamp(cells_[index].log_odds + delta, min_, max_), changes);
}

void OccupancyGrid::insertObstacles(const PointList& points_W, OccupancyChanges* changes) {
  for (const Vec3& p : points_W) {
    const std::uint32_t i = grid_.indexOf(p);
    if (i != kNoVoxel) setState(i, max_, changes);
  }
}

void OccupancyGrid::insertFrame(const SensorFrame& frame, OccupancyChanges* changes) {
  if (grid_.empty()) return;
  const Vec3 origin = frame.T_W_S.translation();
  const double range = std::min(frame.max_range, config_.max_range);
  if (!origin.allFinite() || !(range > 0.0)) return;

  // Hits first, so that no ray of this frame clears a voxel another ray ends in.
  for (const Vec3& p : frame.points_W) {
    if (!p.allFinite() || (p - origin).squaredNorm() > range * range) continue;
    const std::uint32_t i = grid_.indexOf(p);
    if (i == kNoVoxel || (cells_[i].flags & kFrameHit)) continue;
    markFrame(i, kFrameHit);
    update(i, hit_, changes);
  }
  const auto miss = [&](std::uint32_t i) {
    if (cells_[i].flags & (kFrameHit | kFrameMiss)) return;
    markFrame(i, kFrameMiss);
    update(i, miss_, changes);
  };
  for (const Vec3& p : frame.points_W) {
    if (!p.allFinite()) continue;
    const Vec3 ray = p - origin;
    const double length = ray.norm();
    if (!(length > 0.0)) continue;
    const bool hit = length <= range;
    const Vec3 end = hit ? p : Vec3(origin + ray * (range / length));
    // Rays into an end voxel already cast are dropped before any clipping work.
    const std::uint32_t end_voxel = grid_.indexOf(end);
    if (end_voxel != kNoVoxel && (cells_[end_voxel].flags & kFrameRay)) continue;
    ClippedSegment s;
    if (!clipSegment(grid_, end, origin, &s)) continue;
    // One ray per end voxel; for rays from outside the grid, per voxel where they enter it.
    const std::uint32_t e = grid_.index(s.first);
    if (cells_[e].flags & kFrameRay) continue;
    markFrame(e, kFrameRay);
    // Walked from the end to the sensor; the end voxel of a hit is skipped by the visitor
    // (kFrameHit), the sensor's own voxel is free space.
    walkSegment(grid_, s, /*include_last=*/true, miss);
  }
  for (const std::uint32_t i : frame_touched_) cells_[i].flags &= std::uint8_t(~kFrameAny);
  frame_touched_.clear();
}

}  // namespace poiplan::map_common
