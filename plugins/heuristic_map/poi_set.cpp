#include "poi_set.hpp"

#include <cstring>
#include <limits>

namespace poiplan::heuristic_map {

namespace {
constexpr std::size_t kLanes = 8;
constexpr float kPad = std::numeric_limits<float>::infinity();

// GCC vector extensions: one source, lowered to two SSE registers by default and
// to one AVX2 register where the CPU has it (a clone chosen at load time).
typedef float Floats __attribute__((vector_size(kLanes * sizeof(float))));
typedef std::int32_t Ints __attribute__((vector_size(kLanes * sizeof(std::int32_t))));
}  // namespace

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(__SANITIZE_ADDRESS__)
#define POIPLAN_SCAN_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define POIPLAN_SCAN_CLONES
#endif

POIPLAN_SCAN_CLONES
std::uint32_t nearestByScan(const float* x, const float* y, const float* z, std::size_t n, float px,
                            float py, float pz) {
  // Two independent minima (even and odd blocks of 8) halve the loop-carried chain.
  Floats best[2] = {{kPad, kPad, kPad, kPad, kPad, kPad, kPad, kPad},
                    {kPad, kPad, kPad, kPad, kPad, kPad, kPad, kPad}};
  Ints best_i[2] = {{0, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0, 0, 0}};
  Ints idx[2] = {{0, 1, 2, 3, 4, 5, 6, 7}, {8, 9, 10, 11, 12, 13, 14, 15}};
  const auto block = [&](std::size_t i, int a) {
    Floats vx, vy, vz;  // unaligned loads
    std::memcpy(&vx, x + i, sizeof(vx));
    std::memcpy(&vy, y + i, sizeof(vy));
    std::memcpy(&vz, z + i, sizeof(vz));
    const Floats dx = vx - px, dy = vy - py, dz = vz - pz;
    const Floats d = dx * dx + dy * dy + dz * dz;
    const Ints closer = d < best[a];
    best[a] = closer ? d : best[a];
    best_i[a] = closer ? idx[a] : best_i[a];
    idx[a] += std::int32_t(2 * kLanes);
  };
  std::size_t i = 0;
  for (; i + 2 * kLanes <= n; i += 2 * kLanes) {
    block(i, 0);
    block(i + kLanes, 1);
  }
  if (i < n) block(i, 0);
  float b = best[0][0];
  std::int32_t bi = best_i[0][0];
  for (int a = 0; a < 2; ++a)
    for (std::size_t k = 0; k < kLanes; ++k) {
      if (best[a][k] < b || (best[a][k] == b && best_i[a][k] < bi)) {
        b = best[a][k];
        bi = best_i[a][k];
      }
    }
  return std::uint32_t(bi);
}

PoiSet::PoiSet(std::size_t scan_max, const Vec3& anchor_W)
    : scan_max_(scan_max), anchor_(anchor_W) {}

bool PoiSet::insert(std::uint32_t voxel, const Vec3& centre_W) {
  if (!voxels_.insert(voxel).second) return false;
  points_.push_back(centre_W);
  return true;
}

void PoiSet::commit() {
  if (committed_ == points_.size()) return;
  committed_ = points_.size();
  if (method() == Method::kKdTree) {
    tree_.build(points_);
    x_.clear();
    y_.clear();
    z_.clear();
    return;
  }
  tree_.clear();
  const std::size_t padded = (points_.size() + kLanes - 1) / kLanes * kLanes;
  x_.assign(padded, kPad);
  y_.assign(padded, kPad);
  z_.assign(padded, kPad);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Vec3 q = points_[i] - anchor_;
    x_[i] = float(q.x());
    y_[i] = float(q.y());
    z_[i] = float(q.z());
  }
}

void PoiSet::clear() {
  points_.clear();
  voxels_.clear();
  x_.clear();
  y_.clear();
  z_.clear();
  tree_.clear();
  committed_ = 0;
}

bool PoiSet::nearest(const Vec3& p_W, Nearest* out) const {
  if (committed_ == 0) return false;
  std::uint32_t i = 0;
  if (!x_.empty()) {
    const Vec3 q = p_W - anchor_;
    i = nearestByScan(x_.data(), y_.data(), z_.data(), x_.size(), float(q.x()), float(q.y()),
                      float(q.z()));
  } else {
    double sq = 0.0;
    if (!tree_.nearest(p_W, &i, &sq)) return false;
  }
  out->point = points_[i];
  out->sq_distance = (p_W - out->point).squaredNorm();
  return true;
}

std::size_t PoiSet::memoryBytes() const {
  return points_.capacity() * sizeof(Vec3) + voxels_.size() * 2 * sizeof(void*) +
         (x_.capacity() + y_.capacity() + z_.capacity()) * sizeof(float) + tree_.memoryBytes();
}

}  // namespace poiplan::heuristic_map
