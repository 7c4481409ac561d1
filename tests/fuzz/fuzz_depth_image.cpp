// Fuzz target: a depth image to a sensor frame (depthImageFrame, what the node and the Python
// binding feed the maps). The input gives the size (up to 48 x 48), the row stride (possibly
// below the width), the intrinsics, max_range and the pose as raw doubles (NaN, infinities,
// denormals included), then the depths as floats.
// Invariants: InputError is the only refusal; a frame made has only finite points, at most one
// per pixel, and the pose it was given.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fuzz_support.hpp"
#include "poiplan/depth_image.hpp"
#include "poiplan/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace poiplan;
  fuzz::Bytes in(data, size);
  const int width = in.byte() % 49, height = in.byte() % 49;
  const std::size_t stride = static_cast<std::size_t>(std::max(0, width + in.byte() % 5 - 2));
  PinholeCamera camera;
  camera.fx = in.take<double>();
  camera.fy = in.take<double>();
  camera.cx = in.take<double>();
  camera.cy = in.take<double>();
  const double max_range = in.take<double>();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int k = 0; k < 3; ++k) T.translation()[k] = in.take<double>();
  const Eigen::Quaterniond q(in.take<float>(), in.take<float>(), in.take<float>(),
                             in.take<float>());
  if (q.norm() > 0) T.linear() = q.normalized().toRotationMatrix();
  // Exactly as many floats as the image needs, so ASan sees a read past its last row.
  const std::size_t need = height > 0 && width > 0 ? (height - 1) * stride + width : 0;
  std::vector<float> depth(std::max<std::size_t>(need, 1));
  for (auto& d : depth) d = in.take<float>();
  SensorFrame frame;
  if (!fuzz::expectOnly<InputError>([&] {
        frame = depthImageFrame(T, depth.data(), width, height, stride, camera, max_range);
      }))
    return 0;
  FUZZ_CHECK(frame.points_W.size() <= static_cast<std::size_t>(width) * height,
             "more points than pixels");
  for (const auto& p : frame.points_W) FUZZ_CHECK(p.allFinite(), "a non-finite point in the frame");
  FUZZ_CHECK(frame.T_W_S.matrix() == T.matrix() || !T.matrix().allFinite(), "the pose changed");
  return 0;
}
