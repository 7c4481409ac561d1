#include "occupied_bricks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace poiplan::map_common {

void OccupiedBricks::reset(const VoxelGrid& grid) {
  grid_ = grid;
  const Vec3i& d = grid.dims();
  brick_dims_ = Vec3i((d.x() + kEdge - 1) / kEdge, (d.y() + kEdge - 1) / kEdge,
                      (d.z() + kEdge - 1) / kEdge);
  bricks_.assign(static_cast<std::size_t>(brick_dims_.prod()), Brick{});
  ring_ = 0;
  occupied_ = 0;
}

void OccupiedBricks::shift(const VoxelGrid& moved, const Vec3i& shift) {
  for (int a = 0; a < 3; ++a)
    if (shift[a] % kEdge != 0 || (shift[a] != 0 && grid_.dims()[a] % kEdge != 0))
      throw std::logic_error("OccupiedBricks::shift: the window moves by whole bricks only");
  grid_ = moved;
  const auto n = static_cast<std::int64_t>(bricks_.size());
  if (n == 0) return;
  const Vec3i b = shift / kEdge;
  // Empty the bricks that leave (brick coordinates minus b outside the brick grid).
  for (int bz = 0; bz < brick_dims_.z(); ++bz)
    for (int by = 0; by < brick_dims_.y(); ++by)
      for (int bx = 0; bx < brick_dims_.x(); ++bx) {
        const Vec3i c = Vec3i(bx, by, bz) - b;
        if ((c.array() >= 0).all() && (c.array() < brick_dims_.array()).all()) continue;
        Brick& brick = bricks_[brickIndex(bx, by, bz)];
        occupied_ -= brick.count;
        brick = Brick{};
      }
  const std::int64_t linear =
      b.x() + std::int64_t(brick_dims_.x()) * (b.y() + std::int64_t(brick_dims_.y()) * b.z());
  ring_ = static_cast<std::size_t>(((static_cast<std::int64_t>(ring_) + linear) % n + n) % n);
}

void OccupiedBricks::locate(std::uint32_t voxel, std::size_t* brick, int* layer,
                            int* bit) const {
  const Vec3i c = grid_.coord(voxel);
  *brick = brickIndex(c.x() / kEdge, c.y() / kEdge, c.z() / kEdge);
  *layer = c.z() % kEdge;
  *bit = c.x() % kEdge + kEdge * (c.y() % kEdge);
}

void OccupiedBricks::set(std::uint32_t voxel) {
  std::size_t b;
  int layer, bit;
  locate(voxel, &b, &layer, &bit);
  std::uint64_t& word = bricks_[b].layers[static_cast<std::size_t>(layer)];
  const std::uint64_t mask = std::uint64_t{1} << bit;
  if (word & mask) return;
  word |= mask;
  ++bricks_[b].count;
  ++occupied_;
}

void OccupiedBricks::clear(std::uint32_t voxel) {
  std::size_t b;
  int layer, bit;
  locate(voxel, &b, &layer, &bit);
  std::uint64_t& word = bricks_[b].layers[static_cast<std::size_t>(layer)];
  const std::uint64_t mask = std::uint64_t{1} << bit;
  if (!(word & mask)) return;
  word &= ~mask;
  --bricks_[b].count;
  --occupied_;
}

void OccupiedBricks::apply(const OccupancyChanges& changes) {
  for (std::uint32_t v : changes.freed) clear(v);
  for (std::uint32_t v : changes.occupied) set(v);
}

std::optional<OccupiedBricks::Closest> OccupiedBricks::closestWithin(const Vec3& p_W,
                                                                     double radius) const {
  if (occupied_ == 0 || !p_W.allFinite() || !(radius >= 0.0)) return std::nullopt;
  // Work in voxel units: voxel (x, y, z) has its centre at (x + 0.5, y + 0.5, z + 0.5).
  const Vec3 u = grid_.toVoxelUnits(p_W);
  const double rv = radius / grid_.resolution();
  double best2 = rv * rv * (1.0 + 1e-12);
  const auto brickRange = [&](int k, int* lo, int* hi) {
    const double a = std::floor((u[k] - rv - 0.5) / kEdge);
    const double b = std::floor((u[k] + rv - 0.5) / kEdge);
    *lo = static_cast<int>(std::max(0.0, a));
    *hi = static_cast<int>(std::min(double(brick_dims_[k] - 1), b));
  };
  int lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    brickRange(k, &lo[k], &hi[k]);
    if (lo[k] > hi[k]) return std::nullopt;
  }
  // Squared distance from u to the centres' box of brick index b along axis k.
  const auto axisGap2 = [&](int k, int b) {
    const double first = b * kEdge + 0.5, last = b * kEdge + kEdge - 0.5;
    const double g = u[k] < first ? first - u[k] : (u[k] > last ? u[k] - last : 0.0);
    return g * g;
  };
  struct Candidate {
    double gap2;
    int bx, by, bz;
  };
  thread_local std::vector<Candidate> candidates;
  candidates.clear();
  for (int bz = lo[2]; bz <= hi[2]; ++bz) {
    const double gz = axisGap2(2, bz);
    if (gz >= best2) continue;
    for (int by = lo[1]; by <= hi[1]; ++by) {
      const double gyz = gz + axisGap2(1, by);
      if (gyz >= best2) continue;
      for (int bx = lo[0]; bx <= hi[0]; ++bx) {
        if (bricks_[brickIndex(bx, by, bz)].count == 0) continue;
        const double g = gyz + axisGap2(0, bx);
        if (g < best2) candidates.push_back({g, bx, by, bz});
      }
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.gap2 < b.gap2; });
  std::uint32_t best = kNoVoxel;
  for (const Candidate& c : candidates) {
    if (c.gap2 >= best2) break;
    const Brick& brick = bricks_[brickIndex(c.bx, c.by, c.bz)];
    const int x0 = c.bx * kEdge, y0 = c.by * kEdge, z0 = c.bz * kEdge;
    for (int layer = 0; layer < kEdge; ++layer) {
      std::uint64_t word = brick.layers[static_cast<std::size_t>(layer)];
      if (!word) continue;
      const double dz = z0 + layer + 0.5 - u.z();
      const double dz2 = dz * dz;
      if (dz2 >= best2) continue;
      while (word) {
        const int bit = __builtin_ctzll(word);
        word &= word - 1;
        const double dx = x0 + (bit & (kEdge - 1)) + 0.5 - u.x();
        const double dy = y0 + (bit >> 3) + 0.5 - u.y();
        const double d2 = dx * dx + dy * dy + dz2;
        if (d2 < best2) {
          best2 = d2;
          best = grid_.index(x0 + (bit & (kEdge - 1)), y0 + (bit >> 3), z0 + layer);
        }
      }
    }
  }
  if (best == kNoVoxel) return std::nullopt;
  return Closest{best, std::sqrt(best2) * grid_.resolution()};
}

}  // namespace poiplan::map_common
