#include "slam/odometry/imu_heading.hpp"

#include <gtest/gtest.h>

#include <mrpt/math/wrap2pi.h>

#include <cmath>

using namespace slam;

namespace {

mrpt::obs::CObservationIMU::Ptr gyro(double t, double wz) {
  auto m = mrpt::obs::CObservationIMU::Create();
  m->timestamp = io::from_seconds(t);
  m->set(mrpt::obs::IMU_WZ, wz);
  return m;
}

}  // namespace

TEST(ImuHeading, GyroReplacesTheWheelsHeadingChange) {
  // A 1 m radius circle at 0.5 m/s (w = 0.5 rad/s) for 10 s; the wheels turn 20 % short.
  const double v = 0.5, w = 0.5;
  std::vector<odometry::TimedPose> wheels;
  mrpt::poses::CPose2D p;
  for (int i = 0; i <= 100; ++i) {
    wheels.push_back({100.0 + 0.1 * i, p});
    p = p + mrpt::poses::CPose2D(v * 0.1, 0, 0.8 * w * 0.1);
  }
  std::vector<mrpt::obs::CObservationIMU::Ptr> imu;
  for (int i = 0; i <= 1000; ++i) imu.push_back(gyro(100.0 + 0.01 * i, w));
  std::size_t fallback = 99;
  const auto fused = odometry::with_imu_heading(wheels, imu, 0.0, &fallback);
  ASSERT_EQ(fused.size(), wheels.size());
  EXPECT_EQ(fallback, 0u);
  // 10 s at 0.5 rad/s = 5 rad of heading, against the wheels' 4.
  EXPECT_NEAR(mrpt::math::wrapToPi(fused.back().pose.phi() - 5.0), 0.0, 1e-6);
  EXPECT_NEAR(mrpt::math::wrapToPi(wheels.back().pose.phi() - 4.0), 0.0, 1e-6);
  // The same travel per step: the path length is kept.
  double len = 0;
  for (std::size_t i = 1; i < fused.size(); ++i) len += fused[i].pose.distanceTo(fused[i - 1].pose);
  EXPECT_NEAR(len, 5.0, 1e-3);
}

TEST(ImuHeading, IntervalsOutsideTheImuKeepTheOdometry) {
  std::vector<odometry::TimedPose> wheels;
  for (int i = 0; i <= 10; ++i) wheels.push_back({double(i), mrpt::poses::CPose2D(0, 0, 0.1 * i)});
  std::vector<mrpt::obs::CObservationIMU::Ptr> imu;
  for (int i = 0; i <= 50; ++i) imu.push_back(gyro(2.0 + 0.1 * i, 0.0));  // covers [2, 7] only
  std::size_t fallback = 0;
  const auto fused = odometry::with_imu_heading(wheels, imu, 0.0, &fallback);
  EXPECT_EQ(fallback, 5u);  // [0,1], [1,2], [7,8], [8,9], [9,10]
  EXPECT_NEAR(fused.back().pose.phi(), 0.5, 1e-9);
  // Without IMU samples nothing changes.
  EXPECT_NEAR(odometry::with_imu_heading(wheels, {}, 10.0, &fallback).back().pose.phi(), 1.0, 1e-12);
  EXPECT_EQ(fallback, 10u);
}
