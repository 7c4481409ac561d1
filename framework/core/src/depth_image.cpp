#include "poiplan/depth_image.hpp"

#include <cmath>
#include <sstream>

#include "poiplan/error.hpp"

namespace poiplan {

SensorFrame depthImageFrame(const Eigen::Isometry3d& T_W_S, const float* depth_m, int width,
                            int height, std::size_t row_stride, const PinholeCamera& camera,
                            double max_range) {
  const auto fail = [](const std::string& what) {
    throw InputError("depth image: " + what);
  };
  std::ostringstream os;
  if (width <= 0 || height <= 0) {
    os << "size " << width << " x " << height << " px: give an image of at least 1 x 1 pixel";
    fail(os.str());
  }
  if (row_stride < static_cast<std::size_t>(width)) {
    os << "row stride " << row_stride << " is less than the width " << width
       << "; pass a C-contiguous image or its real row stride";
    fail(os.str());
  }
  if (!(camera.fx > 0.0) || !(camera.fy > 0.0) || !std::isfinite(camera.fx) ||
      !std::isfinite(camera.fy)) {
    os << "focal lengths fx = " << camera.fx << ", fy = " << camera.fy
       << " px: both must be positive and finite (CameraInfo K[0] and K[4])";
    fail(os.str());
  }
  if (!std::isfinite(camera.cx) || !std::isfinite(camera.cy)) fail("the principal point (cx, cy) must be finite");
  if (!T_W_S.matrix().allFinite()) fail("the sensor pose T_W_S has a NaN or infinite entry");
  if (!(max_range > 0.0)) {
    os << "max_range = " << max_range << " m: give the sensor's range, a positive number";
    fail(os.str());
  }
  SensorFrame frame;
  frame.T_W_S = T_W_S;
  frame.max_range = max_range;
  frame.points_W.reserve(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  const double inv_fx = 1.0 / camera.fx, inv_fy = 1.0 / camera.fy;
  for (int v = 0; v < height; ++v) {
    const float* row = depth_m + static_cast<std::size_t>(v) * row_stride;
    const double z_rel = -(v - camera.cy) * inv_fy;
    for (int u = 0; u < width; ++u) {
      const double d = row[u];
      if (!(d > 0.0) || !std::isfinite(d)) continue;  // no measurement
      const Vec3 p_S(d, -(u - camera.cx) * inv_fx * d, z_rel * d);
      const Vec3 p_W = T_W_S * p_S;
      // A tiny focal length or a huge depth overflows: no usable measurement either.
      if (p_W.allFinite()) frame.points_W.push_back(p_W);
    }
  }
  return frame;
}

}  // namespace poiplan
