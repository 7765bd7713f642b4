#pragma once
#include <string>

#include "slam/io/rosbag.hpp"

namespace slam::pipeline {

struct InputOptions {
  std::string format = "ece276a";  ///< ece276a | carmen | rawlog | rosbag | auto (by the path)
  std::string path;
  int dataset = 20;
  bool use_lidar = true, use_imu = true, use_camera = false;
  double max_seconds = 0;
};

template <class Keys>
void declare_options(Keys& k, InputOptions& o) {
  k.choice("format", o.format, {"ece276a", "carmen", "rawlog", "rosbag", "auto"}, "Data format: an ECE276A folder, a CARMEN log (.clf/.log, optionally .gz), an MRPT .rawlog, or a ROS bag (ROS 1 .bag; ROS 2 sqlite3 bag folder, metadata.yaml or .db3); auto: told by the path (and an ECE276A folder's only Encoders<N>.npz sets the data set).");
  k.path("path", o.path, "ECE276A: folder with Encoders<N>.npz etc.; otherwise the log file. Relative to the ini file (relative to the working directory when given with --set).", true);
  k.add("dataset", o.dataset, "ECE276A data set number <N> in the file names.");
  k.add("use_lidar", o.use_lidar, "Read the lidar (false: dead reckoning only).");
  k.add("use_imu", o.use_imu, "ECE276A and ROS bags: read the IMU and take the yaw rate from its gyro.");
  k.add("use_camera", o.use_camera, "Read the RGB-D frames and build the floor texture map.");
  k.add("max_seconds", o.max_seconds, "Process only this many seconds from the start; 0 = all.");
}

struct RobotOptions {
  double lidar_x = 0.29833, lidar_y = 0.0, lidar_z = 0.51435, lidar_yaw = 0.0;
};

template <class Keys>
void declare_options(Keys& k, RobotOptions& o) {
  k.add("lidar_x", o.lidar_x, "Lidar position ahead of the body centre.");
  k.add("lidar_y", o.lidar_y, "Lidar position to the left of the body centre.");
  k.add("lidar_z", o.lidar_z, "Lidar height above the floor.");
  k.add("lidar_yaw", o.lidar_yaw, "Lidar yaw on the body.");
}

struct CarmenInputOptions {
  double fov_deg = 180;
  std::string odometry = "odom";
  bool repair_reversing = true;
};

template <class Keys>
void declare_options(Keys& k, CarmenInputOptions& o) {
  k.add("fov_deg", o.fov_deg, "Field of view of FLASER/RLASER scans (n beams span it).");
  k.choice("odometry", o.odometry, {"odom", "laser"}, "Odometry at each scan: ODOM lines interpolated at the scan stamp, or the FLASER line's pose.");
  k.add("repair_reversing", o.repair_reversing, "ODOM increments that move forward while the line's velocity is negative (an integrator that lost the sign) are reversed before use.");
}

/// [rosbag]: how a ROS 1 / ROS 2 bag is read (input.format = rosbag).
struct RosbagInputOptions {
  io::RosbagOptions bag;  ///< path, imu and the robot.lidar_* fallback come from [input] / [robot]
  bool repair_reversing = true;
};

template <class Keys>
void declare_options(Keys& k, RosbagInputOptions& o) {
  declare_options(k, o.bag);
  k.add("repair_reversing", o.repair_reversing, "Odometry increments that move forward while the message's velocity is negative (an integrator that lost the sign, as in the benchmark's FR079 bag) are reversed before use.");
}

}  // namespace slam::pipeline
