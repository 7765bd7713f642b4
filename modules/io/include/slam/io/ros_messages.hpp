#pragma once
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

// The ROS messages a lidar SLAM run needs, as plain structs with the fields
// of their ROS 2 definitions (ROS 1's Header also has `seq`). The bag readers
// decode into these and the writers encode from them, so neither ROS 1's nor
// Fast-CDR's headers reach code that includes this file.
namespace slam::io::ros {

struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  double seconds() const { return sec + 1e-9 * nanosec; }
  std::int64_t nanoseconds() const { return std::int64_t(sec) * 1000000000 + nanosec; }
  static Time from_nanoseconds(std::int64_t ns);
};

struct Header {
  std::uint32_t seq = 0;  ///< ROS 1 only; not in the CDR encoding
  Time stamp;
  std::string frame_id;
};

struct Vector3 {
  double x = 0, y = 0, z = 0;
};

struct Quaternion {
  double x = 0, y = 0, z = 0, w = 1;
};

struct Pose {
  Vector3 position;
  Quaternion orientation;
};

struct Twist {
  Vector3 linear, angular;
};

/// sensor_msgs/LaserScan
struct LaserScan {
  Header header;
  float angle_min = 0, angle_max = 0, angle_increment = 0;
  float time_increment = 0, scan_time = 0;
  float range_min = 0, range_max = 0;
  std::vector<float> ranges, intensities;
};

/// nav_msgs/Odometry (PoseWithCovariance, TwistWithCovariance: 6x6 row-major)
struct Odometry {
  Header header;
  std::string child_frame_id;
  Pose pose;
  double pose_covariance[36] = {};
  Twist twist;
  double twist_covariance[36] = {};
};

/// geometry_msgs/TransformStamped (Transform: translation, rotation)
struct TransformStamped {
  Header header;
  std::string child_frame_id;
  Vector3 translation;
  Quaternion rotation;
};

/// tf2_msgs/TFMessage
struct TFMessage {
  std::vector<TransformStamped> transforms;
};

/// sensor_msgs/Imu
struct Imu {
  Header header;
  Quaternion orientation;
  double orientation_covariance[9] = {};
  Vector3 angular_velocity;
  double angular_velocity_covariance[9] = {};
  Vector3 linear_acceleration;
  double linear_acceleration_covariance[9] = {};
};

using Message = std::variant<LaserScan, Odometry, TFMessage, Imu>;

/// The message types above by their ROS 2 names ("sensor_msgs/msg/LaserScan").
enum class MessageType { laser_scan, odometry, tf, imu, other };
MessageType message_type(const std::string& ros_type);  ///< accepts ROS 1 ("pkg/Type") and ROS 2 ("pkg/msg/Type") names
std::string ros2_type_name(MessageType t);
std::string ros1_type_name(MessageType t);
MessageType message_type(const Message& m);

/// ROS 2's wire format: CDR, little-endian, with its 4-byte encapsulation
/// header (what rosbag2 stores in its `messages` table).
std::vector<std::uint8_t> to_cdr(const Message& m);

/// Decodes a CDR blob of the given type. Throws InputError "<where>: ..." for
/// a blob that is truncated, has an unknown encapsulation, or has bytes left over.
Message from_cdr(MessageType type, const std::uint8_t* data, std::size_t size, const std::string& where);

/// Heading (rotation about z) of a quaternion, rad.
double yaw_of(const Quaternion& q);
Quaternion quaternion_from_yaw(double yaw);

}  // namespace slam::io::ros
