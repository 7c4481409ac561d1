#include "poiplan/search_common/coarse_distance_field.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

#include "poiplan/deadline.hpp"

namespace poiplan::search {

void CoarseDistanceField::build(const MapQueries& map, const Vec3& start, const Vec3& goal,
                                const CoarseFieldConfig& config) {
  const Stopwatch watch;
  stats_ = {};
  goal_ = goal;
  const double r = map.resolution();
  const int k = std::max(1, config.cell_voxels);
  h_ = k * r;
  const Box3 bounds = map.bounds();
  const Vec3 o = bounds.min();
  // The start/goal box grown by the margin, clipped to the map, snapped outward to cells
  // aligned with the map's voxels (cell i holds voxels k i .. k i + k - 1).
  Vec3 lo = start.cwiseMin(goal) - Vec3::Constant(config.margin);
  Vec3 hi = start.cwiseMax(goal) + Vec3::Constant(config.margin);
  lo = lo.cwiseMax(o);
  hi = hi.cwiseMin(bounds.max());
  Vec3i first, count;
  for (int a = 0; a < 3; ++a) {
    first[a] = static_cast<int>(std::floor((lo[a] - o[a]) / h_));
    const int last = std::max(first[a], static_cast<int>(std::ceil((hi[a] - o[a]) / h_)) - 1);
    count[a] = last - first[a] + 1;
  }
  origin_ = o + first.cast<double>() * h_;
  dims_ = count;
  region_ = Box3(origin_, origin_ + dims_.cast<double>() * h_);
  open_faces_.clear();
  constexpr double kTol = 1e-9;
  for (int a = 0; a < 3; ++a) {
    if (region_.min()[a] > bounds.min()[a] + kTol) open_faces_.emplace_back(a, region_.min()[a]);
    if (region_.max()[a] < bounds.max()[a] - kTol) open_faces_.emplace_back(a, region_.max()[a]);
  }

  const std::size_t n = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  stats_.cells = n;
  dist_.assign(n, std::numeric_limits<float>::infinity());
  blocked_.assign(n, 0);

  // Blocked: every voxel of the cell is inflated-occupied or out of bounds.
  Vec3i map_voxels;
  for (int a = 0; a < 3; ++a)
    map_voxels[a] = std::max(1, static_cast<int>(std::ceil((bounds.max()[a] - o[a]) / r - 1e-9)));
  auto voxelFree = [&](const Vec3i& v) {
    ++stats_.voxel_queries;
    if ((v.array() < 0).any() || (v.array() >= map_voxels.array()).any()) return false;
    return !map.isInflatedOccupied(o + (v.cast<double>() + Vec3::Constant(0.5)) * r);
  };
  for (int z = 0; z < dims_.z(); ++z)
    for (int y = 0; y < dims_.y(); ++y)
      for (int x = 0; x < dims_.x(); ++x) {
        const Vec3i v0 = (first + Vec3i(x, y, z)) * k;  // the cell's first voxel
        // The centre voxel first: in open space one query decides.
        bool free = voxelFree(v0 + Vec3i::Constant(k / 2));
        for (int dz = 0; dz < k && !free; ++dz)
          for (int dy = 0; dy < k && !free; ++dy)
            for (int dx = 0; dx < k && !free; ++dx) free = voxelFree(v0 + Vec3i(dx, dy, dz));
        if (!free) {
          blocked_[linear(Vec3i(x, y, z))] = 1;
          ++stats_.blocked;
        }
      }

  // Dijkstra from the goal's cell.
  Vec3i gc;
  if (cellOf(goal, &gc) && !blocked_[linear(gc)]) {
    using Entry = std::pair<float, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    dist_[linear(gc)] = 0.0f;
    open.emplace(0.0f, static_cast<std::uint32_t>(linear(gc)));
    const auto sx = static_cast<std::size_t>(dims_.x());
    const auto sxy = sx * static_cast<std::size_t>(dims_.y());
    const float step[4] = {0.0f, static_cast<float>(h_), static_cast<float>(h_ * std::sqrt(2.0)),
                           static_cast<float>(h_ * std::sqrt(3.0))};
    while (!open.empty()) {
      const auto [d, i] = open.top();
      open.pop();
      if (d > dist_[i]) continue;
      ++stats_.reached;
      const int cx = static_cast<int>(i % sx), cy = static_cast<int>((i / sx) % dims_.y()),
                cz = static_cast<int>(i / sxy);
      for (int dz = -1; dz <= 1; ++dz) {
        const int nz = cz + dz;
        if (nz < 0 || nz >= dims_.z()) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          const int ny = cy + dy;
          if (ny < 0 || ny >= dims_.y()) continue;
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = cx + dx;
            if (nx < 0 || nx >= dims_.x()) continue;
            const int m = (dx != 0) + (dy != 0) + (dz != 0);
            if (m == 0) continue;
            const std::size_t j = static_cast<std::size_t>(nz) * sxy + static_cast<std::size_t>(ny) * sx +
                                  static_cast<std::size_t>(nx);
            if (blocked_[j]) continue;
            const float nd = d + step[m];
            if (nd < dist_[j]) {
              dist_[j] = nd;
              open.emplace(nd, static_cast<std::uint32_t>(j));
            }
          }
        }
      }
    }
  }
  stats_.build_ms = watch.elapsedMs();
}

bool CoarseDistanceField::cellOf(const Vec3& p, Vec3i* c) const {
  if (dist_.empty()) return false;
  for (int a = 0; a < 3; ++a) {
    const double u = std::floor((p[a] - origin_[a]) / h_);
    if (!(u >= 0.0 && u < dims_[a])) return false;
    (*c)[a] = static_cast<int>(u);
  }
  return true;
}

bool CoarseDistanceField::blockedCell(const Vec3& p) const {
  Vec3i c;
  return cellOf(p, &c) && blocked_[linear(c)] != 0;
}

double CoarseDistanceField::cellDistance(const Vec3& p) const {
  Vec3i c;
  if (!cellOf(p, &c)) return -1.0;
  return static_cast<double>(dist_[linear(c)]);
}

double CoarseDistanceField::exitBound(const Vec3& p) const {
  double best = kInfinity;
  for (const auto& [axis, plane] : open_faces_) {
    Vec3 mirror = goal_;
    mirror[axis] = 2.0 * plane - goal_[axis];
    best = std::min(best, (p - mirror).norm());
  }
  return best;
}

double CoarseDistanceField::fieldBound(const Vec3& p) const {
  const double d = cellDistance(p);
  if (d < 0.0) return -1.0;
  const double walk = std::isfinite(d) ? d / kWalkRatio - std::sqrt(3.0) * h_ : kInfinity;
  return std::min(walk, exitBound(p));
}

double CoarseDistanceField::lowerBound(const Vec3& p) const {
  const double euclid = (p - goal_).norm();
  const double f = fieldBound(p);
  return f < 0.0 ? euclid : std::max(euclid, f);
}

}  // namespace poiplan::search
