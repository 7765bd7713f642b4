#include "rosbag_input.hpp"

namespace slam::app {

void bind_rosbag_options(OptionTable& t, RosbagInputOptions& o) {
  auto& b = o.bag;
  t.describe_section("rosbag",
                     "ROS bags only (input.format = rosbag): ROS 1 .bag, or a ROS 2 sqlite3 bag (folder, metadata.yaml "
                     "or .db3). A default topic the bag lacks is replaced by its only topic of that type.");
  t.add("rosbag", "scan_topic", &b.scan_topic, "sensor_msgs/LaserScan topic (required).");
  t.add("rosbag", "odom_topic", &b.odom_topic, "nav_msgs/Odometry topic (pose and velocity).");
  t.add("rosbag", "tf_topic", &b.tf_topic, "tf2_msgs/TFMessage topic with odom -> base transforms.");
  t.add("rosbag", "tf_static_topic", &b.tf_static_topic,
        "tf2_msgs/TFMessage topic with the static transforms (base -> laser gives the lidar mount).");
  t.add("rosbag", "imu_topic", &b.imu_topic,
        "sensor_msgs/Imu topic: its yaw rate replaces the odometry's heading change where it covers it "
        "(input.use_imu = false ignores it); a bag without one runs on odometry alone.");
  t.add_choice("rosbag", "odometry", &b.odometry, {"odom", "tf"},
               "Odometry reports: the Odometry topic (the tf topic's transforms when the bag has none), or the "
               "odom -> base transforms on the tf topic. Interpolated at each scan's stamp.");
  t.add_choice("rosbag", "order", &b.order, {"receive", "seq"},
               "Order of the scans: the recorder's receive order (what ROS tools replay), or the publisher's by the "
               "ROS 1 header.seq (a recording made out of stamp order, as Intel's; ROS 2 headers have no seq).");
  t.add("rosbag", "base_frame", &b.base_frame,
        "The robot's body frame; empty = the Odometry messages' child_frame_id (base_link without them).");
  t.add_choice("rosbag", "lidar_mount", &b.lidar_mount, {"tf", "robot"},
               "tf: the lidar mount is the bag's static transform from the body to the scans' frame; robot: the "
               "[robot] lidar_* keys.");
  t.add("rosbag", "repair_reversing", &o.repair_reversing,
        "Odometry increments that move forward while the message's velocity is negative (an integrator that lost "
        "the sign, as in the benchmark's FR079 bag) are reversed before use.");
}

}  // namespace slam::app
