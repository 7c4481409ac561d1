#include "occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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
  if (rolling && resolution > 0.0) {
    const double brick = 8 * resolution;
    if (!(window_xy >= 2 * brick))
      s << "window_xy = " << window_xy << " m is under two bricks of 8 voxels (" << 2 * brick
        << " m at resolution " << resolution << " m): a rolling window needs at least that; ";
    if (!(window_z == 0.0 || window_z >= 2 * brick))
      s << "window_z = " << window_z << " m is under two bricks of 8 voxels (" << 2 * brick
        << " m): give at least that, or 0 for the map's whole height; ";
  }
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

std::size_t OccupancyGrid::clearLeaving(const Vec3i& shift) {
  std::size_t occupied = 0;
  grid_.forEachRowOutside(-shift, [&](int y, int z, int x0, int x1) {
    grid_.forEachSpanInRow(y, z, x0, x1, [&](std::size_t first, std::size_t count) {
      Cell* c = cells_.data() + first;
      for (std::size_t k = 0; k < count; ++k) occupied += (c[k].flags & kOccupied) != 0;
      std::fill(c, c + count, Cell{});
    });
  });
  occupied_count_ -= occupied;
  return occupied;
}

template <bool kWraps>
void OccupancyGrid::castFreeSpace(const ClippedSegment& s, FrameStats* stats,
                                  OccupancyChanges* changes) {
  // Amanatides and Woo as walkSegment (raycast.hpp, detail::DdaWalk), with the per-voxel rule
  // of insertFrame written into the loop. Walked from the ray's end to the sensor, the sensor's
  // voxel included.
  detail::DdaWalk<kWraps> w(grid_, s);
  const int total = w.total;
  const int stop_after = config_.stop_after_traversed > 0 ? config_.stop_after_traversed
                                                          : std::numeric_limits<int>::max();
  Cell* const cells = cells_.data();
  int run = 0, i = 0;
  std::size_t misses = 0;
  for (;; ++i) {
    const std::ptrdiff_t idx = w.idx;
    Cell& c = cells[idx];
    const std::uint8_t f = c.flags;
    if (f & kFrameMiss) {
      // Traversed by an earlier ray of this frame: a long enough run of these ends the walk
      // (OccupancyConfig::stop_after_traversed); the sensor's voxel is visited regardless.
      if (++run >= stop_after && i < total) {
        ++i;
        break;
      }
    } else {
      run = 0;
      if (!(f & kFrameHit)) {  // another ray's end voxel keeps its hit
        if (!(f & kFrameAny)) frame_touched_.push_back(std::uint32_t(idx));
        const int l = std::max(c.log_odds + miss_, min_);
        c.log_odds = std::int16_t(l);
        c.flags = std::uint8_t(f | kFrameMiss | kObserved);
        // A miss can only turn an occupied voxel free.
        if ((f & kOccupied) && l <= occupied_above_) {
          c.flags ^= kOccupied;
          --occupied_count_;
          changes->freed.push_back(std::uint32_t(idx));
        }
        ++misses;
      }
    }
    if (i == total) {
      ++i;
      break;
    }
    w.advance();
  }
  stats->steps += std::size_t(i);
  stats->misses += misses;
}

void OccupancyGrid::insertFrame(const SensorFrame& frame, OccupancyChanges* changes) {
  if (grid_.empty()) return;
  const Vec3 origin = frame.T_W_S.translation();
  const double range = std::min(frame.max_range, config_.max_range);
  if (!origin.allFinite() || !(range > 0.0)) return;

  // One pass over the points: the hits, and the end of one ray per end voxel (the points of
  // a depth image crowd into the same far voxels). Every hit is applied before any ray is
  // walked, so that no ray of this frame clears a voxel another ray ends in.
  FrameStats stats;
  const double range2 = range * range;
  ray_ends_.clear();
  outside_ends_.clear();
  // Neighbouring points of an image or a scan often end in the same voxel: a point that ends
  // where the previous one did has nothing to add unless it is a hit and the previous was not.
  std::uint32_t previous = kNoVoxel;
  bool previous_hit = false;
  for (const Vec3& p : frame.points_W) {
    if (!p.allFinite()) continue;
    const Vec3 ray = p - origin;
    const double length2 = ray.squaredNorm();
    if (!(length2 > 0.0)) continue;
    const bool hit = length2 <= range2;
    const Vec3 end = hit ? p : Vec3(origin + ray * (range / std::sqrt(length2)));
    const std::uint32_t i = grid_.indexOf(end);
    if (i == kNoVoxel) {
      outside_ends_.push_back(end);  // from beyond the grid: one per entry voxel, found below
      continue;
    }
    if (i == previous && (previous_hit || !hit)) continue;
    previous = i;
    previous_hit = hit;
    const std::uint8_t f = cells_[i].flags;
    if (hit && !(f & kFrameHit)) {
      markFrame(i, kFrameHit);
      update(i, hit_, changes);
    }
    if (f & kFrameRay) continue;
    markFrame(i, kFrameRay);
    ray_ends_.push_back(end);
  }
  // A run of voxels that earlier rays of this frame traversed (kFrameMiss) ends the walk: the
  // ray has joined their path to the same sensor (OccupancyConfig::stop_after_traversed).
  // Another ray's end voxel (kFrameHit) keeps its hit and the walk goes through it.
  const auto cast = [&](const Vec3& end, bool from_outside) {
    ClippedSegment s;
    if (!clipSegment(grid_, end, origin, &s)) return;
    if (from_outside) {
      // A ray from beyond the grid: one per voxel where it enters.
      const std::uint32_t e = grid_.index(s.first);
      if (cells_[e].flags & kFrameRay) return;
      markFrame(e, kFrameRay);
    }
    ++stats.rays;
    // Walked from the end to the sensor; the end voxel of a hit is skipped (kFrameHit), the
    // sensor's own voxel is free space.
    if (grid_.wraps()) {
      castFreeSpace<true>(s, &stats, changes);
    } else {
      castFreeSpace<false>(s, &stats, changes);
    }
  };
  for (const Vec3& end : ray_ends_) cast(end, false);
  for (const Vec3& end : outside_ends_) cast(end, true);
  for (const std::uint32_t i : frame_touched_) cells_[i].flags &= std::uint8_t(~kFrameAny);
  frame_touched_.clear();
  last_frame_ = stats;
}

}  // namespace poiplan::map_common
