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
  summaries_.assign(bricks_.size(), Summary{});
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
        const std::size_t i = brickIndex(bx, by, bz);
        if (summaries_[i].count == 0) continue;  // an empty brick's bits are all clear already
        occupied_ -= summaries_[i].count;
        summaries_[i] = Summary{};
        bricks_[i] = Brick{};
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
  Summary& s = summaries_[b];
  const std::array<std::uint8_t, 3> at = {std::uint8_t(bit % kEdge), std::uint8_t(bit / kEdge),
                                          std::uint8_t(layer)};
  if (s.count++ == 0) {
    s.lo = s.hi = at;
  } else {
    for (int k = 0; k < 3; ++k) {
      s.lo[k] = std::min(s.lo[k], at[k]);
      s.hi[k] = std::max(s.hi[k], at[k]);
    }
  }
  ++occupied_;
}

void OccupiedBricks::boxOf(const Brick& brick, Summary* s) {
  std::uint64_t any = 0;  // bit x + 8 y: set in some layer
  int z_lo = kEdge, z_hi = -1;
  for (int z = 0; z < kEdge; ++z) {
    const std::uint64_t w = brick.layers[static_cast<std::size_t>(z)];
    if (!w) continue;
    any |= w;
    z_lo = std::min(z_lo, z);
    z_hi = z;
  }
  // Bit 8 y of `rows`: row y has a bit; the low byte of `columns`: column x has one.
  std::uint64_t rows = any | (any >> 4);
  rows |= rows >> 2;
  rows |= rows >> 1;
  rows &= 0x0101010101010101ull;
  std::uint64_t columns = any | (any >> 32);
  columns |= columns >> 16;
  columns |= columns >> 8;
  columns &= 0xFFu;
  s->lo = {std::uint8_t(__builtin_ctzll(columns)), std::uint8_t(__builtin_ctzll(rows) / kEdge),
           std::uint8_t(z_lo)};
  s->hi = {std::uint8_t(63 - __builtin_clzll(columns)),
           std::uint8_t((63 - __builtin_clzll(rows)) / kEdge), std::uint8_t(z_hi)};
}

void OccupiedBricks::clear(std::uint32_t voxel) {
  std::size_t b;
  int layer, bit;
  locate(voxel, &b, &layer, &bit);
  std::uint64_t& word = bricks_[b].layers[static_cast<std::size_t>(layer)];
  const std::uint64_t mask = std::uint64_t{1} << bit;
  if (!(word & mask)) return;
  word &= ~mask;
  if (--summaries_[b].count > 0) boxOf(bricks_[b], &summaries_[b]);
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
  // Squared distance from u to the centres of voxels first..last along axis k.
  const auto boxGap2 = [&](int k, int first, int last) {
    const double a = first + 0.5, b = last + 0.5;
    const double g = u[k] < a ? a - u[k] : (u[k] > b ? u[k] - b : 0.0);
    return g * g;
  };
  // The same for the whole of brick index b.
  const auto axisGap2 = [&](int k, int b) { return boxGap2(k, b * kEdge, b * kEdge + kEdge - 1); };
  struct Candidate {
    double gap2;      ///< to the brick's box: the order of the visits
    double voxels2;   ///< to the box of its set voxels (>= gap2)
    int bx, by, bz;
    std::size_t brick;
  };
  thread_local std::vector<Candidate> candidates;
  candidates.clear();
  // The x gaps once per query instead of once per brick row (most queries span 3 or 4).
  constexpr int kGapTable = 16;
  double gap_x[kGapTable];
  const int span_x = hi[0] - lo[0] + 1;
  for (int k = 0; k < std::min(span_x, kGapTable); ++k) gap_x[k] = axisGap2(0, lo[0] + k);
  const std::size_t n_bricks = bricks_.size();
  for (int bz = lo[2]; bz <= hi[2]; ++bz) {
    const double gz = axisGap2(2, bz);
    if (gz >= best2) continue;
    for (int by = lo[1]; by <= hi[1]; ++by) {
      const double gyz = gz + axisGap2(1, by);
      if (gyz >= best2) continue;
      // Consecutive bx are consecutive bricks, but for the ring's one wrap.
      std::size_t b = brickIndex(lo[0], by, bz);
      for (int k = 0; k < span_x; ++k, b = b + 1 == n_bricks ? 0 : b + 1) {
        const Summary& s = summaries_[b];
        if (s.count == 0) continue;
        const double g = gyz + (k < kGapTable ? gap_x[k] : axisGap2(0, lo[0] + k));
        if (g >= best2) continue;
        const int bx = lo[0] + k;
        const double box = boxGap2(0, bx * kEdge + s.lo[0], bx * kEdge + s.hi[0]) +
                           boxGap2(1, by * kEdge + s.lo[1], by * kEdge + s.hi[1]) +
                           boxGap2(2, bz * kEdge + s.lo[2], bz * kEdge + s.hi[2]);
        candidates.push_back({g, box, bx, by, bz, b});
      }
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.gap2 < b.gap2; });
  std::uint32_t best = kNoVoxel;
  for (const Candidate& c : candidates) {
    if (c.gap2 >= best2) break;
    // The brick's own line is read only if the box of its voxels is nearer than the best so
    // far. The visits keep the order of the bricks' boxes (not of the voxels' boxes), and a
    // brick skipped here has no voxel nearer than the best, so the answer and which of tied
    // voxels it is are those of visiting every brick (the flights stay the same bits).
    if (c.voxels2 >= best2) continue;
    const Brick& brick = bricks_[c.brick];
    const int x0 = c.bx * kEdge, y0 = c.by * kEdge, z0 = c.bz * kEdge;
    // Row by row (8 bits of x each) instead of bit by bit: along a row the centres' distance
    // from p falls up to p's x and rises after it, so only two bits of a row can be its
    // nearest: the last one at or before `split` (centres with x + 0.5 <= u.x) and the first
    // one after it. They are measured in that order, as the bit-by-bit scan met them, so the
    // answer and its ties are the same (test_occupied_bricks.cpp).
    int split = static_cast<int>(std::floor(u.x() - 0.5)) - x0;
    split = std::clamp(split, -1, kEdge - 1);
    while (split + 1 < kEdge && x0 + (split + 1) + 0.5 <= u.x()) ++split;
    while (split >= 0 && !(x0 + split + 0.5 <= u.x())) --split;
    const unsigned at_or_before = split < 0 ? 0u : (2u << split) - 1u;
    for (int layer = 0; layer < kEdge; ++layer) {
      const std::uint64_t word = brick.layers[static_cast<std::size_t>(layer)];
      if (!word) continue;
      const double dz = z0 + layer + 0.5 - u.z();
      const double dz2 = dz * dz;
      if (dz2 >= best2) continue;
      // Bit 8 row of `rows` marks a row with a voxel set: the empty rows cost nothing.
      std::uint64_t rows = word | (word >> 4);
      rows |= rows >> 2;
      rows |= rows >> 1;
      rows &= 0x0101010101010101ull;
      for (; rows; rows &= rows - 1) {
        const int row = __builtin_ctzll(rows) / kEdge;
        const unsigned bits = static_cast<unsigned>(word >> (kEdge * row)) & 0xFFu;
        const double dy = y0 + row + 0.5 - u.y();
        const double dy2 = dy * dy;
        if (dy2 + dz2 >= best2) continue;  // no centre of the row can be nearer
        const unsigned low = bits & at_or_before, high = bits & ~at_or_before;
        const auto measure = [&](int x) {
          const double dx = x0 + x + 0.5 - u.x();
          const double d2 = dx * dx + dy * dy + dz2;
          if (d2 < best2) {
            best2 = d2;
            best = grid_.index(x0 + x, y0 + row, z0 + layer);
          }
        };
        if (low) measure(31 - __builtin_clz(low));
        if (high) measure(__builtin_ctz(high));
      }
    }
  }
  if (best == kNoVoxel) return std::nullopt;
  return Closest{best, std::sqrt(best2) * grid_.resolution()};
}

}  // namespace poiplan::map_common
