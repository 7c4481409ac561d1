#include "occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "map_params.hpp"
#include "poiplan/error.hpp"
#include "raycast.hpp"
#include "storage.hpp"

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#endif

namespace poiplan::map_common {

namespace {
double logit(double p) {
  return std::log(p / (1.0 - p));
}
int quantise(double log_odds) {
  return int(std::lround(log_odds * OccupancyGrid::kLogOddsScale));
}

/// End codes of endVoxels(): a voxel index (below 2^27) or kEndOutside, with kHitBit for a
/// hit; or kEndJunk. With the sensor inside the grid, a ray that ends beyond it has the voxel
/// where it enters the grid (walked from its end) with kEntryBit instead of kEndOutside.
constexpr std::uint32_t kHitBit = 0x80000000u;
constexpr std::uint32_t kEntryBit = 0x40000000u;
constexpr std::uint32_t kEndOutside = 0x7ffffffeu;  ///< the ray ends beyond the grid
constexpr std::uint32_t kEndJunk = 0x7fffffffu;     ///< not finite, or at the sensor itself
static_assert(VoxelGrid::kMaxVoxels < kEntryBit);

/// What endVoxels() needs of the frame and the grid.
struct EndFrame {
  double ox, oy, oz;     ///< sensor [m]
  double gx, gy, gz;     ///< grid origin [m]
  double inv;            ///< 1 / resolution
  double range, range2;  ///< [m], [m^2]
  double nx, ny, nz;     ///< dims
  std::int32_t sy, sz, ring, size;  ///< strides, ring offset, voxel count (all below 2^28)
  /// The sensor lies in the grid, at (bx, by, bz) in voxel units: rays that end beyond the
  /// grid get the voxel where they enter it (kEntryBit), as clipSegment finds it.
  bool sensor_inside;
  double bx, by, bz;
};

/// The first half of insertFrame's pass over the points, without a branch: for each point,
/// the voxel where its ray ends (the point itself when within range, else the point at the
/// range on the ray: origin + ray * (range / |ray|)), then VoxelGrid::indexOf's arithmetic.
/// endVoxelsAvx2() computes the same, bit for bit, four points at a time.
void endVoxelsScalar(const double* __restrict p, std::size_t n, const EndFrame& e,
                     std::uint32_t* __restrict code) {
  for (std::size_t k = 0; k < n; ++k) {
    const double px = p[3 * k], py = p[3 * k + 1], pz = p[3 * k + 2];
    const double dx = px - e.ox, dy = py - e.oy, dz = pz - e.oz;
    const double l2 = dx * dx + dy * dy + dz * dz;
    // Not finite: a NaN or an infinity in the ray makes this NaN (inf * 0).
    const bool finite = dx * 0.0 + dy * 0.0 + dz * 0.0 == 0.0;
    const bool valid = finite & (l2 > 0.0);
    const bool hit = l2 <= e.range2;
    const double f = e.range / std::sqrt(l2);
    const double ex = hit ? px : e.ox + dx * f, ey = hit ? py : e.oy + dy * f,
                 ez = hit ? pz : e.oz + dz * f;
    const double ux = (ex - e.gx) * e.inv, uy = (ey - e.gy) * e.inv, uz = (ez - e.gz) * e.inv;
    const bool inside = (ux >= 0.0) & (uy >= 0.0) & (uz >= 0.0) & (ux < e.nx) & (uy < e.ny) &
                        (uz < e.nz);
    // Beyond the grid, with the sensor inside: where the ray from the end to the sensor enters
    // the grid, computed as clipSegment does for a segment that ends inside (the start moved
    // to the last face it lies beyond, one division per such face, then truncated and clamped).
    double ax = ux, ay = uy, az = uz;
    if (!inside && e.sensor_inside) {
      const double d[3] = {e.bx - ux, e.by - uy, e.bz - uz}, u[3] = {ux, uy, uz},
                   extent[3] = {e.nx, e.ny, e.nz};
      double t0 = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double face = u[a] < 0.0 ? 0.0 : extent[a];
        if (u[a] < 0.0 || u[a] >= extent[a]) t0 = std::max(t0, (face - u[a]) / d[a]);
      }
      if (t0 > 0.0) {
        ax = ux + t0 * d[0];
        ay = uy + t0 * d[1];
        az = uz + t0 * d[2];
      }
    }
    const bool entry = !inside && e.sensor_inside;
    const bool located = inside || entry;
    // Inside the grid truncation is floor; elsewhere the coordinates are not used.
    const std::int32_t ix = std::clamp(std::int32_t(located && ax < 2e9 ? ax : 0.0), 0, std::int32_t(e.nx) - 1),
                       iy = std::clamp(std::int32_t(located && ay < 2e9 ? ay : 0.0), 0, std::int32_t(e.ny) - 1),
                       iz = std::clamp(std::int32_t(located && az < 2e9 ? az : 0.0), 0, std::int32_t(e.nz) - 1);
    std::int32_t i = ix + iy * e.sy + iz * e.sz + e.ring;
    i -= i >= e.size ? e.size : 0;
    const std::uint32_t voxel =
        (located ? std::uint32_t(i) | (entry ? kEntryBit : 0u) : kEndOutside) | (hit ? kHitBit : 0u);
    code[k] = valid ? voxel : kEndJunk;
  }
}

#if defined(__GNUC__) && defined(__x86_64__)
#define POIPLAN_HAVE_AVX2_PATH 1
/// endVoxelsScalar() four points per register: the same operations in the same order (no
/// fused multiply-add), so the same codes. The points are read as three registers of
/// x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3 and regrouped by coordinate.
/// Four 64-bit masks as four 32-bit lanes (their even halves).
__attribute__((target("avx2"))) inline __m128i narrowMask(__m256d m) {
  const __m256i even = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
  return _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(_mm256_castpd_si256(m), even));
}

/// Per lane, the ray parameter of the face a coordinate `c` lies beyond ([0, extent) in voxel
/// units), along `d`: (face - c) / d, or 0 when it lies within (endVoxelsScalar's loop).
__attribute__((target("avx2"))) inline __m256d faceT(__m256d c, __m256d extent, __m256d d) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256d lo = _mm256_cmp_pd(c, zero, _CMP_LT_OQ),
                out = _mm256_or_pd(lo, _mm256_cmp_pd(c, extent, _CMP_GE_OQ));
  const __m256d face = _mm256_andnot_pd(lo, extent);
  return _mm256_and_pd(out, _mm256_div_pd(_mm256_sub_pd(face, c), d));
}

/// Four 32-bit lanes clamped to [0, hi].
__attribute__((target("avx2"))) inline __m128i clampLane(__m128i v, __m128i hi) {
  return _mm_max_epi32(_mm_min_epi32(v, hi), _mm_setzero_si128());
}

__attribute__((target("avx2"))) void endVoxelsAvx2(const double* __restrict p, std::size_t n,
                                                    const EndFrame& e,
                                                    std::uint32_t* __restrict code) {
  const __m256d ox = _mm256_set1_pd(e.ox), oy = _mm256_set1_pd(e.oy), oz = _mm256_set1_pd(e.oz);
  const __m256d gx = _mm256_set1_pd(e.gx), gy = _mm256_set1_pd(e.gy), gz = _mm256_set1_pd(e.gz);
  const __m256d inv = _mm256_set1_pd(e.inv), range = _mm256_set1_pd(e.range),
                range2 = _mm256_set1_pd(e.range2), zero = _mm256_setzero_pd();
  const __m256d nx = _mm256_set1_pd(e.nx), ny = _mm256_set1_pd(e.ny), nz = _mm256_set1_pd(e.nz);
  const __m128i sy = _mm_set1_epi32(e.sy), sz = _mm_set1_epi32(e.sz), ring = _mm_set1_epi32(e.ring),
                size = _mm_set1_epi32(e.size), size_minus_1 = _mm_set1_epi32(e.size - 1);
  const __m256d sensor_in = _mm256_castsi256_pd(_mm256_set1_epi64x(e.sensor_inside ? -1 : 0));
  const __m256d bx = _mm256_set1_pd(e.bx), by = _mm256_set1_pd(e.by), bz = _mm256_set1_pd(e.bz);
  const __m128i dmax_x = _mm_set1_epi32(std::int32_t(e.nx) - 1),
                dmax_y = _mm_set1_epi32(std::int32_t(e.ny) - 1),
                dmax_z = _mm_set1_epi32(std::int32_t(e.nz) - 1),
                entry_bit = _mm_set1_epi32(std::int32_t(kEntryBit));
  const __m128i outside = _mm_set1_epi32(std::int32_t(kEndOutside)),
                hit_bit = _mm_set1_epi32(std::int32_t(kHitBit)),
                junk = _mm_set1_epi32(std::int32_t(kEndJunk));
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    const double* q = p + 3 * k;
    const __m256d a = _mm256_loadu_pd(q), b = _mm256_loadu_pd(q + 4), c = _mm256_loadu_pd(q + 8);
    const __m256d u = _mm256_blend_pd(a, b, 0xC);           // x0 y0 | x2 y2
    const __m256d v = _mm256_permute2f128_pd(a, c, 0x21);   // z0 x1 | z2 x3
    const __m256d w = _mm256_blend_pd(b, c, 0xC);           // y1 z1 | y3 z3
    const __m256d px = _mm256_shuffle_pd(u, v, 0xA), py = _mm256_shuffle_pd(u, w, 0x5),
                  pz = _mm256_shuffle_pd(v, w, 0xA);
    const __m256d dx = _mm256_sub_pd(px, ox), dy = _mm256_sub_pd(py, oy),
                  dz = _mm256_sub_pd(pz, oz);
    const __m256d l2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                     _mm256_mul_pd(dz, dz));
    const __m256d finite = _mm256_cmp_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, zero), _mm256_mul_pd(dy, zero)),
                      _mm256_mul_pd(dz, zero)),
        zero, _CMP_EQ_OQ);
    const __m256d valid = _mm256_and_pd(finite, _mm256_cmp_pd(l2, zero, _CMP_GT_OQ));
    const __m256d hit = _mm256_cmp_pd(l2, range2, _CMP_LE_OQ);
    const __m256d f = _mm256_div_pd(range, _mm256_sqrt_pd(l2));
    const __m256d ex = _mm256_blendv_pd(_mm256_add_pd(ox, _mm256_mul_pd(dx, f)), px, hit);
    const __m256d ey = _mm256_blendv_pd(_mm256_add_pd(oy, _mm256_mul_pd(dy, f)), py, hit);
    const __m256d ez = _mm256_blendv_pd(_mm256_add_pd(oz, _mm256_mul_pd(dz, f)), pz, hit);
    const __m256d ux = _mm256_mul_pd(_mm256_sub_pd(ex, gx), inv),
                  uy = _mm256_mul_pd(_mm256_sub_pd(ey, gy), inv),
                  uz = _mm256_mul_pd(_mm256_sub_pd(ez, gz), inv);
    const __m256d inside = _mm256_and_pd(
        _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(ux, zero, _CMP_GE_OQ),
                                    _mm256_cmp_pd(uy, zero, _CMP_GE_OQ)),
                      _mm256_and_pd(_mm256_cmp_pd(uz, zero, _CMP_GE_OQ),
                                    _mm256_cmp_pd(ux, nx, _CMP_LT_OQ))),
        _mm256_and_pd(_mm256_cmp_pd(uy, ny, _CMP_LT_OQ), _mm256_cmp_pd(uz, nz, _CMP_LT_OQ)));
    // Beyond the grid with the sensor inside: the entry voxel (endVoxelsScalar), all lanes.
    const __m256d entry = _mm256_andnot_pd(inside, sensor_in),
                  located = _mm256_or_pd(inside, entry);
    __m256d ax = ux, ay = uy, az = uz;
    if (_mm256_movemask_pd(entry) != 0) {  // most groups of four end inside: no divisions
      const __m256d ddx = _mm256_sub_pd(bx, ux), ddy = _mm256_sub_pd(by, uy),
                    ddz = _mm256_sub_pd(bz, uz);
      const __m256d t0 = _mm256_max_pd(
          _mm256_max_pd(_mm256_max_pd(zero, faceT(ux, nx, ddx)), faceT(uy, ny, ddy)),
          faceT(uz, nz, ddz));
      const __m256d moved = _mm256_and_pd(entry, _mm256_cmp_pd(t0, zero, _CMP_GT_OQ));
      ax = _mm256_blendv_pd(ux, _mm256_add_pd(ux, _mm256_mul_pd(t0, ddx)), moved);
      ay = _mm256_blendv_pd(uy, _mm256_add_pd(uy, _mm256_mul_pd(t0, ddy)), moved);
      az = _mm256_blendv_pd(uz, _mm256_add_pd(uz, _mm256_mul_pd(t0, ddz)), moved);
    }
    const __m128i ix = clampLane(_mm256_cvttpd_epi32(_mm256_and_pd(ax, located)), dmax_x),
                  iy = clampLane(_mm256_cvttpd_epi32(_mm256_and_pd(ay, located)), dmax_y),
                  iz = clampLane(_mm256_cvttpd_epi32(_mm256_and_pd(az, located)), dmax_z);
    __m128i i = _mm_add_epi32(_mm_add_epi32(ix, _mm_mullo_epi32(iy, sy)),
                              _mm_add_epi32(_mm_mullo_epi32(iz, sz), ring));
    i = _mm_sub_epi32(i, _mm_and_si128(_mm_cmpgt_epi32(i, size_minus_1), size));
    i = _mm_or_si128(i, _mm_and_si128(narrowMask(entry), entry_bit));
    const __m128i voxel =
        _mm_or_si128(_mm_blendv_epi8(outside, i, narrowMask(located)), _mm_and_si128(narrowMask(hit), hit_bit));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(code + k),
                     _mm_blendv_epi8(junk, voxel, narrowMask(valid)));
  }
  endVoxelsScalar(p + 3 * k, n - k, e, code + k);
}
#endif

/// endVoxelsScalar(), four points at a time where the CPU has AVX2.
void endVoxels(const double* p, std::size_t n, const EndFrame& e, std::uint32_t* code) {
#if defined(POIPLAN_HAVE_AVX2_PATH)
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return endVoxelsAvx2(p, n, e, code);
#endif
  endVoxelsScalar(p, n, e, code);
}
}  // namespace

void OccupancyConfig::validate() const {
  occupancyTable().check(*this, "map");  // each value inside its declared range
  std::ostringstream s;
  if (!(p_occupied > clamp_min && p_occupied < clamp_max))
    s << "p_occupied = " << p_occupied << " must lie strictly between clamp_min = " << clamp_min
      << " and clamp_max = " << clamp_max << ", or no voxel could ever be "
      << (p_occupied >= clamp_max ? "occupied" : "free") << "; ";
  if (rolling) {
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
  releaseStorage(frame_);
  frame_.assign((grid_.size() + 63) / 64, FrameBits{});
  occupied_count_ = 0;
  frame_words_.clear();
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
  return cells_.capacity() * sizeof(Cell) + frame_.capacity() * sizeof(FrameBits) +
         (frame_words_.capacity() + end_codes_.capacity() + entry_points_.capacity()) *
             sizeof(std::uint32_t);
}

void OccupancyGrid::setState(std::uint32_t index, int log_odds, OccupancyChanges* changes) {
  Cell& c = cells_[index];
  c.log_odds = std::int16_t(log_odds);
  c.flags |= kObserved;
  setAtMin(index, log_odds == min_);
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
      // Unknown now: not at the lower clamp (whole words at once where they are whole).
      for (std::size_t i = first, end = first + count; i < end;) {
        const std::size_t b = i % 64, n = std::min<std::size_t>(64 - b, end - i);
        const std::uint64_t mask = n == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << n) - 1) << b;
        frame_[i / 64].at_min &= ~mask;
        i += n;
      }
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
  const int stop_after = config_.stopAfterTraversed() > 0 ? config_.stopAfterTraversed()
                                                         : std::numeric_limits<int>::max();
  Cell* const cells = cells_.data();
  FrameBits* const frame = frame_.data();
  int run = 0, i = 0;
  std::size_t misses = 0;
  for (;; ++i) {
    const std::ptrdiff_t idx = w.idx;
    FrameBits& fw = frame[idx >> 6];
    const std::uint64_t bit = frameBit(std::uint32_t(idx));
    if (fw.miss & bit) {
      // Traversed by an earlier ray of this frame: a long enough run of these ends the walk
      // (OccupancyConfig::merge_run); the sensor's voxel is visited regardless.
      if (++run >= stop_after && i < total) {
        ++i;
        break;
      }
    } else {
      run = 0;
      if (!(fw.hit & bit)) {  // another ray's end voxel keeps its hit
        if (!fw.any()) frame_words_.push_back(std::uint32_t(idx >> 6));
        fw.miss |= bit;
        // A voxel at the lower clamp (observed and free) stays as it is: its cell is neither
        // read nor written. That is most of a flight's free space after a few frames.
        if (!(fw.at_min & bit)) {
          Cell& c = cells[idx];
          const std::uint8_t f = c.flags;
          const int l = std::max(c.log_odds + miss_, min_);
          c.log_odds = std::int16_t(l);
          c.flags = std::uint8_t(f | kObserved);
          if (l == min_) fw.at_min |= bit;
          // A miss can only turn an occupied voxel free.
          if ((f & kOccupied) && l <= occupied_above_) {
            c.flags ^= kOccupied;
            --occupied_count_;
            changes->freed.push_back(std::uint32_t(idx));
          }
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
  entry_ends_.clear();
  outside_ends_.clear();
  // The end voxel of every point first (endVoxels: branch-free, vectorised), then the hits
  // and the rays in point order.
  const std::size_t n = frame.points_W.size();
  end_codes_.resize(n);
  // The sensor in voxel units, inside the grid as clipSegment tests it.
  const Vec3 sensor_u = grid_.toVoxelUnits(origin);
  const bool sensor_inside = (sensor_u.array() >= 0.0).all() &&
                             (sensor_u.array() < grid_.dims().cast<double>().array()).all();
  {
    const Vec3& g = grid_.origin();
    const Vec3i& d = grid_.dims();
    const EndFrame e{origin.x(), origin.y(), origin.z(),     g.x(),  g.y(),  g.z(),
                     1.0 / grid_.resolution(), range,        range2, double(d.x()),
                     double(d.y()),          double(d.z()),  std::int32_t(grid_.strideY()),
                     std::int32_t(grid_.strideZ()), std::int32_t(grid_.ring()),
                     std::int32_t(grid_.size()),    sensor_inside, sensor_u.x(),
                     sensor_u.y(),                  sensor_u.z()};
    if (n > 0) endVoxels(frame.points_W.data()->data(), n, e, end_codes_.data());
  }
  // The end point itself, for the points that cast a ray (as endVoxels computes it).
  const auto endOf = [&](std::size_t k, bool hit) {
    const Vec3& p = frame.points_W[k];
    if (hit) return p;
    const double dx = p.x() - origin.x(), dy = p.y() - origin.y(), dz = p.z() - origin.z();
    const double f = range / std::sqrt(dx * dx + dy * dy + dz * dz);
    return Vec3(origin.x() + dx * f, origin.y() + dy * f, origin.z() + dz * f);
  };
  // Neighbouring points of an image or a scan often end in the same voxel: a point that ends
  // where the previous one did has nothing to add unless it is a hit and the previous was not.
  std::uint32_t previous = kNoVoxel;
  bool previous_hit = false;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t code = end_codes_[k];
    if (code == kEndJunk) continue;
    const bool hit = (code & kHitBit) != 0;
    const std::uint32_t i = code & ~kHitBit;
    if (i == kEndOutside) {
      // From beyond the grid, the sensor outside it too: one per entry voxel, found below.
      outside_ends_.push_back(endOf(k, hit));
      continue;
    }
    if (i & kEntryBit) {  // (kEndOutside has that bit too)
      // From beyond the grid, entering it at voxel i: one ray per entry voxel, chosen below.
      entry_points_.push_back(std::uint32_t(k));
      continue;
    }
    if (i == previous && (previous_hit || !hit)) continue;
    previous = i;
    previous_hit = hit;
    FrameBits& fw = frameWord(i);
    const std::uint64_t bit = frameBit(i);
    if (hit && !(fw.hit & bit)) {
      fw.hit |= bit;
      update(i, hit_, changes);
    }
    if (fw.ray & bit) continue;
    fw.ray |= bit;
    ray_ends_.push_back(endOf(k, hit));
  }
  // Rays from beyond the grid, one per voxel where they enter it (the first point in order);
  // a voxel some ray ends in casts no second one. (The ray bits are those the casts below would
  // see: casting sets none.)
  for (const std::uint32_t k : entry_points_) {
    const std::uint32_t code = end_codes_[k], e = code & ~(kHitBit | kEntryBit);
    FrameBits& fw = frameWord(e);
    if (fw.ray & frameBit(e)) continue;
    fw.ray |= frameBit(e);
    entry_ends_.push_back(endOf(k, (code & kHitBit) != 0));
  }
  entry_points_.clear();
  // A run of voxels that earlier rays of this frame traversed (FrameBits::miss) ends the walk:
  // the ray has joined their path to the same sensor (OccupancyConfig::raycast, merge_run).
  // Another ray's end voxel (FrameBits::hit) keeps its hit and the walk goes through it.
  const auto cast = [&](const Vec3& end, bool from_outside) {
    ClippedSegment s;
    if (!clipSegment(grid_, end, origin, &s)) return;
    if (from_outside) {
      // A ray from beyond the grid: one per voxel where it enters.
      const std::uint32_t e = grid_.index(s.first);
      FrameBits& fw = frameWord(e);
      if (fw.ray & frameBit(e)) return;
      fw.ray |= frameBit(e);
    }
    ++stats.rays;
    // Walked from the end to the sensor; the end voxel of a hit is skipped (FrameBits::hit), the
    // sensor's own voxel is free space.
    if (grid_.wraps()) {
      castFreeSpace<true>(s, &stats, changes);
    } else {
      castFreeSpace<false>(s, &stats, changes);
    }
  };
  for (const Vec3& end : ray_ends_) cast(end, false);
  for (const Vec3& end : entry_ends_) cast(end, false);
  for (const Vec3& end : outside_ends_) cast(end, true);
  for (const std::uint32_t w : frame_words_) {
    FrameBits& b = frame_[w];
    b.miss = b.hit = b.ray = 0;
  }
  frame_words_.clear();
  last_frame_ = stats;
}

}  // namespace poiplan::map_common
