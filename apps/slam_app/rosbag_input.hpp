#pragma once
#include "option_table.hpp"
#include "slam/io/rosbag.hpp"

namespace slam::app {

/// [rosbag]: how slam_app reads a ROS 1 / ROS 2 bag (input.format = rosbag).
struct RosbagInputOptions {
  io::RosbagOptions bag;          ///< path, imu and the robot.lidar_* fallback come from [input] / [robot]
  bool repair_reversing = true;   ///< as [carmen] repair_reversing, for the bag's Odometry messages
};

void bind_rosbag_options(OptionTable& table, RosbagInputOptions& o);

}  // namespace slam::app
