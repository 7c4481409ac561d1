// ROS messages to poiplan's types, for poiplan_node and its fuzz target (tests/fuzz/
// fuzz_ros_msgs.cpp): every field a publisher can get wrong is checked before a byte is read.
//
// Each conversion returns nothing when the message is usable, else a Refusal naming the
// message's field and what is wrong with it; the node drops the message, counts it and warns
// (throttled) with the topic. Needs the message headers only (no running ROS, no ROS library).
// Thread safety: free functions without shared state.
#pragma once

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "poiplan/depth_image.hpp"
#include "poiplan/types.hpp"

namespace poiplan::ros_convert {

/// Why a message was not used: the field ("step", "fields[x].datatype") and the problem.
struct Refusal {
  std::string field;
  std::string problem;
  std::string text() const { return field + ": " + problem; }
};
using Check = std::optional<Refusal>;

/// Largest image side and cloud size the node accepts (a corrupt header, not a sensor).
constexpr std::uint32_t kMaxImageSide = 16384;
constexpr std::size_t kMaxCloudPoints = std::size_t(1) << 24;

/// A depth image's z-depths in metres, packed row-major (width x height): 16UC1 or mono16 in
/// millimetres (0: no measurement), 32FC1 in metres. Refuses another encoding, big-endian data,
/// an empty or oversized image, a step below width x pixel size, data shorter than the rows.
Check depthMetres(const sensor_msgs::Image& image, std::vector<float>* depth_m);

/// The pinhole of a CameraInfo's K (fx = K[0], fy = K[4], cx = K[2], cy = K[5]). Refuses a
/// focal length that is not positive and finite, a principal point that is not finite.
Check pinholeFromInfo(const sensor_msgs::CameraInfo& info, PinholeCamera* camera);

/// The points of a PointCloud2 (fields x, y, z of FLOAT32 or FLOAT64, any offsets and other
/// fields), moved by T_W_C; points with a non-finite coordinate are skipped and counted in
/// *dropped. Refuses missing or overlapping fields, a field outside point_step, a row_step
/// below width x point_step, data shorter than the rows, big-endian data, a cloud beyond
/// kMaxCloudPoints.
Check cloudPoints(const sensor_msgs::PointCloud2& cloud, const Eigen::Isometry3d& T_W_C,
                  PointList* points, std::size_t* dropped);

/// An odometry's pose T_O_B (frame header.frame_id <- child) and the body's linear velocity.
/// Refuses a non-finite position, velocity or orientation, and an orientation whose quaternion
/// is far from unit length (norm outside [0.9, 1.1]; one within is normalised).
Check odometryState(const nav_msgs::Odometry& odom, Eigen::Isometry3d* T_O_B, Vec3* v_B);

/// A goal's position (in its header.frame_id). Refuses a non-finite one; the node checks it
/// against the map afterwards.
Check goalPosition(const geometry_msgs::PoseStamped& goal, Vec3* position);

}  // namespace poiplan::ros_convert
