// Fuzz target: poiplan_node's message conversions (apps/ros/msg_convert.hpp) on messages whose
// every field comes from the input: the first byte picks the message (depth image and
// CameraInfo to a sensor frame, PointCloud2, Odometry, goal), the next bytes its header fields
// (sizes, steps, encodings, field layouts, raw doubles), the rest its data.
// Invariants: no conversion reads outside the message's data (ASan, exact-size buffers) or
// throws; one accepted gives what it promises (a packed image of width x height, a focal length
// > 0, only finite points and no more than width x height, a finite pose).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "msg_convert.hpp"
#include "poiplan/error.hpp"

namespace {

using namespace poiplan;
namespace rc = poiplan::ros_convert;

const char* const kEncodings[] = {"32FC1", "16UC1", "mono16", "8UC1", "rgb8", "32FC3", "64FC1", ""};
const char* const kNames[] = {"x", "y", "z", "rgb", "intensity", "x", ""};

std::string encoding(fuzz::Bytes& in) {
  const std::uint8_t b = in.byte();
  return b < 240 ? kEncodings[b % std::size(kEncodings)] : in.text(12);
}

sensor_msgs::Image image(fuzz::Bytes& in) {
  sensor_msgs::Image m;
  m.encoding = encoding(in);
  m.is_bigendian = in.byte() > 250;
  m.width = in.byte() % 40;
  m.height = in.byte() % 40;
  const std::uint8_t how = in.byte();
  const std::uint32_t bytes = m.encoding == "32FC1" ? 4 : 2;
  m.step = how < 200 ? m.width * bytes + how % 8 : in.take<std::uint32_t>();
  const std::string rest = in.rest();
  m.data.assign(rest.begin(), rest.end());
  return m;
}

void checkDepth(fuzz::Bytes& in) {
  sensor_msgs::CameraInfo info;
  for (double* k : {&info.K[0], &info.K[4], &info.K[2], &info.K[5]})
    *k = in.byte() < 200 ? in.byte() : in.take<double>();
  const double max_range = 0.5 + in.byte();
  const sensor_msgs::Image m = image(in);
  PinholeCamera camera;
  const auto info_refused = rc::pinholeFromInfo(info, &camera);
  if (!info_refused) {
    FUZZ_CHECK(
        camera.fx > 0 && camera.fy > 0 && std::isfinite(camera.fx) && std::isfinite(camera.fy),
        "a camera with a bad focal length was accepted");
    FUZZ_CHECK(std::isfinite(camera.cx) && std::isfinite(camera.cy),
               "a non-finite principal point");
  } else {
    FUZZ_CHECK(!info_refused->field.empty() && !info_refused->problem.empty(), "an empty refusal");
  }
  std::vector<float> depth;
  const auto refused = rc::depthMetres(m, &depth);
  if (refused) {
    FUZZ_CHECK(!refused->field.empty() && !refused->problem.empty(), "an empty refusal");
    return;
  }
  FUZZ_CHECK(depth.size() == std::size_t{m.width} * m.height, "not a packed width x height image");
  if (info_refused) return;
  SensorFrame frame;
  try {
    frame = depthImageFrame(Eigen::Isometry3d::Identity(), depth.data(), static_cast<int>(m.width),
                            static_cast<int>(m.height), m.width, camera, max_range);
  } catch (const std::exception& e) {
    fuzz::violated(__FILE__, __LINE__, std::string("a checked image was refused: ") + e.what());
  }
  FUZZ_CHECK(frame.points_W.size() <= depth.size(), "more points than pixels");
  for (const auto& p : frame.points_W) FUZZ_CHECK(p.allFinite(), "a non-finite point");
}

void checkCloud(fuzz::Bytes& in) {
  sensor_msgs::PointCloud2 m;
  m.is_bigendian = in.byte() > 250;
  m.width = in.byte() % 32;
  m.height = in.byte() % 4;
  const std::size_t fields = in.byte() % 6;
  for (std::size_t i = 0; i < fields; ++i) {
    sensor_msgs::PointField f;
    f.name = kNames[in.byte() % std::size(kNames)];
    f.offset = in.byte() % 40;
    f.datatype = in.byte() % 10;
    f.count = in.byte() % 3;
    m.fields.push_back(f);
  }
  const std::uint8_t how = in.byte();
  m.point_step = how < 200 ? 12 + how % 12 : in.take<std::uint32_t>();
  const std::uint8_t row = in.byte();
  m.row_step = row < 200 ? m.width * m.point_step + row % 8 : in.take<std::uint32_t>();
  const std::string rest = in.rest();
  m.data.assign(rest.begin(), rest.end());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Vec3(1.0, -2.0, 0.5);
  PointList points;
  std::size_t dropped = 0;
  const auto refused = rc::cloudPoints(m, T, &points, &dropped);
  if (refused) {
    FUZZ_CHECK(!refused->field.empty() && !refused->problem.empty(), "an empty refusal");
    FUZZ_CHECK(points.empty(), "a refused cloud gave points");
    return;
  }
  FUZZ_CHECK(points.size() + dropped == std::size_t{m.width} * m.height, "points lost or invented");
  for (const auto& p : points) FUZZ_CHECK(p.allFinite(), "a non-finite point");
}

void checkOdometry(fuzz::Bytes& in) {
  nav_msgs::Odometry m;
  for (double* v : {&m.pose.pose.position.x, &m.pose.pose.position.y, &m.pose.pose.position.z,
                    &m.pose.pose.orientation.x, &m.pose.pose.orientation.y,
                    &m.pose.pose.orientation.z, &m.pose.pose.orientation.w, &m.twist.twist.linear.x,
                    &m.twist.twist.linear.y, &m.twist.twist.linear.z})
    *v = in.byte() < 128 ? (in.byte() - 128) / 64.0 : in.take<double>();
  Eigen::Isometry3d T;
  Vec3 v;
  if (rc::odometryState(m, &T, &v)) return;
  FUZZ_CHECK(T.matrix().allFinite() && v.allFinite(), "a non-finite odometry was accepted");
  const Eigen::Matrix3d R = T.linear();
  FUZZ_CHECK((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-9, "not a rotation");
}

void checkGoal(fuzz::Bytes& in) {
  geometry_msgs::PoseStamped m;
  m.pose.position.x = in.take<double>();
  m.pose.position.y = in.take<double>();
  m.pose.position.z = in.take<double>();
  Vec3 g;
  if (!rc::goalPosition(m, &g)) FUZZ_CHECK(g.allFinite(), "a non-finite goal was accepted");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  switch (in.byte() % 4) {
    case 0:
      checkDepth(in);
      break;
    case 1:
      checkCloud(in);
      break;
    case 2:
      checkOdometry(in);
      break;
    default:
      checkGoal(in);
      break;
  }
  return 0;
}
