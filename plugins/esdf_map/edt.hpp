// Exact squared Euclidean distance transform in linear time: Felzenszwalb and
// Huttenlocher, "Distance transforms of sampled functions" (Theory of Computing
// 2012). The 3-D transform is three 1-D passes (x, then y, then z), each the
// lower envelope of the parabolas (q - p)^2 + f(p).
#pragma once

#include <cstddef>
#include <vector>

#include "poiplan/types.hpp"

namespace poiplan::esdf_map {

/// Scratch buffers of the 1-D transform, reused across lines.
struct EdtScratch {
  std::vector<int> v;       ///< positions of the parabolas of the lower envelope
  std::vector<double> z;    ///< boundaries between them
  std::vector<float> f, d;  ///< one line in, one line out
  void reserve(int n);
};

/// d[q] = min_p (q - p)^2 + f[p] over p in [0, n); f may be +inf (no parabola).
/// Every d is +inf when every f is. `s` must be reserved for n.
void distanceTransform1d(const float* f, float* d, int n, EdtScratch& s);

/// In place over a box of `size` voxels stored x fastest: on entry 0 at obstacles and
/// +inf elsewhere, on return the squared distance [voxels^2] to the nearest obstacle.
void squaredDistanceTransform3d(std::vector<float>& grid, const Vec3i& size, EdtScratch& s);

}  // namespace poiplan::esdf_map
