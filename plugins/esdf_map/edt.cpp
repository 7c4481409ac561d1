#include "edt.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace poiplan::esdf_map {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kInfD = std::numeric_limits<double>::infinity();
}  // namespace

void EdtScratch::reserve(int n) {
  const std::size_t m = std::size_t(n);
  if (v.size() < m) v.resize(m);
  if (z.size() < m + 1) z.resize(m + 1);
  if (f.size() < m) f.resize(m);
  if (d.size() < m) d.resize(m);
}

void distanceTransform1d(const float* f, float* d, int n, EdtScratch& s) {
  int* v = s.v.data();
  double* z = s.z.data();
  int k = -1;  // index of the rightmost parabola of the envelope
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    // Double precision: q^2 + f loses integer exactness in float beyond a few thousand voxels.
    const double fq = double(f[q]) + double(q) * q;
    double x = -kInfD;
    while (k >= 0) {
      // Where the parabola of q meets the envelope's last one.
      const int p = v[k];
      x = (fq - (double(f[p]) + double(p) * p)) / (2.0 * (q - p));
      if (x > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -kInfD : x;
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) d[q] = kInf;
    return;
  }
  z[k + 1] = kInfD;
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const float dq = float(q - v[j]);
    d[q] = dq * dq + f[v[j]];
  }
}

void squaredDistanceTransform3d(std::vector<float>& grid, const Vec3i& size, EdtScratch& s) {
  const int nx = size.x(), ny = size.y(), nz = size.z();
  s.reserve(std::max({nx, ny, nz}));
  // Along x the lines are contiguous; along y and z they are gathered into s.f.
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      float* line = grid.data() + (std::size_t(z) * ny + y) * nx;
      std::copy(line, line + nx, s.f.begin());
      distanceTransform1d(s.f.data(), line, nx, s);
    }
  }
  const std::size_t sy = std::size_t(nx), sz = std::size_t(nx) * ny;
  for (int z = 0; z < nz; ++z) {
    for (int x = 0; x < nx; ++x) {
      float* base = grid.data() + z * sz + x;
      for (int y = 0; y < ny; ++y) s.f[std::size_t(y)] = base[y * sy];
      distanceTransform1d(s.f.data(), s.d.data(), ny, s);
      for (int y = 0; y < ny; ++y) base[y * sy] = s.d[std::size_t(y)];
    }
  }
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      float* base = grid.data() + y * sy + x;
      for (int z = 0; z < nz; ++z) s.f[std::size_t(z)] = base[z * sz];
      distanceTransform1d(s.f.data(), s.d.data(), nz, s);
      for (int z = 0; z < nz; ++z) base[z * sz] = s.d[std::size_t(z)];
    }
  }
}

}  // namespace poiplan::esdf_map
