#pragma once
#include <string>

#include "slam/io/sensor_log.hpp"

namespace slam::io {

/// How to read a ROS bag (ROS 1 `.bag`, or a rosbag2 sqlite3 folder /
/// metadata.yaml / .db3) into a SensorLog.
struct RosbagOptions {
  std::string path;
  std::string scan_topic = "/scan", odom_topic = "/odom", tf_topic = "/tf", tf_static_topic = "/tf_static";
  std::string imu_topic = "/imu";
  std::string odometry = "odom";
  std::string base_frame;
  std::string lidar_mount = "tf";
  double laser_x = 0, laser_y = 0, laser_z = 0, laser_yaw = 0;  ///< the mount with lidar_mount = robot
  std::string order = "receive";
  bool imu = true;  ///< read the IMU topic's angular velocity (z in the body frame) into `imu`
};

/// RosbagOptions' ini keys ([rosbag]), each with its one line of doc; path,
/// imu and the laser mount come from the caller.
template <class Keys>
void declare_options(Keys& k, RosbagOptions& o) {
  k.add("scan_topic", o.scan_topic, "sensor_msgs/LaserScan topic (required). A default topic the bag lacks is replaced by its only topic of that type; several candidates are an error listing the bag's topics.");
  k.add("odom_topic", o.odom_topic, "nav_msgs/Odometry topic (pose and velocity).");
  k.add("tf_topic", o.tf_topic, "tf2_msgs/TFMessage topic with odom -> base transforms.");
  k.add("tf_static_topic", o.tf_static_topic, "tf2_msgs/TFMessage topic with the static transforms (base -> laser gives the lidar mount).");
  k.add("imu_topic", o.imu_topic, "sensor_msgs/Imu topic: its yaw rate replaces the odometry's heading change where it covers it (input.use_imu = false ignores it); a bag without one runs on odometry alone.");
  k.choice("odometry", o.odometry, {"odom", "tf"}, "Odometry reports: the Odometry topic (the tf topic's transforms when the bag has none), or the odom -> base transforms on the tf topic. Interpolated at each scan's stamp.");
  k.choice("order", o.order, {"receive", "seq"}, "Order of the scans: the recorder's receive order (what ROS tools replay), or the publisher's by the ROS 1 header.seq (a recording made out of stamp order, as Intel's; ROS 2 headers have no seq).");
  k.add("base_frame", o.base_frame, "The robot's body frame; empty = the Odometry messages' child_frame_id (base_link without them).");
  k.choice("lidar_mount", o.lidar_mount, {"tf", "robot"}, "tf: the lidar mount is the bag's static transform from the body to the scans' frame; robot: the [robot] lidar_* keys.");
}

/// Loads a ROS bag: LaserScans become `scans` (stamped with their header
/// stamp, mounted per the static transform), Odometry messages (or the tf
/// odom -> base transforms) become `odometry` (pose, and velocity where the
/// message has one), Imu messages `imu`. Messages are read in the recorder's
/// receive order; header stamps running backwards are kept and counted in
/// `warnings`, as are topics picked by type. Throws InputError naming the file
/// for a missing, empty, unindexed, truncated or corrupt bag, a missing or
/// ambiguous topic, a topic of the wrong type and a metadata.yaml whose .db3 is
/// missing.
SensorLog load_rosbag(const RosbagOptions& options);

}  // namespace slam::io
