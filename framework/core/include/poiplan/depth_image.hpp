// A depth image as a sensor frame: pinhole back-projection of every pixel with a depth, for
// Map::insertFrame (a robot's camera, ROS's sensor_msgs/Image with its CameraInfo, NumPy).
//
// Frames. The image's pixel (u, v) (column, row; the principal point is (cx, cy)) looks along
// the optical axis, which is x of the sensor frame S of map.hpp (x forward, y left, z up):
// u grows to the right (-y_S), v grows downwards (-z_S). A depth is z-depth along the optical
// axis (what RealSense and ROS publish), in metres; the end point of pixel (u, v) is
//   p_S = d * (1, -(u - cx) / fx, -(v - cy) / fy),   p_W = T_W_S * p_S.
// A pixel whose depth is 0, negative or not finite measured nothing and gives no point, nor does
// one whose back-projection overflows (a focal length near 0, a depth near FLT_MAX). A point
// farther than max_range from the sensor is a miss at max_range for the maps (map.hpp).
#pragma once

#include <cstddef>

#include "poiplan/map.hpp"

namespace poiplan {

/// Pinhole intrinsics [px] (sensor_msgs/CameraInfo's K: fx, fy, cx, cy).
struct PinholeCamera {
  double fx = 0.0, fy = 0.0;
  double cx = 0.0, cy = 0.0;
};

/// Back-projects a row-major `height` x `width` image of z-depths [m] (see the file comment).
/// `row_stride` is the distance between rows in elements (width for a packed image).
/// @throw InputError naming the bad value: a non-positive size or focal length, a non-finite
/// principal point, a pose with a NaN or infinite entry, a max_range that is not positive, a
/// stride below the width.
SensorFrame depthImageFrame(const Eigen::Isometry3d& T_W_S, const float* depth_m, int width,
                            int height, std::size_t row_stride, const PinholeCamera& camera,
                            double max_range);

}  // namespace poiplan
