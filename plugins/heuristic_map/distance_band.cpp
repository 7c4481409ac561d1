#include "distance_band.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <sstream>

#include "poiplan/error.hpp"

namespace poiplan::heuristic_map {

namespace {
struct Neighbour {
  int dx, dy, dz;
};
constexpr Neighbour kNeighbours[26] = {
    {-1, -1, -1}, {0, -1, -1}, {1, -1, -1}, {-1, 0, -1}, {0, 0, -1}, {1, 0, -1}, {-1, 1, -1},
    {0, 1, -1},   {1, 1, -1},  {-1, -1, 0}, {0, -1, 0},  {1, -1, 0}, {-1, 0, 0}, {1, 0, 0},
    {-1, 1, 0},   {0, 1, 0},   {1, 1, 0},   {-1, -1, 1}, {0, -1, 1}, {1, -1, 1}, {-1, 0, 1},
    {0, 0, 1},    {1, 0, 1},   {-1, 1, 1},  {0, 1, 1},   {1, 1, 1}};
}  // namespace

std::optional<std::string> DistanceBand::checkRadius(double d_map, double resolution) {
  const double radius = d_map / resolution;
  if (radius >= 0.0 && radius <= kMaxRadius) return std::nullopt;
  std::ostringstream s;
  s << "d_map = " << d_map << " m is " << radius << " voxels at resolution " << resolution
    << " m; the band stores 8-bit offsets, so d_map may be at most " << kMaxRadius
    << " voxels (" << kMaxRadius * resolution << " m): lower d_map or use a coarser resolution";
  return s.str();
}

void DistanceBand::reset(const VoxelGrid& grid, double d_map) {
  if (const auto why = checkRadius(d_map, grid.resolution())) throw ConfigError(*why);
  const double radius = d_map / grid.resolution();
  cells_ = {};
  grid_ = grid;
  // A small tolerance so that d_map = 0.5 at 0.1 m keeps the voxels exactly 5 away.
  band_sq_ = int(std::floor(radius * radius + 1e-6));
  cells_.assign(grid_.size(), Cell{});
  buckets_.assign(std::size_t(band_sq_) + 1, {});
  queued_ = 0;
  next_bucket_ = INT_MAX;
}

std::size_t DistanceBand::memoryBytes() const {
  std::size_t bytes = cells_.capacity() * sizeof(Cell);
  for (const auto& b : buckets_) bytes += b.capacity() * sizeof(Entry);
  return bytes;
}

void DistanceBand::push(const Entry& e, int key) {
  buckets_[std::size_t(key)].push_back(e);
  ++queued_;
  next_bucket_ = std::min(next_bucket_, key);
}

void DistanceBand::push(std::uint32_t index, int key) {
  const Vec3i c = grid_.coord(index);
  push(Entry{std::uint16_t(c.x()), std::uint16_t(c.y()), std::uint16_t(c.z())}, key);
}

void DistanceBand::setObstacle(std::uint32_t index) {
  Cell& c = cells_[index];
  if (c.flags & kObstacle) return;
  // A pending raise stays: it still has to clear the voxels that pointed here before.
  c.dx = c.dy = c.dz = 0;
  c.flags |= kObstacle;
  push(index, 0);
}

void DistanceBand::removeObstacle(std::uint32_t index) {
  Cell& c = cells_[index];
  if (!(c.flags & kObstacle)) return;
  c.dx = Cell::kNone;
  c.dy = c.dz = 0;
  c.flags = std::uint8_t((c.flags & ~kObstacle) | kRaise);
  push(index, 0);
}

std::size_t DistanceBand::update() {
  std::size_t processed = 0;
  while (queued_ > 0) {
    while (buckets_[std::size_t(next_bucket_)].empty()) ++next_bucket_;
    std::vector<Entry>& bucket = buckets_[std::size_t(next_bucket_)];
    const int key = next_bucket_;
    const Entry e = bucket.back();
    bucket.pop_back();
    --queued_;
    const std::uint32_t s = grid_.index(e.x, e.y, e.z);
    const Cell& c = cells_[s];
    if (c.flags & kRaise) {
      raise(e, s);
    } else if (c.known() && c.sqDistance() == key && closestIsObstacle(s, c)) {
      // Entries whose voxel improved since, or whose obstacle has gone, are stale.
      lower(e, s);
    } else {
      continue;
    }
    ++processed;
  }
  next_bucket_ = INT_MAX;
  return processed;
}

void DistanceBand::lower(const Entry& e, std::uint32_t s) {
  const Cell c = cells_[s];
  const Vec3i& n = grid_.dims();
  const bool interior = e.x > 0 && e.y > 0 && e.z > 0 && e.x + 1 < n.x() && e.y + 1 < n.y() &&
                        e.z + 1 < n.z();
  const std::ptrdiff_t sy = grid_.strideY(), sz = grid_.strideZ();
  for (const Neighbour& d : kNeighbours) {
    if (!interior && !grid_.contains(e.x + d.dx, e.y + d.dy, e.z + d.dz)) continue;
    // Offset from the neighbour to this voxel's obstacle.
    const int ox = c.dx - d.dx, oy = c.dy - d.dy, oz = c.dz - d.dz;
    const int sq = ox * ox + oy * oy + oz * oz;
    if (sq > band_sq_) continue;
    Cell& m = cells_[std::size_t(std::ptrdiff_t(s) + d.dx + d.dy * sy + d.dz * sz)];
    if ((m.flags & kRaise) || (m.known() && m.sqDistance() <= sq)) continue;
    m.dx = std::int8_t(ox);
    m.dy = std::int8_t(oy);
    m.dz = std::int8_t(oz);
    push(Entry{std::uint16_t(e.x + d.dx), std::uint16_t(e.y + d.dy), std::uint16_t(e.z + d.dz)},
         sq);
  }
}

void DistanceBand::raise(const Entry& e, std::uint32_t s) {
  cells_[s].flags &= std::uint8_t(~kRaise);
  const Vec3i& n = grid_.dims();
  const bool interior = e.x > 0 && e.y > 0 && e.z > 0 && e.x + 1 < n.x() && e.y + 1 < n.y() &&
                        e.z + 1 < n.z();
  const std::ptrdiff_t sy = grid_.strideY(), sz = grid_.strideZ();
  for (const Neighbour& d : kNeighbours) {
    if (!interior && !grid_.contains(e.x + d.dx, e.y + d.dy, e.z + d.dz)) continue;
    const std::uint32_t mi = std::uint32_t(std::ptrdiff_t(s) + d.dx + d.dy * sy + d.dz * sz);
    Cell& m = cells_[mi];
    if (!m.known() || (m.flags & kRaise)) continue;
    const Entry me{std::uint16_t(e.x + d.dx), std::uint16_t(e.y + d.dy),
                   std::uint16_t(e.z + d.dz)};
    const int old_sq = m.sqDistance();
    if (closestIsObstacle(mi, m)) {
      // Still valid: it lowers back into the region the raise wave clears.
      push(me, old_sq);
    } else {
      m.dx = Cell::kNone;
      m.dy = m.dz = 0;
      m.flags |= kRaise;
      push(me, old_sq);
    }
  }
}

}  // namespace poiplan::heuristic_map
