#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "poiplan/depth_image.hpp"
#include "poiplan/error.hpp"

using namespace poiplan;

namespace {

Eigen::Isometry3d somePose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.7, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.2, Vec3::UnitY()))
                   .toRotationMatrix();
  T.translation() = Vec3(1.0, -2.0, 1.5);
  return T;
}

}  // namespace

// Every end point projects back (pinhole forward model, in S) onto its own pixel at its depth.
TEST(DepthImage, PointsProjectBackOntoTheirPixels) {
  const int w = 8, h = 6;
  const PinholeCamera cam{50.0, 40.0, 3.7, 2.4};
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> depth(0.5f, 4.0f);
  std::vector<float> image(w * h);
  for (auto& d : image) d = depth(rng);
  const Eigen::Isometry3d T_W_S = somePose();
  const SensorFrame f = depthImageFrame(T_W_S, image.data(), w, h, w, cam, 5.0);
  ASSERT_EQ(f.points_W.size(), image.size());
  EXPECT_DOUBLE_EQ(f.max_range, 5.0);
  EXPECT_TRUE(f.T_W_S.isApprox(T_W_S));
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Vec3 p_S = T_W_S.inverse() * f.points_W[v * w + u];
      EXPECT_NEAR(p_S.x(), image[v * w + u], 1e-9);
      EXPECT_NEAR(cam.cx - cam.fx * p_S.y() / p_S.x(), u, 1e-9);
      EXPECT_NEAR(cam.cy - cam.fy * p_S.z() / p_S.x(), v, 1e-9);
    }
  }
}

TEST(DepthImage, PixelsWithoutDepthGiveNoPointAndStrideSkipsPadding) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // 3 x 2 image in rows of 4 (the last column is padding and must be ignored).
  const std::vector<float> image = {2.0f, 0.0f, nan, 99.0f,  //
                                    -1.0f, inf, 3.0f, 99.0f};
  const PinholeCamera cam{10.0, 10.0, 1.0, 0.5};
  const SensorFrame f =
      depthImageFrame(Eigen::Isometry3d::Identity(), image.data(), 3, 2, 4, cam, 5.0);
  ASSERT_EQ(f.points_W.size(), 2u);
  EXPECT_TRUE(f.points_W[0].isApprox(Vec3(2.0, 0.2, 0.1)));   // u = 0, v = 0
  EXPECT_TRUE(f.points_W[1].isApprox(Vec3(3.0, -0.3, -0.15)));  // u = 2, v = 1
}

TEST(DepthImage, BadInputNamesTheValue) {
  const std::vector<float> image(4, 1.0f);
  const auto I = Eigen::Isometry3d::Identity();
  const auto message = [&](int w, int h, std::size_t stride, PinholeCamera cam, double range) {
    try {
      depthImageFrame(I, image.data(), w, h, stride, cam, range);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const PinholeCamera ok{10, 10, 1, 1};
  EXPECT_EQ(message(0, 2, 2, ok, 5), "depth image: size 0 x 2 px: give an image of at least 1 x 1 pixel");
  EXPECT_NE(message(2, 2, 1, ok, 5).find("row stride 1 is less than the width 2"), std::string::npos);
  EXPECT_NE(message(2, 2, 2, {0, 10, 1, 1}, 5).find("fx = 0, fy = 10 px"), std::string::npos);
  EXPECT_NE(message(2, 2, 2, ok, 0).find("max_range = 0 m"), std::string::npos);
  EXPECT_EQ(message(2, 2, 2, ok, 5), "no error");
}

// Found by fuzzing (tests/fuzz/corpus/depth_image/regress-*): a focal length near 0 (denormal
// fy) gave infinite end points, and a NaN pose NaN ones; both reached the maps.
TEST(DepthImage, FuzzNonFiniteEndPointsAndPoseAreRefused) {
  const std::vector<float> image = {1.0f, 2.0f, 3.0f, 4.0f};
  const auto I = Eigen::Isometry3d::Identity();
  const SensorFrame tiny =
      depthImageFrame(I, image.data(), 2, 2, 2, {1e-300, 8e-320, 1e-320, 1e-320}, 10.0);
  for (const Vec3& p : tiny.points_W) EXPECT_TRUE(p.allFinite()) << p.transpose();
  // A huge depth times a large offset from the principal point overflows too.
  const std::vector<float> huge = {3e38f, 3e38f};
  const SensorFrame big = depthImageFrame(I, huge.data(), 2, 1, 2, {1e-30, 1e-30, -1e300, 0}, 10.0);
  for (const Vec3& p : big.points_W) EXPECT_TRUE(p.allFinite()) << p.transpose();
  Eigen::Isometry3d nan_pose = I;
  nan_pose.translation().x() = std::numeric_limits<double>::quiet_NaN();
  try {
    depthImageFrame(nan_pose, image.data(), 2, 2, 2, {10, 10, 1, 1}, 10.0);
    ADD_FAILURE() << "a NaN pose was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pose T_W_S has a NaN or infinite entry"),
              std::string::npos)
        << e.what();
  }
}
