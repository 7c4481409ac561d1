#include "msg_convert.hpp"

#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace poiplan::ros_convert {

namespace {

Refusal refuse(std::string field, std::string problem) {
  return Refusal{std::move(field), std::move(problem)};
}

std::string str(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// a * b, or nullopt when it overflows.
std::optional<std::size_t> times(std::size_t a, std::size_t b) {
  if (a != 0 && b > std::numeric_limits<std::size_t>::max() / a) return std::nullopt;
  return a * b;
}

bool finite3(double x, double y, double z) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

}  // namespace

Check depthMetres(const sensor_msgs::Image& image, std::vector<float>* depth_m) {
  namespace enc = sensor_msgs::image_encodings;
  const bool mm = image.encoding == enc::TYPE_16UC1 || image.encoding == enc::MONO16;
  if (!mm && image.encoding != enc::TYPE_32FC1)
    return refuse("encoding", "'" + image.encoding.substr(0, 32) +
                                  "' is not a depth encoding; poiplan reads 16UC1 or mono16 "
                                  "(millimetres) and 32FC1 (metres)");
  if (image.is_bigendian)
    return refuse("is_bigendian", "big-endian depth images are not supported");
  if (image.width == 0 || image.height == 0 || image.width > kMaxImageSide ||
      image.height > kMaxImageSide)
    return refuse("width/height", std::to_string(image.width) + " x " +
                                      std::to_string(image.height) + ": give an image of 1 to " +
                                      std::to_string(kMaxImageSide) + " pixels a side");
  const std::size_t w = image.width, h = image.height, bytes = mm ? 2 : 4;
  if (image.step < w * bytes)
    return refuse("step", std::to_string(image.step) + " bytes is less than width " +
                              std::to_string(w) + " x " + std::to_string(bytes) + " bytes a pixel");
  const std::size_t need = std::size_t{image.step} * (h - 1) + w * bytes;  // < 2^32 * 2^14
  if (image.data.size() < need)
    return refuse("data", std::to_string(image.data.size()) + " bytes; " + std::to_string(w) +
                              " x " + std::to_string(h) + " with step " +
                              std::to_string(image.step) + " needs " + std::to_string(need));
  depth_m->resize(w * h);
  for (std::size_t v = 0; v < h; ++v) {
    const std::uint8_t* row = image.data.data() + v * image.step;
    float* out = depth_m->data() + v * w;
    for (std::size_t u = 0; u < w; ++u) {
      if (mm) {
        std::uint16_t d;
        std::memcpy(&d, row + 2 * u, 2);
        out[u] = d == 0 ? 0.0f : 0.001f * static_cast<float>(d);
      } else {
        std::memcpy(&out[u], row + 4 * u, 4);
      }
    }
  }
  return std::nullopt;
}

Check pinholeFromInfo(const sensor_msgs::CameraInfo& info, PinholeCamera* camera) {
  const double fx = info.K[0], fy = info.K[4], cx = info.K[2], cy = info.K[5];
  if (!(fx > 0.0) || !(fy > 0.0) || !std::isfinite(fx) || !std::isfinite(fy))
    return refuse("K", "focal lengths K[0] = " + str(fx) + ", K[4] = " + str(fy) +
                           " px; both must be positive and finite (is the camera calibrated?)");
  if (!std::isfinite(cx) || !std::isfinite(cy))
    return refuse("K",
                  "principal point K[2] = " + str(cx) + ", K[5] = " + str(cy) + " must be finite");
  *camera = PinholeCamera{fx, fy, cx, cy};
  return std::nullopt;
}

Check cloudPoints(const sensor_msgs::PointCloud2& cloud, const Eigen::Isometry3d& T_W_C,
                  PointList* points, std::size_t* dropped) {
  using sensor_msgs::PointField;
  if (cloud.is_bigendian)
    return refuse("is_bigendian", "big-endian point clouds are not supported");
  struct Field {
    std::size_t offset = 0, size = 0;
    bool is_double = false;
  };
  Field xyz[3];
  const char* const names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const PointField* found = nullptr;
    for (const auto& f : cloud.fields)
      if (f.name == names[k]) found = &f;
    const std::string field = std::string("fields[") + names[k] + "]";
    if (!found)
      return refuse("fields", std::string("no field '") + names[k] + "'; a cloud needs x, y and z");
    if (found->datatype != PointField::FLOAT32 && found->datatype != PointField::FLOAT64)
      return refuse(field + ".datatype", std::to_string(found->datatype) +
                                             "; x, y and z must be FLOAT32 (7) or FLOAT64 (8)");
    if (found->count > 1)
      return refuse(field + ".count", std::to_string(found->count) + "; must be 1");
    xyz[k].is_double = found->datatype == PointField::FLOAT64;
    xyz[k].size = xyz[k].is_double ? 8 : 4;
    xyz[k].offset = found->offset;
    if (xyz[k].offset + xyz[k].size > cloud.point_step)
      return refuse(field + ".offset",
                    std::to_string(found->offset) + " + " + std::to_string(xyz[k].size) +
                        " bytes runs past point_step " + std::to_string(cloud.point_step));
  }
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      if (xyz[a].offset < xyz[b].offset + xyz[b].size &&
          xyz[b].offset < xyz[a].offset + xyz[a].size)
        return refuse("fields", std::string("'") + names[a] + "' and '" + names[b] + "' overlap");
  const std::size_t w = cloud.width, h = cloud.height;
  const auto n = times(w, h);
  if (!n || *n > kMaxCloudPoints)
    return refuse("width/height", std::to_string(w) + " x " + std::to_string(h) +
                                      " points; at most " + std::to_string(kMaxCloudPoints));
  if (*n == 0) return std::nullopt;
  const std::size_t row_bytes = w * cloud.point_step;  // < 2^24 * 2^32
  if (cloud.row_step < row_bytes)
    return refuse("row_step", std::to_string(cloud.row_step) + " bytes is less than width " +
                                  std::to_string(w) + " x point_step " +
                                  std::to_string(cloud.point_step));
  const std::size_t need = std::size_t{cloud.row_step} * (h - 1) + row_bytes;
  if (cloud.data.size() < need)
    return refuse("data", std::to_string(cloud.data.size()) + " bytes; " + std::to_string(h) +
                              " rows of row_step " + std::to_string(cloud.row_step) + " need " +
                              std::to_string(need));
  points->reserve(points->size() + *n);
  for (std::size_t v = 0; v < h; ++v) {
    const std::uint8_t* row = cloud.data.data() + v * cloud.row_step;
    for (std::size_t u = 0; u < w; ++u) {
      const std::uint8_t* p = row + u * cloud.point_step;
      double c[3];
      for (int k = 0; k < 3; ++k) {
        if (xyz[k].is_double) {
          std::memcpy(&c[k], p + xyz[k].offset, 8);
        } else {
          float f;
          std::memcpy(&f, p + xyz[k].offset, 4);
          c[k] = f;
        }
      }
      const Vec3 q = T_W_C * Vec3(c[0], c[1], c[2]);
      if (finite3(c[0], c[1], c[2]) && q.allFinite())
        points->push_back(q);
      else
        ++*dropped;
    }
  }
  return std::nullopt;
}

Check odometryState(const nav_msgs::Odometry& odom, Eigen::Isometry3d* T_O_B, Vec3* v_B) {
  const auto& p = odom.pose.pose.position;
  const auto& q = odom.pose.pose.orientation;
  const auto& v = odom.twist.twist.linear;
  if (!finite3(p.x, p.y, p.z))
    return refuse("pose.pose.position",
                  "(" + str(p.x) + ", " + str(p.y) + ", " + str(p.z) + ") is not finite");
  if (!finite3(q.x, q.y, q.z) || !std::isfinite(q.w))
    return refuse("pose.pose.orientation", "a quaternion with a NaN or infinite entry");
  const Eigen::Quaterniond quat(q.w, q.x, q.y, q.z);
  if (!(std::abs(quat.norm() - 1.0) <= 0.1))
    return refuse("pose.pose.orientation",
                  "quaternion of norm " + str(quat.norm()) + "; must be a unit quaternion");
  if (!finite3(v.x, v.y, v.z))
    return refuse("twist.twist.linear",
                  "(" + str(v.x) + ", " + str(v.y) + ", " + str(v.z) + ") is not finite");
  *T_O_B = Eigen::Isometry3d::Identity();
  T_O_B->linear() = quat.normalized().toRotationMatrix();
  T_O_B->translation() = Vec3(p.x, p.y, p.z);
  *v_B = Vec3(v.x, v.y, v.z);
  return std::nullopt;
}

Check goalPosition(const geometry_msgs::PoseStamped& goal, Vec3* position) {
  const auto& p = goal.pose.position;
  if (!finite3(p.x, p.y, p.z))
    return refuse("pose.position",
                  "(" + str(p.x) + ", " + str(p.y) + ", " + str(p.z) + ") is not finite");
  *position = Vec3(p.x, p.y, p.z);
  return std::nullopt;
}

}  // namespace poiplan::ros_convert
