#include "distance_band.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstring>
#include <sstream>

#include "poiplan/error.hpp"
#include "storage.hpp"

namespace poiplan::heuristic_map {

namespace {
/// Calls run(x_first, x_last) for each maximal run of set bits among the `count` voxels of a
/// row that starts at storage index `first` (voxel x_lo), in increasing x. A moved window's row
/// may cross the seam where the index wraps at `n`: then it is read as two spans.
template <class Bits, class Run>
void forEachRun(const Bits& bits, std::size_t first, std::size_t count, std::size_t n, int x_lo,
                Run&& run) {
  int start = -1, previous = -2;  // the open run, and its last voxel
  // Bits [a, b) of the row, the first being voxel x_a.
  const auto scan = [&](std::size_t a, std::size_t b, int x_a) {
    for (std::size_t w = a / 64; w * 64 < b; ++w) {
      std::uint64_t word = bits[w];
      if (w * 64 < a) word &= ~std::uint64_t(0) << (a - w * 64);
      if ((w + 1) * 64 > b) word &= ~std::uint64_t(0) >> ((w + 1) * 64 - b);
      while (word != 0) {
        const int x = x_a + int(w * 64 + std::size_t(__builtin_ctzll(word)) - a);
        word &= word - 1;
        if (x != previous + 1) {
          if (start >= 0) run(start, previous);
          start = x;
        }
        previous = x;
      }
    }
  };
  if (first + count <= n) {
    scan(first, first + count, x_lo);
  } else {
    scan(first, n, x_lo);
    scan(0, first + count - n, x_lo + int(n - first));
  }
  if (start >= 0) run(start, previous);
}
}  // namespace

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
    << " m; the band stores 8-bit offsets, so d_map may be at most " << kMaxRadius << " voxels ("
    << kMaxRadius * resolution << " m): lower d_map or use a coarser resolution";
  return s.str();
}

void DistanceBand::reset(const VoxelGrid& grid, double d_map) {
  if (const auto why = checkRadius(d_map, grid.resolution())) throw ConfigError(*why);
  const double radius = d_map / grid.resolution();
  map_common::releaseStorage(cells_);
  grid_ = grid;
  // A small tolerance so that d_map = 0.5 at 0.1 m keeps the voxels exactly 5 away.
  band_sq_ = int(std::floor(radius * radius + 1e-6));
  radius_ = int(std::floor(std::sqrt(double(band_sq_)) + 1e-9));
  ball_ = 4.0 / 3.0 * M_PI * std::pow(std::sqrt(double(band_sq_)) + 0.5, 3.0);
  cells_.assign(grid_.size(), Cell{});
  map_common::releaseStorage(obstacle_bits_);
  obstacle_bits_.assign((grid_.size() + 63) / 64, 0);
  buckets_.assign(std::size_t(band_sq_) + 1, {});
  queued_ = 0;
  next_bucket_ = INT_MAX;
  pending_ = 0;
  last_rebuilt_ = false;
}

std::size_t DistanceBand::memoryBytes() const {
  std::size_t bytes = cells_.capacity() * sizeof(Cell) + obstacle_bits_.capacity() * 8;
  for (const auto& b : buckets_) bytes += b.capacity() * sizeof(Entry);
  bytes += (sq_x_.capacity() + sq_y_.capacity()) * sizeof(std::int16_t) + dx_x_.capacity() +
           dx_y_.capacity() + dy_y_.capacity() + live_x_.capacity() + live_y_.capacity() +
           seam_row_.capacity() * sizeof(Cell);
  return bytes;
}

void DistanceBand::notePending(const Vec3i& c) {
  if (pending_++ == 0) {
    pending_lo_ = pending_hi_ = c;
  } else {
    pending_lo_ = pending_lo_.cwiseMin(c);
    pending_hi_ = pending_hi_.cwiseMax(c);
  }
}

void DistanceBand::push(const Entry& e, int key) {
  buckets_[std::size_t(key)].push_back(e);
  ++queued_;
  next_bucket_ = std::min(next_bucket_, key);
}

void DistanceBand::push(std::uint32_t index, int key) {
  const Vec3i c = grid_.coord(index);
  notePending(c);
  push(Entry{std::uint16_t(c.x()), std::uint16_t(c.y()), std::uint16_t(c.z())}, key);
}

void DistanceBand::setObstacle(std::uint32_t index) {
  Cell& c = cells_[index];
  if (c.flags & kObstacle) return;
  // A pending raise stays: it still has to clear the voxels that pointed here before.
  c.dx = c.dy = c.dz = 0;
  c.flags |= kObstacle;
  obstacle_bits_[index / 64] |= std::uint64_t(1) << (index % 64);
  push(index, 0);
}

void DistanceBand::removeObstacle(std::uint32_t index) {
  Cell& c = cells_[index];
  if (!(c.flags & kObstacle)) return;
  c.dx = Cell::kNone;
  c.dy = c.dz = 0;
  c.flags = std::uint8_t((c.flags & ~kObstacle) | kRaise);
  obstacle_bits_[index / 64] &= ~(std::uint64_t(1) << (index % 64));
  push(index, 0);
}

std::size_t DistanceBand::update() {
  last_rebuilt_ = false;
  if (pending_ > 0 && method_ != Method::kWavefront) {
    const Vec3i last = grid_.dims() - Vec3i::Ones();
    const Vec3i lo = (pending_lo_.array() - radius_).max(0);
    const Vec3i hi = (pending_hi_.array() + radius_).min(last.array());
    const double volume = (hi - lo + Vec3i::Ones()).cast<double>().prod();
    const double touched = std::min(double(pending_) * ball_, volume);
    if (method_ == Method::kRebuild || volume < kWavefrontCostRatio * touched) {
      for (auto& b : buckets_) b.clear();
      queued_ = 0;
      next_bucket_ = INT_MAX;
      pending_ = 0;
      rebuild(lo, hi);
      last_rebuilt_ = true;
      trimScratch();
      return std::size_t(volume);
    }
  }
  pending_ = 0;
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
  trimScratch();
  return processed;
}

void DistanceBand::shift(const VoxelGrid& moved, const Vec3i& shift) {
  // What left is forgotten: its cells and obstacle bits.
  grid_.forEachRowOutside(-shift, [&](int y, int z, int x0, int x1) {
    grid_.forEachSpanInRow(y, z, x0, x1, [&](std::size_t first, std::size_t count) {
      std::fill(cells_.begin() + std::ptrdiff_t(first),
                cells_.begin() + std::ptrdiff_t(first + count), Cell{});
      // Bits [first, first + count): whole words at once where they are whole.
      for (std::size_t i = first, end = first + count; i < end;) {
        const std::size_t w = i / 64, b = i % 64, n = std::min<std::size_t>(64 - b, end - i);
        const std::uint64_t mask = n == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << n) - 1) << b;
        obstacle_bits_[w] &= ~mask;
        i += n;
      }
    });
  });
  grid_ = moved;
  // Only voxels within the radius of a face that moved can have changed: those inside the
  // face the window left (their obstacle may have left) and the entering voxels inside the
  // face it entered by (they see the obstacles that stayed; the others see none). rebuild()
  // recomputes each such layer exactly from the obstacles within the radius of it.
  const Vec3i& n = grid_.dims();
  const int r = std::max(radius_, 1);
  for (int a = 0; a < 3; ++a) {
    const int s = shift[a];
    if (s == 0 || std::abs(s) >= n[a]) continue;  // a jump beyond the window keeps nothing
    Vec3i lo = Vec3i::Zero(), hi = n - Vec3i::Ones();
    // A layer across x is a few voxels thick along the rows of storage: it has its own
    // rebuild, whose scratch rows run along y (rebuild()'s per-row work over rows of r
    // voxels was most of a move).
    const auto layer = [&](const Vec3i& l, const Vec3i& h) {
      if (a == 0)
        rebuildThinX(l, h);
      else
        rebuild(l, h);
    };
    // The face left behind, then the face entered by, in the moved window's coordinates.
    if (s > 0) {
      hi[a] = std::min(r - 1, n[a] - 1);
      layer(lo, hi);
      lo[a] = n[a] - s;
      hi[a] = std::min(n[a] - s + r - 1, n[a] - 1);
    } else {
      lo[a] = std::max(n[a] - r, 0);
      layer(lo, hi);
      lo[a] = std::max(-s - r, 0);
      hi[a] = -s - 1;
    }
    layer(lo, hi);
  }
  trimScratch();
}

void DistanceBand::trimScratch() {
  // A 16th of a byte per voxel: the 7 bytes per voxel of the map stay the map's footprint.
  const std::size_t budget = cells_.size() / 16;
  std::size_t queue = 0;
  for (const auto& b : buckets_) queue += b.capacity() * sizeof(Entry);
  if (queue > budget)
    for (auto& b : buckets_) map_common::releaseStorage(b);
  const std::size_t scratch = (sq_x_.capacity() + sq_y_.capacity()) * sizeof(std::int16_t) +
                              dx_x_.capacity() + dx_y_.capacity() + dy_y_.capacity() +
                              live_x_.capacity() + live_y_.capacity() +
                              seam_row_.capacity() * sizeof(Cell);
  if (scratch > budget) {
    map_common::releaseStorage(sq_x_);
    map_common::releaseStorage(sq_y_);
    map_common::releaseStorage(dx_x_);
    map_common::releaseStorage(dx_y_);
    map_common::releaseStorage(dy_y_);
    map_common::releaseStorage(live_x_);
    map_common::releaseStorage(live_y_);
    map_common::releaseStorage(seam_row_);
  }
}

void DistanceBand::lower(const Entry& e, std::uint32_t s) {
  const Cell c = cells_[s];
  const Vec3i& n = grid_.dims();
  const bool interior =
      e.x > 0 && e.y > 0 && e.z > 0 && e.x + 1 < n.x() && e.y + 1 < n.y() && e.z + 1 < n.z();
  const std::ptrdiff_t sy = grid_.strideY(), sz = grid_.strideZ();
  for (const Neighbour& d : kNeighbours) {
    // A neighbour toward the obstacle is nearer to it than this voxel and gets it from a
    // voxel nearer still: propagate outward only (a third fewer neighbours).
    if (d.dx * c.dx + d.dy * c.dy + d.dz * c.dz > 0) continue;
    if (!interior && !grid_.contains(e.x + d.dx, e.y + d.dy, e.z + d.dz)) continue;
    // Offset from the neighbour to this voxel's obstacle.
    const int ox = c.dx - d.dx, oy = c.dy - d.dy, oz = c.dz - d.dz;
    const int sq = ox * ox + oy * oy + oz * oz;
    if (sq > band_sq_) continue;
    Cell& m = cells_[grid_.step(s, d.dx + d.dy * sy + d.dz * sz)];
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
  const bool interior =
      e.x > 0 && e.y > 0 && e.z > 0 && e.x + 1 < n.x() && e.y + 1 < n.y() && e.z + 1 < n.z();
  const std::ptrdiff_t sy = grid_.strideY(), sz = grid_.strideZ();
  for (const Neighbour& d : kNeighbours) {
    if (!interior && !grid_.contains(e.x + d.dx, e.y + d.dy, e.z + d.dz)) continue;
    const std::uint32_t mi = grid_.step(s, d.dx + d.dy * sy + d.dz * sz);
    Cell& m = cells_[mi];
    if (!m.known() || (m.flags & kRaise)) continue;
    const Entry me{std::uint16_t(e.x + d.dx), std::uint16_t(e.y + d.dy), std::uint16_t(e.z + d.dz)};
    // Queued at its old distance either way: cleared, it carries the raise on; still valid,
    // it lowers back into the region the raise wave clears.
    const int old_sq = m.sqDistance();
    if (!closestIsObstacle(mi, m)) {
      m.dx = Cell::kNone;
      m.dy = m.dz = 0;
      m.flags |= kRaise;
    }
    push(me, old_sq);
  }
}

namespace {
// Squared distances in 16 bits: kFar stays above every band value and kFar + r^2 fits.
constexpr std::int16_t kFar = 16000;
static_assert(kFar > DistanceBand::kMaxRadius * DistanceBand::kMaxRadius &&
              kFar + DistanceBand::kMaxRadius * DistanceBand::kMaxRadius < 32767);
// Work runs in chunks of this many voxels along x; a chunk with nothing within the radius
// is skipped, which is most of a map.
constexpr int kChunk = 32;
const std::array<DistanceBand::Cell, kChunk> kEmptyChunk = [] {
  std::array<DistanceBand::Cell, kChunk> a;
  a.fill(DistanceBand::Cell{});
  return a;
}();

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(__SANITIZE_ADDRESS__)
#define POIPLAN_BAND_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define POIPLAN_BAND_CLONES
#endif

/// best = min(best, sq + add) over n voxels, carrying the offsets of the winners: `a`
/// from `a_in`, `b` set to `b_value`. Written with masks so that it vectorises; ties keep
/// the earlier (nearer) tap.
POIPLAN_BAND_CLONES
void minTap(int n, const std::int16_t* __restrict sq, std::int16_t add,
            const std::int8_t* __restrict a_in, std::int16_t* __restrict best,
            std::int8_t* __restrict a, std::int8_t* __restrict b, std::int8_t b_value) {
  for (int x = 0; x < n; ++x) {
    const std::int16_t v = std::int16_t(sq[x] + add);
    const std::int16_t m = std::int16_t(-std::int16_t(v < best[x]));
    const std::int8_t m8 = std::int8_t(m);
    best[x] = std::int16_t((v & m) | (best[x] & ~m));
    if (a_in) a[x] = std::int8_t((a_in[x] & m8) | (a[x] & ~m8));
    b[x] = std::int8_t((b_value & m8) | (b[x] & ~m8));
  }
}
}  // namespace

void DistanceBand::rebuild(const Vec3i& lo, const Vec3i& hi) {
  const int r = radius_;
  const Vec3i last = grid_.dims() - Vec3i::Ones();
  const Vec3i in_lo = (lo.array() - r).max(0), in_hi = (hi.array() + r).min(last.array());
  const int bx = hi.x() - lo.x() + 1, by = hi.y() - lo.y() + 1, iy = in_hi.y() - in_lo.y() + 1;
  const int chunks = (bx + kChunk - 1) / kChunk;
  const int ring = 2 * r + 1;
  const std::size_t plane = std::size_t(bx) * by;
  sq_x_.resize(std::size_t(bx) * iy);
  dx_x_.resize(sq_x_.size());
  live_x_.resize(std::size_t(chunks) * iy);
  sq_y_.resize(plane * ring);
  dx_y_.resize(sq_y_.size());
  dy_y_.resize(sq_y_.size());
  live_y_.resize(std::size_t(chunks) * by * ring);
  static_assert(sizeof(Cell) == 4);

  // The x pass of one row: squared distance along x to the nearest obstacle within r.
  // Obstacles are found in the bitset (one bit per voxel), not in the cells: a row of the
  // 40 m forest is 50 bytes of bits instead of 1.6 kB of cells.
  const auto passX = [&](int y, int z) {
    std::int16_t* sq = sq_x_.data() + std::size_t(y - in_lo.y()) * bx;
    std::int8_t* dx = dx_x_.data() + std::size_t(y - in_lo.y()) * bx;
    std::uint8_t* live = live_x_.data() + std::size_t(y - in_lo.y()) * chunks;
    std::fill(sq, sq + bx, kFar);
    std::fill(live, live + chunks, std::uint8_t(0));
    const auto run = [&](int a, int b) {  // obstacles a..b
      const int x0 = std::max(a - r, lo.x()), x1 = std::min(b + r, hi.x());
      for (int x = x0; x <= x1; ++x) {
        const int d = x < a ? a - x : (x > b ? b - x : 0);  // obstacle minus x
        if (d * d < sq[x - lo.x()]) {
          sq[x - lo.x()] = std::int16_t(d * d);
          dx[x - lo.x()] = std::int8_t(d);
        }
      }
      if (x0 <= x1)
        std::fill(live + (x0 - lo.x()) / kChunk, live + (x1 - lo.x()) / kChunk + 1,
                  std::uint8_t(1));
    };
    forEachRun(obstacle_bits_, grid_.index(in_lo.x(), y, z),
               std::size_t(in_hi.x() - in_lo.x() + 1), grid_.size(), in_lo.x(), run);
  };

  // Calls f(x0, n) for each run of consecutive live chunks of `live`.
  const auto forLiveRuns = [&](const std::uint8_t* live, auto&& f) {
    for (int c = 0; c < chunks;) {
      if (!live[c]) {
        ++c;
        continue;
      }
      const int c0 = c;
      while (c < chunks && live[c]) ++c;
      f(c0 * kChunk, std::min(c * kChunk, bx) - c0 * kChunk);
    }
  };

  // Calls f(y0, n) for each run of consecutive rows y0 .. y0 + n - 1 in [y_lo, y_hi] whose
  // flag live[y - y_base] is set.
  const auto forLiveRows = [](const std::uint8_t* live, int y_base, int y_lo, int y_hi, auto&& f) {
    for (int y = y_lo; y <= y_hi;) {
      if (!live[y - y_base]) {
        ++y;
        continue;
      }
      const int y0 = y;
      while (y <= y_hi && live[y - y_base]) ++y;
      f(y0, y - y0);
    }
  };
  // A box at most two chunks wide (the frames' boxes around a few changed voxels, 10 to 60
  // voxels across): its rows are contiguous in the scratch planes, so that each tap runs over
  // a run of live rows at once instead of row by row (11 calls of a few voxels per row and
  // pass). A row is live when any of its chunks is (the skipped work is only ever taps that
  // cannot win), and each voxel sees the same taps in the same order: the cells are the same.
  const bool narrow = chunks <= 2;
  std::vector<std::uint8_t> x_row_live(narrow ? std::size_t(iy) : 0);  // plane z's x pass

  // The x and y passes of plane z, into ring slot z % ring.
  const auto passXY = [&](int z) {
    for (int y = in_lo.y(); y <= in_hi.y(); ++y) passX(y, z);
    const std::size_t slot = std::size_t(z % ring);
    if (narrow) {
      for (int i = 0; i < iy; ++i) {
        std::uint8_t any = 0;
        for (int c = 0; c < chunks; ++c) any |= live_x_[std::size_t(i) * chunks + std::size_t(c)];
        x_row_live[std::size_t(i)] = any;
      }
      // The row flags of the y pass go into every chunk of the row (the z pass reads chunk 0).
      std::int16_t* best = sq_y_.data() + slot * plane;
      std::uint8_t* live = live_y_.data() + slot * by * chunks;
      std::fill(best, best + plane, kFar);
      std::fill(live, live + std::size_t(by) * chunks, std::uint8_t(0));
      for (int k = 0; k <= 2 * r; ++k) {
        const int d = (k & 1) ? -(k + 1) / 2 : k / 2;
        // Rows y whose y + d lies in the input.
        const int y_lo = std::max(lo.y(), in_lo.y() - d), y_hi = std::min(hi.y(), in_hi.y() - d);
        for (int y = y_lo; y <= y_hi; ++y)
          for (int c = 0; c < chunks; ++c)
            live[std::size_t(y - lo.y()) * chunks + std::size_t(c)] |=
                x_row_live[std::size_t(y + d - in_lo.y())];
        forLiveRows(x_row_live.data(), in_lo.y() - d, y_lo, y_hi, [&](int y0, int n) {
          const std::size_t in = std::size_t(y0 + d - in_lo.y()) * bx;
          const std::size_t row = slot * plane + std::size_t(y0 - lo.y()) * bx;
          minTap(n * bx, sq_x_.data() + in, std::int16_t(d * d), dx_x_.data() + in,
                 sq_y_.data() + row, dx_y_.data() + row, dy_y_.data() + row, std::int8_t(d));
        });
      }
      for (std::size_t i = 0; i < plane; ++i) best[i] = best[i] > band_sq_ ? kFar : best[i];
      return;
    }
    for (int y = lo.y(); y <= hi.y(); ++y) {
      const std::size_t row = slot * plane + std::size_t(y - lo.y()) * bx;
      std::uint8_t* live = live_y_.data() + (slot * by + std::size_t(y - lo.y())) * chunks;
      std::int16_t* best = sq_y_.data() + row;
      std::fill(best, best + bx, kFar);
      std::fill(live, live + chunks, std::uint8_t(0));
      // Nearer rows first, so that ties keep the smallest offset.
      for (int k = 0; k <= 2 * r; ++k) {
        const int d = (k & 1) ? -(k + 1) / 2 : k / 2;
        const int yy = y + d;
        if (yy < in_lo.y() || yy > in_hi.y()) continue;
        const std::size_t in = std::size_t(yy - in_lo.y());
        const std::uint8_t* in_live = live_x_.data() + in * chunks;
        for (int c = 0; c < chunks; ++c) live[c] |= in_live[c];
        forLiveRuns(in_live, [&](int x0, int n) {
          minTap(n, sq_x_.data() + in * bx + x0, std::int16_t(d * d), dx_x_.data() + in * bx + x0,
                 best + x0, dx_y_.data() + row + x0, dy_y_.data() + row + x0, std::int8_t(d));
        });
      }
      for (int x = 0; x < bx; ++x) best[x] = best[x] > band_sq_ ? kFar : best[x];
    }
  };

  // The z pass, plane by plane, reading the ring; then the cells are written.
  std::vector<std::int16_t> best_z(static_cast<std::size_t>(bx));
  std::vector<std::int8_t> offset_z(static_cast<std::size_t>(bx));
  std::int16_t* best = best_z.data();
  std::int8_t* bdz = offset_z.data();
  std::vector<std::uint8_t> live_z(static_cast<std::size_t>(chunks));
  // Ring offset of plane z + d, at index d + r.
  std::vector<std::size_t> slot_base(static_cast<std::size_t>(ring));
  // A narrow box's z pass runs over whole planes: best and offsets per voxel of the plane,
  // a live flag per row.
  std::vector<std::int16_t> best_plane(narrow ? plane : 0);
  std::vector<std::int8_t> offset_plane(narrow ? plane : 0);
  std::vector<std::uint8_t> live_rows(narrow ? std::size_t(by) : 0), slot_rows(live_rows.size());
  int computed = in_lo.z() - 1;  // planes up to here are in the ring
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (; computed < std::min(z + r, in_hi.z());) passXY(++computed);
    for (int d = -r; d <= r; ++d)
      slot_base[std::size_t(d + r)] = std::size_t((z + d + ring) % ring) * plane;
    if (narrow) {
      std::fill(best_plane.begin(), best_plane.end(), kFar);
      std::fill(offset_plane.begin(), offset_plane.end(), std::int8_t(0));
      std::fill(live_rows.begin(), live_rows.end(), std::uint8_t(0));
      for (int k = 0; k <= 2 * r; ++k) {
        const int d = (k & 1) ? -(k + 1) / 2 : k / 2;
        const int zz = z + d;
        if (zz < in_lo.z() || zz > in_hi.z()) continue;
        const std::size_t slot = std::size_t(zz % ring);
        // Row y's flag in its chunk 0 (every chunk of a row holds it, passXY).
        const std::uint8_t* live = live_y_.data() + slot * by * chunks;
        for (int y = 0; y < by; ++y) {
          slot_rows[std::size_t(y)] = live[std::size_t(y) * chunks];
          live_rows[std::size_t(y)] |= slot_rows[std::size_t(y)];
        }
        forLiveRows(slot_rows.data(), lo.y(), lo.y(), hi.y(), [&](int y0, int n) {
          const std::size_t row = std::size_t(y0 - lo.y()) * bx;
          minTap(n * bx, sq_y_.data() + slot * plane + row, std::int16_t(d * d), nullptr,
                 best_plane.data() + row, nullptr, offset_plane.data() + row, std::int8_t(d));
        });
      }
    }
    for (int y = lo.y(); y <= hi.y(); ++y) {
      const std::size_t row = std::size_t(y - lo.y()) * bx;
      if (narrow) {
        best = best_plane.data() + row;
        bdz = offset_plane.data() + row;
        std::fill(live_z.begin(), live_z.end(), live_rows[std::size_t(y - lo.y())]);
      } else {
        std::fill(best, best + bx, kFar);
        std::fill(live_z.begin(), live_z.end(), std::uint8_t(0));
        for (int k = 0; k <= 2 * r; ++k) {
          const int d = (k & 1) ? -(k + 1) / 2 : k / 2;
          const int zz = z + d;
          if (zz < in_lo.z() || zz > in_hi.z()) continue;
          const std::size_t slot = std::size_t(zz % ring);
          const std::uint8_t* live =
              live_y_.data() + (slot * by + std::size_t(y - lo.y())) * chunks;
          for (int c = 0; c < chunks; ++c) live_z[std::size_t(c)] |= live[c];
          forLiveRuns(live, [&](int x0, int n) {
            minTap(n, sq_y_.data() + slot * plane + row + x0, std::int16_t(d * d), nullptr,
                   best + x0, nullptr, bdz + x0, std::int8_t(d));
          });
        }
      }
      // A row that crosses a moved window's seam is worked on in seam_row_ and copied back.
      const std::size_t first = grid_.index(lo.x(), y, z), n = grid_.size();
      const bool seam = first + std::size_t(bx) > n;
      const std::size_t head = seam ? n - first : std::size_t(bx);
      Cell* out = cells_.data() + first;
      if (seam) {
        seam_row_.resize(std::size_t(bx));
        std::copy(cells_.begin() + std::ptrdiff_t(first), cells_.end(), seam_row_.begin());
        std::copy(cells_.begin(), cells_.begin() + std::ptrdiff_t(std::size_t(bx) - head),
                  seam_row_.begin() + std::ptrdiff_t(head));
        out = seam_row_.data();
      }
      for (int c = 0; c < chunks; ++c) {
        const int x0 = c * kChunk, x1 = std::min(x0 + kChunk, bx);
        const std::size_t bytes = std::size_t(x1 - x0) * sizeof(Cell);
        if (!live_z[std::size_t(c)]) {
          // Nothing within reach, so no obstacle either: empty cells, stored only where
          // the cells differ (after a reset they do not, and an unchanged line is not
          // written back to memory).
          if (std::memcmp(out + x0, kEmptyChunk.data(), bytes) != 0)
            std::memcpy(out + x0, kEmptyChunk.data(), bytes);
          continue;
        }
        // Branch-free: whether a voxel is in the band is data dependent. bdz stays in
        // [-r, r] (it starts at 0), so `at` is valid even where the value is not used.
        // The cells are written without being read: a voxel is an obstacle exactly where
        // its distance is 0, and the rebuild ends every pending raise.
        for (int x = x0; x < x1; ++x) {
          const bool in = best[x] <= band_sq_;
          const std::size_t at = slot_base[std::size_t(bdz[x] + r)] + row + std::size_t(x);
          Cell cell;
          cell.dx = in ? dx_y_[at] : Cell::kNone;
          cell.dy = in ? dy_y_[at] : std::int8_t(0);
          cell.dz = in ? bdz[x] : std::int8_t(0);
          cell.flags = best[x] == 0 ? std::uint8_t(kObstacle) : std::uint8_t(0);
          out[x] = cell;
        }
      }
      if (seam) {
        std::copy(seam_row_.begin(), seam_row_.begin() + std::ptrdiff_t(head),
                  cells_.begin() + std::ptrdiff_t(first));
        std::copy(seam_row_.begin() + std::ptrdiff_t(head), seam_row_.end(), cells_.begin());
      }
    }
  }
}

void DistanceBand::rebuildThinX(const Vec3i& lo, const Vec3i& hi) {
  // rebuild()'s three passes in its order and with its ties (so the cells are the same), on
  // scratch transposed to rows along y: A[x][y] holds plane z's x pass, the ring B[z][x][y]
  // the y pass of 2 r + 1 planes.
  const int r = radius_;
  const Vec3i last = grid_.dims() - Vec3i::Ones();
  const Vec3i in_lo = (lo.array() - r).max(0), in_hi = (hi.array() + r).min(last.array());
  const int bx = hi.x() - lo.x() + 1, by = hi.y() - lo.y() + 1, iy = in_hi.y() - in_lo.y() + 1;
  const int ring = 2 * r + 1;
  const std::size_t plane = std::size_t(bx) * by;  // one plane of B
  sq_x_.resize(std::size_t(bx) * iy);
  dx_x_.resize(sq_x_.size());
  sq_y_.resize(plane * ring);
  dx_y_.resize(sq_y_.size());
  dy_y_.resize(sq_y_.size());
  const std::size_t n_grid = grid_.size();

  // The x pass of plane z: for every row y of the grown box, the squared distance along x
  // from each x of the box to the nearest obstacle within r, from the runs of set bits.
  const auto passX = [&](int z) {
    std::fill(sq_x_.begin(), sq_x_.end(), kFar);
    for (int y = in_lo.y(); y <= in_hi.y(); ++y) {
      const std::size_t col = std::size_t(y - in_lo.y());
      const auto run = [&](int a, int b) {  // obstacles a..b
        const int x0 = std::max(a - r, lo.x()), x1 = std::min(b + r, hi.x());
        for (int x = x0; x <= x1; ++x) {
          const int d = x < a ? a - x : (x > b ? b - x : 0);
          const std::size_t at = std::size_t(x - lo.x()) * iy + col;
          if (d * d < sq_x_[at]) {
            sq_x_[at] = std::int16_t(d * d);
            dx_x_[at] = std::int8_t(d);
          }
        }
      };
      forEachRun(obstacle_bits_, grid_.index(in_lo.x(), y, z),
                 std::size_t(in_hi.x() - in_lo.x() + 1), n_grid, in_lo.x(), run);
    }
  };

  // The y pass of plane z into ring slot z % ring: taps along the rows, nearer rows first.
  const auto passXY = [&](int z) {
    passX(z);
    const std::size_t slot = std::size_t(z % ring) * plane;
    for (int xx = 0; xx < bx; ++xx) {
      std::int16_t* best = sq_y_.data() + slot + std::size_t(xx) * by;
      std::int8_t* bdx = dx_y_.data() + slot + std::size_t(xx) * by;
      std::int8_t* bdy = dy_y_.data() + slot + std::size_t(xx) * by;
      const std::int16_t* in_sq = sq_x_.data() + std::size_t(xx) * iy;
      const std::int8_t* in_dx = dx_x_.data() + std::size_t(xx) * iy;
      std::fill(best, best + by, kFar);
      for (int k = 0; k <= 2 * r; ++k) {
        const int d = (k & 1) ? -(k + 1) / 2 : k / 2;
        // The rows y of the box whose y + d lies in the grown box.
        const int y0 = std::max(lo.y(), in_lo.y() - d), y1 = std::min(hi.y(), in_hi.y() - d);
        if (y0 > y1) continue;
        const std::size_t src = std::size_t(y0 + d - in_lo.y()), dst = std::size_t(y0 - lo.y());
        minTap(y1 - y0 + 1, in_sq + src, std::int16_t(d * d), in_dx + src, best + dst, bdx + dst,
               bdy + dst, std::int8_t(d));
      }
      for (int y = 0; y < by; ++y) best[y] = best[y] > band_sq_ ? kFar : best[y];
    }
  };

  // The z pass of plane z for every x of the box, then the cells, row by row.
  std::vector<std::int16_t> best_z(plane);
  std::vector<std::int8_t> offset_z(plane);
  std::vector<std::size_t> slot_base(static_cast<std::size_t>(ring));
  int computed = in_lo.z() - 1;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (; computed < std::min(z + r, in_hi.z());) passXY(++computed);
    for (int d = -r; d <= r; ++d)
      slot_base[std::size_t(d + r)] = std::size_t((z + d + ring) % ring) * plane;
    std::fill(best_z.begin(), best_z.end(), kFar);
    std::fill(offset_z.begin(), offset_z.end(), std::int8_t(0));
    for (int k = 0; k <= 2 * r; ++k) {
      const int d = (k & 1) ? -(k + 1) / 2 : k / 2;
      const int zz = z + d;
      if (zz < in_lo.z() || zz > in_hi.z()) continue;
      minTap(int(plane), sq_y_.data() + std::size_t(zz % ring) * plane, std::int16_t(d * d),
             nullptr, best_z.data(), nullptr, offset_z.data(), std::int8_t(d));
    }
    for (int y = lo.y(); y <= hi.y(); ++y) {
      const std::size_t yy = std::size_t(y - lo.y());
      std::uint32_t i = grid_.index(lo.x(), y, z);
      for (int xx = 0; xx < bx; ++xx, i = grid_.next(i)) {
        const std::size_t v = std::size_t(xx) * by + yy;
        const std::int16_t b = best_z[v];
        const bool in = b <= band_sq_;
        const std::size_t at = slot_base[std::size_t(offset_z[v] + r)] + v;
        Cell cell;
        cell.dx = in ? dx_y_[at] : Cell::kNone;
        cell.dy = in ? dy_y_[at] : std::int8_t(0);
        cell.dz = in ? offset_z[v] : std::int8_t(0);
        cell.flags = b == 0 ? std::uint8_t(kObstacle) : std::uint8_t(0);
        cells_[i] = cell;
      }
    }
  }
}

}  // namespace poiplan::heuristic_map
