#pragma once
#include <string>

#include "slam/io/sensor_log.hpp"

namespace slam::io {

/// How to read a ROS bag (ROS 1 `.bag`, or a rosbag2 sqlite3 folder /
/// metadata.yaml / .db3) into a SensorLog.
struct RosbagOptions {
  std::string path;
  /// Topics by role. A default name the bag lacks is replaced by the bag's
  /// only topic of the right type; several candidates (or a non-default name
  /// the bag lacks) are an error that lists the bag's topics.
  std::string scan_topic = "/scan";        ///< sensor_msgs/LaserScan (required)
  std::string odom_topic = "/odom";        ///< nav_msgs/Odometry
  std::string tf_topic = "/tf";            ///< tf2_msgs/TFMessage
  std::string tf_static_topic = "/tf_static";
  std::string imu_topic = "/imu";          ///< sensor_msgs/Imu (optional)
  /// Odometry reports: "odom" = the Odometry topic (pose and velocity; the
  /// odom -> base transforms on the tf topic when the bag has no Odometry
  /// topic), "tf" = the transforms to base_frame on the tf topic.
  std::string odometry = "odom";
  /// The robot's body frame; empty = the Odometry messages' child_frame_id,
  /// else "base_link".
  std::string base_frame;
  /// "tf": the lidar mount is the transform from base_frame to the scans'
  /// frame in the static transforms (or fixed ones on the tf topic); "robot":
  /// laser_x/_y/_z/_yaw below.
  std::string lidar_mount = "tf";
  double laser_x = 0, laser_y = 0, laser_z = 0, laser_yaw = 0;
  /// Order of the scans: "receive" = the recorder's receive order (what ROS
  /// tools replay); "seq" = the publisher's order by ROS 1 header.seq (ROS 2
  /// headers have none: then receive order, with a warning).
  std::string order = "receive";
  /// Read the IMU topic's angular velocity (z in the body frame) into `imu`.
  bool imu = true;
};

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
