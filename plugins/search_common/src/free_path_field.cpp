#include "poiplan/search_common/free_path_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <queue>

#include "poiplan/deadline.hpp"

namespace poiplan::search {
namespace {

constexpr std::uint16_t kUnread = 0x100;

int direction(int dx, int dy, int dz) { return (dx + 1) + 3 * (dy + 1) + 9 * (dz + 1); }

/// reach[k - 1][d][m]: the voxels of the cell B = A + d that are 26-adjacent to a voxel of the
/// mask m of A (bit x + k y + k^2 z of a cell's voxel (x, y, z)).
struct ReachTable {
  std::array<std::array<std::array<std::uint8_t, 256>, 27>, 2> reach{};
  ReachTable() {
    for (int k = 1; k <= 2; ++k)
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Vec3i d(dx, dy, dz);
            std::array<std::uint8_t, 8> single{};  // per voxel a of A
            for (int a = 0; a < k * k * k; ++a) {
              const Vec3i va(a % k, (a / k) % k, a / (k * k));
              for (int b = 0; b < k * k * k; ++b) {
                const Vec3i vb = Vec3i(b % k, (b / k) % k, b / (k * k)) + k * d;  // in A's frame
                if (((vb - va).array().abs() <= 1).all())
                  single[static_cast<std::size_t>(a)] |= static_cast<std::uint8_t>(1u << b);
              }
            }
            auto& row = reach[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(direction(dx, dy, dz))];
            for (int m = 0; m < 256; ++m) {
              std::uint8_t r = 0;
              for (int a = 0; a < k * k * k; ++a)
                if (m & (1 << a)) r |= single[static_cast<std::size_t>(a)];
              row[static_cast<std::size_t>(m)] = r;
            }
          }
  }
};

const ReachTable& reachTable() {
  static const ReachTable t;
  return t;
}

}  // namespace

Vec3i FreePathField::voxelOf(const Vec3& p) const {
  return ((p - map_origin_) / r_).array().floor().cast<int>();
}

double FreePathField::octile(const Vec3i& a, const Vec3i& b) const {
  std::array<int, 3> d{std::abs(a.x() - b.x()), std::abs(a.y() - b.y()), std::abs(a.z() - b.z())};
  std::sort(d.begin(), d.end());  // d[0] <= d[1] <= d[2]
  constexpr double kS2 = 1.4142135623730951, kS3 = 1.7320508075688772;
  return r_ * (kS3 * d[0] + kS2 * (d[1] - d[0]) + (d[2] - d[1]));
}

double FreePathField::octileToGoal(const Vec3& p) const { return octile(voxelOf(p), goal_voxel_); }

std::uint8_t FreePathField::readMask(const MapQueries& map, const Vec3i& cell) {
  // The cell's voxels inside the map, in one block.
  const Vec3i v0 = (first_ + cell) * k_;
  const Vec3i lo = v0.cwiseMax(Vec3i::Zero());
  const Vec3i hi = (v0 + Vec3i::Constant(k_)).cwiseMin(map_voxels_);
  if ((hi.array() <= lo.array()).any()) return 0;
  std::uint8_t free_of[8];
  const Vec3i size = hi - lo;
  map.inflatedOccupancyBlock(map_origin_ + (lo.cast<double>() + Vec3::Constant(0.5)) * r_, size,
                             free_of);
  stats_.voxel_queries += static_cast<std::size_t>(size.prod());
  std::uint8_t m = 0;
  std::size_t n = 0;
  for (int z = lo.z(); z < hi.z(); ++z)
    for (int y = lo.y(); y < hi.y(); ++y)
      for (int x = lo.x(); x < hi.x(); ++x, ++n)
        if (!free_of[n])
          m |= static_cast<std::uint8_t>(1u << ((x - v0.x()) + k_ * (y - v0.y()) +
                                                k_ * k_ * (z - v0.z())));
  return m;
}

void FreePathField::readAllMasks(const MapQueries& map) {
  // The region's voxels inside the map; a cell's voxels outside it stay out of its mask.
  Vec3i lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, first_[a] * k_);
    hi[a] = std::min(map_voxels_[a], (first_[a] + dims_[a]) * k_);
  }
  std::fill(mask_.begin(), mask_.end(), std::uint16_t(0));
  if ((hi.array() <= lo.array()).any()) return;
  const int nx = hi.x() - lo.x(), ny = hi.y() - lo.y();
  // Per x and per y of the block: the cell's offset in mask_ and the voxel's bit in the cell.
  using Size = std::size_t;
  std::vector<Size> cell_x(static_cast<Size>(nx)), cell_y(static_cast<Size>(ny));
  std::vector<int> bit_x(static_cast<Size>(nx)), bit_y(static_cast<Size>(ny));
  for (int x = 0; x < nx; ++x) {
    cell_x[static_cast<Size>(x)] = static_cast<Size>((lo.x() + x) / k_ - first_.x());
    bit_x[static_cast<Size>(x)] = (lo.x() + x) % k_;
  }
  for (int y = 0; y < ny; ++y) {
    cell_y[static_cast<Size>(y)] =
        static_cast<Size>((lo.y() + y) / k_ - first_.y()) * static_cast<Size>(dims_.x());
    bit_y[static_cast<Size>(y)] = k_ * ((lo.y() + y) % k_);
  }
  const Size layer = static_cast<Size>(dims_.x()) * static_cast<Size>(dims_.y());
  block_.resize(static_cast<Size>(nx) * static_cast<Size>(ny) * static_cast<Size>(k_));
  // One layer of cells (k voxel layers) per call.
  for (int cz = 0; cz < dims_.z(); ++cz) {
    const int z0 = std::max(lo.z(), (first_.z() + cz) * k_);
    const int z1 = std::min(hi.z(), (first_.z() + cz + 1) * k_);
    if (z1 <= z0) continue;
    map.inflatedOccupancyBlock(
        map_origin_ + (Vec3(lo.x(), lo.y(), z0) + Vec3::Constant(0.5)) * r_,
        Vec3i(nx, ny, z1 - z0), block_.data());
    stats_.voxel_queries += static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) *
                            static_cast<std::size_t>(z1 - z0);
    std::uint16_t* masks = mask_.data() + static_cast<std::size_t>(cz) * layer;
    const std::uint8_t* occupied = block_.data();
    for (int z = z0; z < z1; ++z) {
      const int bit_z = k_ * k_ * (z % k_);
      for (int y = 0; y < ny; ++y, occupied += nx) {
        std::uint16_t* row = masks + cell_y[static_cast<std::size_t>(y)];
        const int bit_yz = bit_y[static_cast<std::size_t>(y)] + bit_z;
        for (int x = 0; x < nx; ++x)
          if (!occupied[x])
            row[cell_x[static_cast<std::size_t>(x)]] |=
                static_cast<std::uint16_t>(1u << (bit_x[static_cast<std::size_t>(x)] + bit_yz));
      }
    }
  }
}

void FreePathField::build(const MapQueries& map, const Vec3& start, const Vec3& goal,
                          const FreePathFieldConfig& config) {
  const Stopwatch watch;
  stats_ = {};
  r_ = map.resolution();
  k_ = std::clamp(config.cell_voxels, 1, 2);
  const double h = k_ * r_;
  const Box3 bounds = map.bounds();
  map_origin_ = bounds.min();
  for (int a = 0; a < 3; ++a)
    map_voxels_[a] = std::max(1, static_cast<int>(std::ceil(bounds.sizes()[a] / r_ - 1e-9)));
  goal_voxel_ = voxelOf(goal);

  Vec3 lo = (start.cwiseMin(goal) - Vec3::Constant(config.margin)).cwiseMax(bounds.min());
  Vec3 hi = (start.cwiseMax(goal) + Vec3::Constant(config.margin)).cwiseMin(bounds.max());
  for (int a = 0; a < 3; ++a) {
    first_[a] = static_cast<int>(std::floor((lo[a] - map_origin_[a]) / h));
    const int last = std::max(first_[a], static_cast<int>(std::ceil((hi[a] - map_origin_[a]) / h)) - 1);
    dims_[a] = last - first_[a] + 1;
  }
  region_ = Box3(map_origin_ + first_.cast<double>() * h,
                 map_origin_ + (first_ + dims_).cast<double>() * h);
  open_faces_.clear();
  for (int a = 0; a < 3; ++a) {
    const int v_lo = first_[a] * k_, v_hi = (first_[a] + dims_[a]) * k_;
    if (v_lo > 0) open_faces_.emplace_back(a, v_lo - 0.5);  // in voxel-centre units
    if (v_hi < map_voxels_[a]) open_faces_.emplace_back(a, v_hi - 0.5);
  }

  const std::size_t n = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  stats_.cells = n;
  dist_.assign(n, std::numeric_limits<float>::infinity());
  mask_.assign(n, kUnread);
  parent_.assign(n, 13);
  goal_ = goal;

  const Vec3i gc = goal_voxel_.array() / k_ - first_.array();  // voxels >= 0 inside the map
  const bool goal_inside = (goal_voxel_.array() >= 0).all() && (gc.array() >= 0).all() &&
                           (gc.array() < dims_.array()).all();
  if (goal_inside) {
    const auto sx = static_cast<std::size_t>(dims_.x());
    const auto sxy = sx * static_cast<std::size_t>(dims_.y());
    const auto lin = [&](const Vec3i& c) {
      return static_cast<std::size_t>(c.z()) * sxy + static_cast<std::size_t>(c.y()) * sx +
             static_cast<std::size_t>(c.x());
    };
    const std::size_t g = lin(gc);
    mask_[g] = readMask(map, gc);
    const Vec3i gl = goal_voxel_ - (first_ + gc) * k_;
    const int goal_bit = gl.x() + k_ * gl.y() + k_ * k_ * gl.z();
    if (mask_[g] & (1u << goal_bit)) {
      // The Dijkstra floods the region (all of it but what walls enclose), so every cell is
      // read, in bulk: far fewer instructions a voxel than the goal cell's read alone.
      readAllMasks(map);
      const auto& reach = reachTable().reach[static_cast<std::size_t>(k_ - 1)];
      const float step[4] = {0.0f, static_cast<float>(h), static_cast<float>(h * std::sqrt(2.0)),
                             static_cast<float>(h * std::sqrt(3.0))};
      // Keys: the float's bits (order-preserving for non-negative floats) above the index.
      std::priority_queue<std::uint64_t, std::vector<std::uint64_t>, std::greater<>> open;
      auto key = [](float d, std::size_t i) {
        std::uint32_t bits;
        static_assert(sizeof(bits) == sizeof(d));
        std::memcpy(&bits, &d, sizeof(bits));
        return (static_cast<std::uint64_t>(bits) << 32) | static_cast<std::uint64_t>(i);
      };
      dist_[g] = 0.0f;
      open.push(key(0.0f, g));
      // Neighbour offsets and step costs, and which cells lie on the region's border (the
      // only ones whose neighbours need bounds checks).
      struct Neighbour {
        std::ptrdiff_t offset;
        float step;
        std::uint8_t dir;
        Vec3i d;
      };
      std::array<Neighbour, 26> nb{};
      {
        int q = 0;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int m = (dx != 0) + (dy != 0) + (dz != 0);
              if (m == 0) continue;
              nb[static_cast<std::size_t>(q++)] = {
                  dz * static_cast<std::ptrdiff_t>(sxy) + dy * static_cast<std::ptrdiff_t>(sx) + dx,
                  step[m], static_cast<std::uint8_t>(direction(dx, dy, dz)), Vec3i(dx, dy, dz)};
            }
      }
      while (!open.empty()) {
        const std::uint64_t top = open.top();
        open.pop();
        const std::size_t i = static_cast<std::size_t>(top & 0xffffffffu);
        const float d = dist_[i];
        if (key(d, i) != top) continue;  // stale
        ++stats_.reached;
        const Vec3i c(static_cast<int>(i % sx), static_cast<int>((i / sx) % static_cast<std::size_t>(dims_.y())),
                      static_cast<int>(i / sxy));
        const bool border = (c.array() == 0).any() || (c.array() == dims_.array() - 1).any();
        // Every free voxel of a cell is 26-adjacent to every other (k <= 2), so the whole mask
        // is reachable from whichever voxel the walk entered by (the goal's included).
        const std::uint8_t own = static_cast<std::uint8_t>(mask_[i]);
        for (const Neighbour& e : nb) {
          if (border) {
            const Vec3i cn = c + e.d;
            if ((cn.array() < 0).any() || (cn.array() >= dims_.array()).any()) continue;
          }
          const std::size_t j = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(i) + e.offset);
          const float nd = d + e.step;
          if (!(nd < dist_[j])) continue;
          if (mask_[j] == kUnread) {
            mask_[j] = readMask(map, c + e.d);
          }
          if ((reach[e.dir][own] & mask_[j]) == 0) continue;
          dist_[j] = nd;
          parent_[j] = static_cast<std::uint8_t>(26 - e.dir);  // direction(-d)
          open.push(key(nd, j));
        }
      }
    }
  }
  stats_.build_ms = watch.elapsedMs();
}

double FreePathField::cellDistance(const Vec3& p) const {
  if (dist_.empty()) return -1.0;
  const Vec3i c = voxelOf(p).array().unaryExpr([&](int v) {
    return v >= 0 ? v / k_ : -1;
  }).matrix() - first_;
  if ((c.array() < 0).any() || (c.array() >= dims_.array()).any()) return -1.0;
  return static_cast<double>(
      dist_[(static_cast<std::size_t>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x()]);
}

std::optional<Vec3> FreePathField::waypoint(const Vec3& p, double lookahead) const {
  if (dist_.empty()) return std::nullopt;
  const Vec3i v = voxelOf(p);
  if ((v.array() < 0).any()) return std::nullopt;
  Vec3i c = (v.array() / k_).matrix() - first_;
  if ((c.array() < 0).any() || (c.array() >= dims_.array()).any()) return std::nullopt;
  auto lin = [&](const Vec3i& x) {
    return (static_cast<std::size_t>(x.z()) * dims_.y() + x.y()) * dims_.x() + x.x();
  };
  const float d0 = dist_[lin(c)];
  if (!std::isfinite(d0)) return std::nullopt;
  const double h = k_ * r_;
  for (;;) {
    const std::size_t i = lin(c);
    if (parent_[i] == 13) return goal_;
    if (d0 - dist_[i] >= lookahead) break;
    const int d = parent_[i];
    c += Vec3i(d % 3 - 1, (d / 3) % 3 - 1, d / 9 - 1);
  }
  return map_origin_ + ((first_ + c).cast<double>() + Vec3::Constant(0.5)) * h;
}

double FreePathField::exitBound(const Vec3i& v) const {
  double best = kInfinity;
  for (const auto& [axis, plane] : open_faces_) {
    Vec3i mirror = goal_voxel_;
    // Reflect the goal voxel's centre (index + 1/2) in the face plane (index units, centres at i):
    // c' = 2 plane - c, plane = v_face - 0.5 in centre units.
    mirror[axis] = static_cast<int>(std::lround(2.0 * plane - goal_voxel_[axis]));
    best = std::min(best, octile(v, mirror));
  }
  return best;
}

double FreePathField::gridBound(const Vec3& p) const {
  const Vec3i v = voxelOf(p);
  const double o = octile(v, goal_voxel_);
  const double d = cellDistance(p);
  if (d < 0.0) return o;
  const double slack = k_ == 1 ? 0.0 : 2.0 * std::sqrt(3.0) * r_;
  const double walk = std::isfinite(d) ? d - slack : kInfinity;
  return std::max(o, std::min(walk, exitBound(v)));
}

}  // namespace poiplan::search
