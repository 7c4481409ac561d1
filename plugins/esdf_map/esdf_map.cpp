#include "esdf_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "poiplan/error.hpp"
#include "storage.hpp"

namespace poiplan::esdf_map {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
}

namespace {
/// esdf_map: each parameter stated once (param_table.hpp).
const ParamTable<EsdfMapConfig>& table() {
  static const ParamTable<EsdfMapConfig> built = [] {
    ParamTable<EsdfMapConfig> t;
    map_common::includeOccupancy(t).number(
        "d_map", &EsdfMapConfig::d_map, std::nullopt, 50.0, "m",
        "truncation of the distance field; <= 0 computes it untruncated over the whole map");
    return t;
  }();
  return built;
}
}  // namespace

void EsdfMapConfig::validate() const {
  table().check(*this, "map 'esdf_map'");
  occupancy.validate();
  if (truncated() && inflation >= d_map)
    throw ConfigError(
        "inflation = " + formatValue(ParamValue(inflation)) + " m is not below d_map = " +
        formatValue(ParamValue(d_map)) +
        " m: collision checks read the inflation from the truncated field, which cannot tell "
        "d_map from farther; set inflation < d_map, raise d_map, or set d_map <= 0 for an "
        "untruncated field");
}

ParamSchema esdfMapSchema() { return table().schema(); }

EsdfMapConfig esdfMapConfig(const ParamSet& params) {
  EsdfMapConfig c = table().read(params);
  c.validate();
  return c;
}

EsdfMap::EsdfMap(const ParamSet& params, const PluginContext&) : EsdfMap(esdfMapConfig(params)) {}

EsdfMap::EsdfMap(const EsdfMapConfig& config)
    : OccupancyMap(config.occupancy, config.inflation), config_(config) {
  config_.validate();
}

double EsdfMap::bandWidth() const {
  return config_.truncated() ? config_.d_map : std::numeric_limits<double>::infinity();
}

void EsdfMap::reset(const Box3& bounds_W) {
  resetOccupancy(bounds_W);
  map_common::releaseStorage(distance_);
  distance_.assign(occupancyGrid().grid().size(),
                   config_.truncated() ? float(config_.d_map) : kInf);
  map_common::releaseStorage(box_);
  last_recomputed_ = 0;
}

void EsdfMap::applyChanges(const map_common::OccupancyChanges& changes) {
  last_recomputed_ = 0;
  if (changes.empty()) return;
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  const Vec3i last = g.dims() - Vec3i::Ones();
  if (!config_.truncated()) {
    recompute(Vec3i::Zero(), last, Vec3i::Zero(), last);
  } else {
    Vec3i lo = last, hi = Vec3i::Zero();
    for (const auto* list : {&changes.occupied, &changes.freed}) {
      for (const std::uint32_t i : *list) {
        const Vec3i c = g.coord(i);
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
      }
    }
    // One extra voxel so that rounding of d_map never cuts off a voxel at the edge.
    const int r = int(std::ceil(config_.d_map / g.resolution())) + 1;
    const auto grow = [&](const Vec3i& c, int by) {
      return Vec3i((c.array() + by).min(last.array()).max(0));
    };
    recompute(grow(lo, -r), grow(hi, r), grow(lo, -2 * r), grow(hi, 2 * r));
  }
}

void EsdfMap::recompute(const Vec3i& lo, const Vec3i& hi, const Vec3i& in_lo, const Vec3i& in_hi) {
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  const Vec3i size = in_hi - in_lo + Vec3i::Ones();
  box_.resize(std::size_t(size.x()) * size.y() * size.z());
  std::size_t k = 0;
  for (int z = in_lo.z(); z <= in_hi.z(); ++z)
    for (int y = in_lo.y(); y <= in_hi.y(); ++y) {
      std::uint32_t i = g.index(in_lo.x(), y, z);
      for (int x = in_lo.x(); x <= in_hi.x(); ++x, i = g.next(i))
        box_[k++] = occupancyGrid().isOccupied(i) ? 0.0f : kInf;
    }
  squaredDistanceTransform3d(box_, size, scratch_);
  const float r = float(g.resolution());
  const float cap = config_.truncated() ? float(config_.d_map) : kInf;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y) {
      std::uint32_t i = g.index(lo.x(), y, z);
      const float* src =
          box_.data() + ((std::size_t(z - in_lo.z()) * size.y() + (y - in_lo.y())) * size.x() +
                         (lo.x() - in_lo.x()));
      for (int x = lo.x(); x <= hi.x(); ++x, i = g.next(i), ++src)
        distance_[i] = std::min(std::sqrt(*src) * r, cap);
    }
  last_recomputed_ = box_.size();
}

void EsdfMap::shiftLayers(const map_common::VoxelGrid& before, const Vec3i& shift) {
  const float cap = config_.truncated() ? float(config_.d_map) : kInf;
  before.forEachRowOutside(-shift, [&](int y, int z, int x0, int x1) {
    before.forEachSpanInRow(y, z, x0, x1, [&](std::size_t first, std::size_t count) {
      std::fill(distance_.begin() + std::ptrdiff_t(first),
                distance_.begin() + std::ptrdiff_t(first + count), cap);
    });
  });
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  const Vec3i last = g.dims() - Vec3i::Ones();
  if (!config_.truncated()) {
    recompute(Vec3i::Zero(), last, Vec3i::Zero(), last);
    return;
  }
  // Only voxels within d_map of a face that moved can have changed: inside the face the
  // window left (their obstacle may have gone) and the entering ones inside the face it
  // entered by (they see the obstacles that stayed). One pair of layers per axis.
  const int r = int(std::ceil(config_.d_map / g.resolution())) + 1;
  const auto layer = [&](Vec3i lo, Vec3i hi) {
    recompute(lo, hi, Vec3i((lo.array() - r).max(0)), Vec3i((hi.array() + r).min(last.array())));
  };
  for (int a = 0; a < 3; ++a) {
    const int s = shift[a], n = last[a] + 1;
    if (s == 0 || std::abs(s) >= n) continue;  // a jump beyond the window keeps nothing
    Vec3i lo = Vec3i::Zero(), hi = last;
    if (s > 0) {
      hi[a] = std::min(r - 1, n - 1);
      layer(lo, hi);
      lo[a] = n - s;
      hi[a] = std::min(n - s + r - 1, n - 1);
    } else {
      lo[a] = std::max(n - r, 0);
      layer(lo, hi);
      lo[a] = std::max(-s - r, 0);
      hi[a] = -s - 1;
    }
    layer(lo, hi);
  }
}

bool EsdfMap::isInflatedOccupied(const Vec3& p_W) const {
  const std::uint32_t i = occupancyGrid().grid().indexOf(p_W);
  if (i == map_common::kNoVoxel) return false;
  return inflatedAt(i);
}

void EsdfMap::inflatedOccupancyBlock(const Vec3& first_W, const Vec3i& size,
                                     std::uint8_t* out) const {
  occupancyGrid().grid().forEachBlockVoxel(first_W, resolution(), size, out,
                                           [this](std::uint32_t i) { return inflatedAt(i); });
}

DistanceResult EsdfMap::distance(const Vec3& p_W) const {
  DistanceResult r;
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  if (g.indexOf(p_W) == map_common::kNoVoxel) return r;
  const Vec3 u = g.toVoxelUnits(p_W) - Vec3::Constant(0.5);
  int lo[3], step[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::clamp(int(std::floor(u[a])), 0, std::max(g.dims()[a] - 2, 0));
    step[a] = g.dims()[a] > 1 ? 1 : 0;
    // Within half a voxel of the border the nearest cell is used unextended.
    t[a] = std::clamp(u[a] - lo[a], 0.0, 1.0);
  }
  double c[2][2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        c[dx][dy][dz] =
            distance_[g.index(lo[0] + dx * step[0], lo[1] + dy * step[1], lo[2] + dz * step[2])];
        if (!std::isfinite(c[dx][dy][dz])) return r;
      }
  const double tx = t[0], ty = t[1], tz = t[2];
  // Interpolate along x, then y, then z, keeping the partial derivatives.
  double cx[2][2], gx[2][2];
  for (int dy = 0; dy < 2; ++dy)
    for (int dz = 0; dz < 2; ++dz) {
      cx[dy][dz] = (1 - tx) * c[0][dy][dz] + tx * c[1][dy][dz];
      gx[dy][dz] = c[1][dy][dz] - c[0][dy][dz];
    }
  double cy[2], gxy[2], gy[2];
  for (int dz = 0; dz < 2; ++dz) {
    cy[dz] = (1 - ty) * cx[0][dz] + ty * cx[1][dz];
    gxy[dz] = (1 - ty) * gx[0][dz] + ty * gx[1][dz];
    gy[dz] = cx[1][dz] - cx[0][dz];
  }
  const double inv_r = 1.0 / g.resolution();
  r.distance = (1 - tz) * cy[0] + tz * cy[1];
  r.gradient =
      Vec3((1 - tz) * gxy[0] + tz * gxy[1], (1 - tz) * gy[0] + tz * gy[1], cy[1] - cy[0]) * inv_r;
  r.valid = true;
  r.source = DistanceSource::kField;
  return r;
}

std::optional<Vec3> EsdfMap::closestObstacle(const Vec3& p_W) const {
  const map_common::VoxelGrid& g = occupancyGrid().grid();
  const std::uint32_t i = g.indexOf(p_W);
  if (i == map_common::kNoVoxel) return std::nullopt;
  const double d = distance_[i] / g.resolution();
  if (config_.truncated() ? !(distance_[i] < config_.d_map) : !(d <= kMaxClosestSearch))
    return std::nullopt;
  // The nearest obstacle to p is within d + |p - centre| <= d + sqrt(3)/2 of p, so within
  // d + sqrt(3) voxels of the voxel centre.
  const int k = int(std::ceil(d + 1.74));
  const Vec3i c = g.coord(i);
  const Vec3i lo = (c.array() - k).max(0), hi = (c.array() + k).min(g.dims().array() - 1);
  const Vec3 u = g.toVoxelUnits(p_W);
  double best = std::numeric_limits<double>::infinity();
  Vec3i best_c = c;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y) {
      std::uint32_t j = g.index(lo.x(), y, z);
      for (int x = lo.x(); x <= hi.x(); ++x, j = g.next(j)) {
        if (!occupancyGrid().isOccupied(j)) continue;
        const double sq = (u - Vec3(x + 0.5, y + 0.5, z + 0.5)).squaredNorm();
        if (sq < best) {
          best = sq;
          best_c = Vec3i(x, y, z);
        }
      }
    }
  if (!std::isfinite(best)) return std::nullopt;
  return g.centre(best_c);
}

MapStats EsdfMap::stats() const {
  MapStats s = occupancyStats();
  s.memory_bytes += (distance_.capacity() + box_.capacity()) * sizeof(float);
  return s;
}

}  // namespace poiplan::esdf_map
