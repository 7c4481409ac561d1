#include "heuristic_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "poiplan/error.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace poiplan::heuristic_map {

namespace {
/// heuristic_map: each parameter stated once (param_table.hpp).
const ParamTable<HeuristicMapConfig>& table() {
  static const ParamTable<HeuristicMapConfig> built = [] {
    using C = HeuristicMapConfig;
    ParamTable<C> t;
    map_common::includeOccupancy(t)
        .number("d_map", &C::d_map, 0.0, 12.0, "m",
                "width of the long-term distance band: exact distances within d_map of an "
                "obstacle, updated incrementally (at most 126 voxels)")
        .number("blend_width", &C::blend_width, 0.0, 12.0, "m",
                "w of Eq. (3): long-term and POI distance are blended over [d_map - w, d_map]; "
                "0 gives the hard switch of Eq. (2); at most d_map")
        .integer("poi_scan_max", &C::poi_scan_max, 0, 1e7, "",
                 "POI counts up to this use the vectorised linear scan, larger ones the k-d "
                 "tree (the measured crossover, docs/maps.md)");
    return t;
  }();
  return built;
}
}  // namespace

void HeuristicMapConfig::validate() const {
  table().check(*this, "map 'heuristic_map'");
  occupancy.validate();
  std::ostringstream s;
  if (const auto why = DistanceBand::checkRadius(d_map, occupancy.resolution)) s << *why << "; ";
  if (blend_width > d_map)
    s << "blend_width = " << blend_width << " m exceeds d_map = " << d_map
      << " m: the blend of Eq. (3) runs inside the band, from d_map - blend_width to d_map; "
         "set blend_width <= d_map (e.g. one voxel) or raise d_map; ";
  if (inflation > d_map)
    s << "inflation = " << inflation << " m exceeds d_map = " << d_map
      << " m: collision checks read the inflation from the distance band; set inflation <= "
         "d_map or raise d_map; ";
  const std::string text = s.str();
  if (!text.empty()) throw ConfigError(text.substr(0, text.size() - 2));
}

ParamSchema heuristicMapSchema() { return table().schema(); }

HeuristicMapConfig heuristicMapConfig(const ParamSet& params) {
  HeuristicMapConfig c = table().read(params);
  c.validate();
  return c;
}

HeuristicMap::HeuristicMap(const ParamSet& params, const PluginContext&)
    : HeuristicMap(heuristicMapConfig(params)) {}

HeuristicMap::HeuristicMap(const HeuristicMapConfig& config)
    : OccupancyMap(config.occupancy, config.inflation),
      config_(config),
      pois_(config.poi_scan_max) {
  config_.validate();
}

void HeuristicMap::reset(const Box3& bounds_W) {
  resetOccupancy(bounds_W);
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  band_.reset(g, config_.d_map);
  pois_.reset(g.origin());
  // The corners of the cell around a query (nearestInBand): a grid one voxel thick along an
  // axis repeats its one layer. A window move keeps the dims, so these hold until the next reset.
  const Vec3i& n = g.dims();
  const int sx = n.x() > 1 ? 1 : 0, sy = n.y() > 1 ? 1 : 0, sz = n.z() > 1 ? 1 : 0;
  for (int k = 0; k < 8; ++k) {
    const int kx = (k & 1) * sx, ky = ((k >> 1) & 1) * sy, kz = (k >> 2) * sz;
    corner_offsets_[std::size_t(k)] = {kx, ky, kz};
    // As SSE lanes: corners 0-3 then 4-7, x, y, z each.
    const std::size_t h = std::size_t(k / 4), lane = std::size_t(k % 4);
    corner_lanes_[h * 12 + lane] = kx;
    corner_lanes_[h * 12 + 4 + lane] = ky;
    corner_lanes_[h * 12 + 8 + lane] = kz;
    corner_steps_[std::size_t(k)] =
        std::uint32_t(kx + ky * g.strideY() + std::ptrdiff_t(kz) * g.strideZ());
  }
  inv_resolution_ = 1.0 / g.resolution();
  for (int a = 0; a < 3; ++a) {
    dims_[std::size_t(a)] = double(n[a]);
    corner_max_[std::size_t(a)] = std::max(n[a] - 2, 0);
  }
  quad_loads_ = sx == 1;
}

void HeuristicMap::applyChanges(const map_common::OccupancyChanges& changes) {
  for (const std::uint32_t i : changes.freed) band_.removeObstacle(i);
  for (const std::uint32_t i : changes.occupied) band_.setObstacle(i);
  band_.update();
}

void HeuristicMap::shiftLayers(const map_common::VoxelGrid&, const Vec3i& shift) {
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  band_.shift(g, shift);
  // POIs are voxels of the window: those that left go, the others keep their voxel (its
  // index stays), and the scan's anchor follows the window.
  const PointList kept = pois_.points();
  pois_.reset(g.origin());
  std::size_t added = 0;
  for (const Vec3& p : kept) {
    const std::uint32_t i = g.indexOf(p);
    if (i != map_common::kNoVoxel && pois_.insert(i, p)) ++added;
  }
  if (added > 0) pois_.commit();
}

bool HeuristicMap::isInflatedOccupied(const Vec3& p_W) const {
  const std::uint32_t i = occupancyGrid().grid().indexOf(p_W);
  if (i == map_common::kNoVoxel) return false;
  return inflatedAt(i);
}

void HeuristicMap::inflatedOccupancyBlock(const Vec3& first_W, const Vec3i& size,
                                          std::uint8_t* out) const {
  occupancyGrid().grid().forEachBlockVoxel(first_W, resolution(), size, out,
                                           [this](std::uint32_t i) { return inflatedAt(i); });
}

bool HeuristicMap::queryCell(const Vec3& p_W, QueryCell* q) const {
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  const Vec3& o = g.origin();
  const double inv = inv_resolution_;
  q->ux = (p_W.x() - o.x()) * inv;
  q->uy = (p_W.y() - o.y()) * inv;
  q->uz = (p_W.z() - o.z()) * inv;
  if (!(q->ux >= 0.0 && q->uy >= 0.0 && q->uz >= 0.0 && q->ux < dims_[0] && q->uy < dims_[1] &&
        q->uz < dims_[2]))
    return false;
  // The voxels whose centres are the corners of the cell around p, clamped at the border.
  // u - 0.5 >= -0.5 here, so truncation is floor (and never below 0) wherever the clamp does
  // not decide.
  q->x0 = std::min(int(q->ux - 0.5), corner_max_[0]);
  q->y0 = std::min(int(q->uy - 0.5), corner_max_[1]);
  q->z0 = std::min(int(q->uz - 0.5), corner_max_[2]);
  q->base = g.index(q->x0, q->y0, q->z0);
  // The query relative to corner 0's centre, in [-0.5, 1.5) (the corners' selection).
  q->fx = float(q->ux - (q->x0 + 0.5));
  q->fy = float(q->uy - (q->y0 + 0.5));
  q->fz = float(q->uz - (q->z0 + 0.5));
  return true;
}

std::optional<HeuristicMap::BandHit> HeuristicMap::hitOf(const QueryCell& q, int winner,
                                                         DistanceBand::Cell c) const {
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  const auto& a = corner_offsets_[std::size_t(winner)];
  // Obstacle centre in voxel units: its coordinates + 0.5.
  const double cx = q.x0 + a[0] + c.dx + 0.5, cy = q.y0 + a[1] + c.dy + 0.5,
               cz = q.z0 + a[2] + c.dz + 0.5;
  const double dx = q.ux - cx, dy = q.uy - cy, dz = q.uz - cz;
  const double r = g.resolution();
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz) * r;
  // The tolerance keeps a voxel centre exactly d_map from an obstacle inside the band
  // whatever the rounding of its coordinates.
  if (!(d <= config_.d_map + kBandEdgeTolerance)) return std::nullopt;
  return BandHit{d, g.origin() + Vec3(cx, cy, cz) * r};
}

// Which corner's obstacle is nearest is chosen in float, relative to corner 0's centre (the
// obstacles' offsets are small integers), without a branch (whether a corner is in the band is
// data dependent and mispredicts). The winner's distance is then computed in double (hitOf);
// float can only pick another corner among obstacles whose distances agree to about 1e-5
// voxel (test: a brute force over the 8 corners in double, test_heuristic_map.cpp). Ties keep
// the first corner.
std::optional<HeuristicMap::BandHit> HeuristicMap::nearestInBandPlain(const Vec3& p_W) const {
  QueryCell q;
  if (!queryCell(p_W, &q)) return std::nullopt;
  // The 8 corners: base + a fixed step each (corner_steps_), taken modulo the voxel count for
  // a moved window (base < size, step < size).
  const std::uint32_t size = std::uint32_t(occupancyGrid().grid().size());
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float best = kInf;
  int winner = 0;
  DistanceBand::Cell c;
  for (int k = 0; k < 8; ++k) {
    const std::uint32_t s = q.base + corner_steps_[std::size_t(k)];
    const DistanceBand::Cell ck = band_.cell(s >= size ? s - size : s);
    const float ex = q.fx - float(corner_offsets_[std::size_t(k)][0] + ck.dx);
    const float ey = q.fy - float(corner_offsets_[std::size_t(k)][1] + ck.dy);
    const float ez = q.fz - float(corner_offsets_[std::size_t(k)][2] + ck.dz);
    const float sq = ck.known() ? ex * ex + ey * ey + ez * ez : kInf;
    const bool closer = sq < best;
    best = closer ? sq : best;
    winner = closer ? k : winner;
    c = closer ? ck : c;
  }
  if (best == kInf) return std::nullopt;
  return hitOf(q, winner, c);
}

template <bool kPlain>
std::optional<HeuristicMap::BandHit> HeuristicMap::nearestInBand(const Vec3& p_W) const {
#if defined(__SSE2__)
  QueryCell q;
  if (kPlain || !queryCell(p_W, &q)) return nearestInBandPlain(p_W);
  // Four 8-byte loads: corners k and k + 1 are neighbours along x, adjacent in storage unless
  // the grid is one voxel thick along x or the 8 corners cross the seam where a moved
  // window's indices wrap (then the plain loop, which gives the same bits:
  // HeuristicMap.BandQueryIsThePlainLoopBitForBit). The lanes are cells 0-3 and 4-7, the
  // order of corner_steps_, and the arithmetic is the plain loop's lane by lane.
  if (!quad_loads_ || q.base + corner_steps_[7] >= std::uint32_t(occupancyGrid().grid().size()))
    return nearestInBandPlain(p_W);
  static_assert(sizeof(DistanceBand::Cell) == 4);
  const DistanceBand::Cell* c0 = &band_.cell(q.base);
  const auto pair = [&](std::uint32_t step) {
    return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(c0 + step));
  };
  const __m128i v[2] = {_mm_unpacklo_epi64(pair(0), pair(corner_steps_[2])),
                        _mm_unpacklo_epi64(pair(corner_steps_[4]), pair(corner_steps_[6]))};
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const __m128 vf[3] = {_mm_set1_ps(q.fx), _mm_set1_ps(q.fy), _mm_set1_ps(q.fz)};
  const __m128 inf = _mm_set1_ps(kInf);
  const __m128i* lanes = reinterpret_cast<const __m128i*>(corner_lanes_.data());
  __m128 sq[2];
  for (int h = 0; h < 2; ++h) {
    // Bytes 0, 1, 2 of each cell: dx, dy, dz, sign-extended.
    const __m128i dx = _mm_srai_epi32(_mm_slli_epi32(v[h], 24), 24);
    const __m128i dy = _mm_srai_epi32(_mm_slli_epi32(v[h], 16), 24);
    const __m128i dz = _mm_srai_epi32(_mm_slli_epi32(v[h], 8), 24);
    const __m128i unknown = _mm_cmpeq_epi32(dx, _mm_set1_epi32(DistanceBand::Cell::kNone));
    const __m128 ex = _mm_sub_ps(vf[0], _mm_cvtepi32_ps(_mm_add_epi32(dx, _mm_load_si128(lanes + 3 * h))));
    const __m128 ey = _mm_sub_ps(vf[1], _mm_cvtepi32_ps(_mm_add_epi32(dy, _mm_load_si128(lanes + 3 * h + 1))));
    const __m128 ez = _mm_sub_ps(vf[2], _mm_cvtepi32_ps(_mm_add_epi32(dz, _mm_load_si128(lanes + 3 * h + 2))));
    const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(ex, ex), _mm_mul_ps(ey, ey)), _mm_mul_ps(ez, ez));
    const __m128 mask = _mm_castsi128_ps(unknown);
    sq[h] = _mm_or_ps(_mm_and_ps(mask, inf), _mm_andnot_ps(mask, d2));
  }
  __m128 m = _mm_min_ps(sq[0], sq[1]);
  m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
  m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
  if (_mm_cvtss_f32(m) == kInf) return std::nullopt;
  const int equal = _mm_movemask_ps(_mm_cmpeq_ps(sq[0], m)) |
                    (_mm_movemask_ps(_mm_cmpeq_ps(sq[1], m)) << 4);
  const int winner = __builtin_ctz(unsigned(equal));
  return hitOf(q, winner, c0[corner_steps_[std::size_t(winner)]]);
#else
  return nearestInBandPlain(p_W);
#endif
}

namespace {
// Inlined: called once per distance query (it was a call of its own, 5 % of BM_MapDistanceQuery).
[[gnu::always_inline]] inline Vec3 unitFrom(const Vec3& p, const Vec3& c, double d) {
  return d > 0.0 ? Vec3((p - c) / d) : Vec3::Zero();
}
}  // namespace

template <bool kPlain>
DistanceResult HeuristicMap::longTermDistanceImpl(const Vec3& p_W) const {
  DistanceResult r;
  const auto hit = nearestInBand<kPlain>(p_W);
  if (!hit) return r;
  r.distance = hit->distance;
  r.gradient = unitFrom(p_W, hit->obstacle, hit->distance);
  r.valid = true;
  r.source = DistanceSource::kLongTerm;
  return r;
}

DistanceResult HeuristicMap::longTermDistance(const Vec3& p_W) const {
  return longTermDistanceImpl<false>(p_W);
}

DistanceResult HeuristicMap::longTermDistanceByPlainLoop(const Vec3& p_W) const {
  return longTermDistanceImpl<true>(p_W);
}

DistanceResult HeuristicMap::shortTermDistance(const Vec3& p_W) const {
  DistanceResult r;
  PoiSet::Nearest n;
  if (occupancyGrid().grid().indexOf(p_W) == map_common::kNoVoxel || !pois_.nearest(p_W, &n))
    return r;
  r.distance = std::sqrt(n.sq_distance);
  r.gradient = unitFrom(p_W, n.point, r.distance);
  r.valid = true;
  r.source = DistanceSource::kShortTerm;
  return r;
}

DistanceResult HeuristicMap::distance(const Vec3& p_W) const {
  const DistanceResult lt = longTermDistanceImpl<false>(p_W);
  if (!lt.valid) return shortTermDistance(p_W);
  const double w = config_.blend_width;
  // Inside the band's core (d_map - d_L >= w) alpha is 1 without the division: a correctly
  // rounded quotient x / w is >= 1 exactly when x >= w (monotonic rounding, and below 1 the
  // doubles are close enough that x < w never rounds up to 1), so the answers are the same bits.
  if (w <= 0.0 || config_.d_map - lt.distance >= w || pois_.empty()) return lt;
  const double alpha = std::clamp((config_.d_map - lt.distance) / w, 0.0, 1.0);
  if (alpha >= 1.0) return lt;
  const DistanceResult st = shortTermDistance(p_W);
  if (alpha <= 0.0) return st;
  DistanceResult r;
  r.distance = alpha * lt.distance + (1.0 - alpha) * st.distance;
  // Product rule through alpha = (d_map - d_L) / w: grad alpha = -grad d_L / w.
  r.gradient = alpha * lt.gradient + (1.0 - alpha) * st.gradient -
               (lt.distance - st.distance) / w * lt.gradient;
  r.valid = true;
  r.source = DistanceSource::kBlended;
  return r;
}

std::optional<Vec3> HeuristicMap::closestObstacle(const Vec3& p_W) const {
  const auto hit = nearestInBand<false>(p_W);
  if (!hit) return std::nullopt;
  return hit->obstacle;
}

std::size_t HeuristicMap::addPois(const PointList& pois_W) {
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  std::size_t added = 0;
  for (const Vec3& p : pois_W) {
    const std::uint32_t i = g.indexOf(p);
    if (i != map_common::kNoVoxel && pois_.insert(i, g.centre(i))) ++added;
  }
  if (added > 0) pois_.commit();
  return added;
}

MapStats HeuristicMap::stats() const {
  MapStats s = occupancyStats();
  s.pois = pois_.size();
  s.memory_bytes += band_.memoryBytes() + pois_.memoryBytes();
  return s;
}

}  // namespace poiplan::heuristic_map
