#pragma once
#include "slam/io/rosbag.hpp"

namespace slam::app {

/// [rosbag]: how slam_app reads a ROS 1 / ROS 2 bag (input.format = rosbag).
struct RosbagInputOptions {
  io::RosbagOptions bag;  ///< path, imu and the robot.lidar_* fallback come from [input] / [robot]
  bool repair_reversing = true;
};

template <class Keys>
void declare_options(Keys& k, RosbagInputOptions& o) {
  declare_options(k, o.bag);
  k.add("repair_reversing", o.repair_reversing, "Odometry increments that move forward while the message's velocity is negative (an integrator that lost the sign, as in the benchmark's FR079 bag) are reversed before use.");
}

}  // namespace slam::app
