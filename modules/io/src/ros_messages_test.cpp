#include "slam/io/ros_messages.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "slam/io/error.hpp"

using namespace slam::io;

namespace {

ros::LaserScan sample_scan() {
  ros::LaserScan s;
  s.header.stamp = {1600000000, 123456789};
  s.header.frame_id = "laser";
  s.angle_min = -1.5f;
  s.angle_max = 1.5f;
  s.angle_increment = 0.5f;
  s.range_max = 30;
  s.ranges = {1, 2, 3, INFINITY, 5, 6, 7};
  s.intensities = {0.5f};
  return s;
}

}  // namespace

TEST(RosMessages, CdrRoundTripsEveryType) {
  const auto scan = std::get<ros::LaserScan>(
      [] {
        const auto b = ros::to_cdr(sample_scan());
        return ros::from_cdr(ros::MessageType::laser_scan, b.data(), b.size(), "t");
      }());
  EXPECT_EQ(scan.header.stamp.sec, 1600000000);
  EXPECT_EQ(scan.header.stamp.nanosec, 123456789u);
  EXPECT_EQ(scan.header.frame_id, "laser");
  EXPECT_EQ(scan.ranges, sample_scan().ranges);
  EXPECT_EQ(scan.intensities.size(), 1u);

  ros::Odometry od;
  od.header.frame_id = "odom";
  od.child_frame_id = "base_link";
  od.pose.position = {1, 2, 3};
  od.pose.orientation = ros::quaternion_from_yaw(0.7);
  od.pose_covariance[35] = 0.25;
  od.twist.linear.x = -0.4;
  const auto ob = ros::to_cdr(od);
  const auto od2 = std::get<ros::Odometry>(ros::from_cdr(ros::MessageType::odometry, ob.data(), ob.size(), "t"));
  EXPECT_EQ(od2.child_frame_id, "base_link");
  EXPECT_NEAR(ros::yaw_of(od2.pose.orientation), 0.7, 1e-12);
  EXPECT_EQ(od2.pose_covariance[35], 0.25);
  EXPECT_EQ(od2.twist.linear.x, -0.4);

  ros::TFMessage tf;
  tf.transforms.resize(2);
  tf.transforms[1].child_frame_id = "laser";
  tf.transforms[1].translation.x = 0.04;
  const auto tb = ros::to_cdr(tf);
  const auto tf2 = std::get<ros::TFMessage>(ros::from_cdr(ros::MessageType::tf, tb.data(), tb.size(), "t"));
  ASSERT_EQ(tf2.transforms.size(), 2u);
  EXPECT_EQ(tf2.transforms[1].translation.x, 0.04);

  ros::Imu imu;
  imu.angular_velocity.z = 0.3;
  imu.linear_acceleration_covariance[8] = 2;
  const auto ib = ros::to_cdr(imu);
  const auto imu2 = std::get<ros::Imu>(ros::from_cdr(ros::MessageType::imu, ib.data(), ib.size(), "t"));
  EXPECT_EQ(imu2.angular_velocity.z, 0.3);
  EXPECT_EQ(imu2.linear_acceleration_covariance[8], 2);
}

TEST(RosMessages, CdrLayoutIsRos2s) {
  // std_msgs/Header {stamp {int32 sec, uint32 nanosec}, string frame_id} after the
  // little-endian encapsulation 00 01 00 00.
  ros::Imu imu;
  imu.header.stamp = {7, 9};
  imu.header.frame_id = "a";
  const auto b = ros::to_cdr(imu);
  const std::vector<std::uint8_t> head = {0, 1, 0, 0, 7, 0, 0, 0, 9, 0, 0, 0, 2, 0, 0, 0, 'a', 0};
  ASSERT_GT(b.size(), head.size());
  EXPECT_TRUE(std::equal(head.begin(), head.end(), b.begin()));
  // Then padding to 8 (relative to the end of the encapsulation) and the quaternion.
  EXPECT_EQ(b.size(), 4u + 16u + 32u + 72u + 24u + 72u + 24u + 72u);
}

TEST(RosMessages, CdrPaddingIsZeroSoTheBytesAreDeterministic) {
  // The Imu of CdrLayoutIsRos2s: 2 bytes of padding after the frame id "a\0"
  // (to 4), then 4 more before the quaternion (to 8). Memory freed dirty first,
  // so padding left uninitialised would likely show.
  for (int k = 0; k < 8; ++k) {
    std::vector<std::uint8_t> dirt(4096 << k, 0xAB);
    ros::Imu imu;
    imu.header.stamp = {7, 9};
    imu.header.frame_id = "a";
    imu.orientation.w = 1;
    dirt.clear();
    dirt.shrink_to_fit();
    const auto b = ros::to_cdr(imu);
    for (std::size_t i = 18; i < 24; ++i) EXPECT_EQ(b[i], 0) << "padding byte " << i;
    EXPECT_EQ(b, ros::to_cdr(imu));
  }
  // A message larger than the first buffer grows it and still round-trips.
  ros::LaserScan big;
  big.header.frame_id = "laser";
  big.ranges.assign(5000, 1.25f);
  const auto b = ros::to_cdr(big);
  EXPECT_GT(b.size(), 20000u);
  const auto back = std::get<ros::LaserScan>(ros::from_cdr(ros::MessageType::laser_scan, b.data(), b.size(), "big"));
  EXPECT_EQ(back.ranges.size(), 5000u);
  EXPECT_EQ(back.ranges.back(), 1.25f);
}

TEST(RosMessages, BadCdrIsAnInputError) {
  const auto b = ros::to_cdr(sample_scan());
  for (std::size_t cut : {std::size_t(0), std::size_t(3), std::size_t(10), b.size() / 2, b.size() - 4}) {
    EXPECT_THROW(ros::from_cdr(ros::MessageType::laser_scan, b.data(), cut, "scan"), InputError) << cut;
  }
  auto wrong = b;
  wrong[1] = 7;  // not a plain CDR encapsulation
  EXPECT_THROW(ros::from_cdr(ros::MessageType::laser_scan, wrong.data(), wrong.size(), "scan"), InputError);
  // An Imu blob is no LaserScan, and vice versa.
  const auto imu = ros::to_cdr(ros::Imu{});
  try {
    ros::from_cdr(ros::MessageType::laser_scan, imu.data(), imu.size(), "bag.db3: topic /scan message 1");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bag.db3: topic /scan message 1: "), std::string::npos) << e.what();
  }
  EXPECT_THROW(ros::from_cdr(ros::MessageType::imu, b.data(), b.size(), "imu"), InputError);
}

TEST(RosMessages, TypeNames) {
  EXPECT_EQ(ros::message_type("sensor_msgs/LaserScan"), ros::MessageType::laser_scan);
  EXPECT_EQ(ros::message_type("sensor_msgs/msg/LaserScan"), ros::MessageType::laser_scan);
  EXPECT_EQ(ros::message_type("tf2_msgs/msg/TFMessage"), ros::MessageType::tf);
  EXPECT_EQ(ros::message_type("sensor_msgs/msg/PointCloud2"), ros::MessageType::other);
  EXPECT_EQ(ros::ros2_type_name(ros::MessageType::odometry), "nav_msgs/msg/Odometry");
  EXPECT_EQ(ros::ros1_type_name(ros::MessageType::imu), "sensor_msgs/Imu");
}
