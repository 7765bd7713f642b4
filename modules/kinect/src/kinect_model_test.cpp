#include "slam/kinect/kinect_model.hpp"

#include <gtest/gtest.h>

using slam::kinect::KinectModel;

TEST(KinectModel, DisparityDepthRoundTrip) {
  for (double depth : {0.6, 1.0, 2.5, 5.0}) {
    EXPECT_NEAR(KinectModel::depth_of_disparity(KinectModel::disparity_of_depth(depth)), depth, 1e-12);
  }
}

TEST(KinectModel, ProjectInvertsBackProject) {
  const KinectModel k;
  const auto p = k.back_project(100.5, 400.25, 2.0);
  double i = 0, j = 0;
  ASSERT_TRUE(k.project(p, i, j));
  EXPECT_NEAR(i, 100.5, 1e-9);
  EXPECT_NEAR(j, 400.25, 1e-9);
}

TEST(KinectModel, OpticalAxisLooksForwardAndDown) {
  const KinectModel k;
  const auto pose = k.optical_in_body();
  EXPECT_NEAR(pose.x(), 0.18, 1e-12);
  EXPECT_NEAR(pose.z(), 0.36, 1e-12);
  // A point 1 m along the optical axis, in the body frame.
  const auto ahead = pose.composePoint(mrpt::math::TPoint3D(0, 0, 1));
  EXPECT_NEAR(ahead.x - 0.18, std::cos(0.36) * std::cos(0.021), 1e-9);
  EXPECT_NEAR(ahead.z - 0.36, -std::sin(0.36), 1e-9);  // pitched down
  // Image x (right) is the body's -y.
  const auto right = pose.composePoint(mrpt::math::TPoint3D(1, 0, 0));
  EXPECT_LT(right.y - 0.005, -0.99);
}
