#include "slam/io/ros_messages.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>
#include <fastcdr/exceptions/NotEnoughMemoryException.h>

#include <algorithm>
#include <cmath>

#include "slam/io/error.hpp"

// Field order and types follow the ROS 2 .msg definitions (rosidl maps them to
// CDR in declaration order; nested messages inline, fixed arrays without a
// length, sequences and strings with a uint32 length). Fast-CDR does the
// alignment (relative to the end of the encapsulation header) and bounds checks.

namespace slam::io::ros {
namespace {

using eprosima::fastcdr::Cdr;

void put(Cdr& c, const Time& t) { c << t.sec << t.nanosec; }
void put(Cdr& c, const Header& h) {
  put(c, h.stamp);
  c << h.frame_id;
}
void put(Cdr& c, const Vector3& v) { c << v.x << v.y << v.z; }
void put(Cdr& c, const Quaternion& q) { c << q.x << q.y << q.z << q.w; }
template <std::size_t N>
void put(Cdr& c, const double (&a)[N]) {
  c.serializeArray(a, N);
}

void get(Cdr& c, Time& t) { c >> t.sec >> t.nanosec; }
void get(Cdr& c, Header& h) {
  get(c, h.stamp);
  c >> h.frame_id;
}
void get(Cdr& c, Vector3& v) { c >> v.x >> v.y >> v.z; }
void get(Cdr& c, Quaternion& q) { c >> q.x >> q.y >> q.z >> q.w; }
template <std::size_t N>
void get(Cdr& c, double (&a)[N]) {
  c.deserializeArray(a, N);
}

void put(Cdr& c, const LaserScan& m) {
  put(c, m.header);
  c << m.angle_min << m.angle_max << m.angle_increment << m.time_increment << m.scan_time << m.range_min
    << m.range_max << m.ranges << m.intensities;
}
void get(Cdr& c, LaserScan& m) {
  get(c, m.header);
  c >> m.angle_min >> m.angle_max >> m.angle_increment >> m.time_increment >> m.scan_time >> m.range_min >>
      m.range_max >> m.ranges >> m.intensities;
}

void put(Cdr& c, const Odometry& m) {
  put(c, m.header);
  c << m.child_frame_id;
  put(c, m.pose.position);
  put(c, m.pose.orientation);
  put(c, m.pose_covariance);
  put(c, m.twist.linear);
  put(c, m.twist.angular);
  put(c, m.twist_covariance);
}
void get(Cdr& c, Odometry& m) {
  get(c, m.header);
  c >> m.child_frame_id;
  get(c, m.pose.position);
  get(c, m.pose.orientation);
  get(c, m.pose_covariance);
  get(c, m.twist.linear);
  get(c, m.twist.angular);
  get(c, m.twist_covariance);
}

void put(Cdr& c, const TFMessage& m) {
  c << static_cast<std::uint32_t>(m.transforms.size());
  for (const auto& t : m.transforms) {
    put(c, t.header);
    c << t.child_frame_id;
    put(c, t.translation);
    put(c, t.rotation);
  }
}
void get(Cdr& c, TFMessage& m, std::size_t size) {
  std::uint32_t n = 0;
  c >> n;
  // Each transform takes at least 64 bytes: do not reserve what the blob cannot hold.
  if (n > size / 64) throw eprosima::fastcdr::exception::NotEnoughMemoryException("transform count exceeds the data");
  m.transforms.resize(n);
  for (auto& t : m.transforms) {
    get(c, t.header);
    c >> t.child_frame_id;
    get(c, t.translation);
    get(c, t.rotation);
  }
}

void put(Cdr& c, const Imu& m) {
  put(c, m.header);
  put(c, m.orientation);
  put(c, m.orientation_covariance);
  put(c, m.angular_velocity);
  put(c, m.angular_velocity_covariance);
  put(c, m.linear_acceleration);
  put(c, m.linear_acceleration_covariance);
}
void get(Cdr& c, Imu& m) {
  get(c, m.header);
  get(c, m.orientation);
  get(c, m.orientation_covariance);
  get(c, m.angular_velocity);
  get(c, m.angular_velocity_covariance);
  get(c, m.linear_acceleration);
  get(c, m.linear_acceleration_covariance);
}

}  // namespace

Time Time::from_nanoseconds(std::int64_t ns) {
  Time t;
  std::int64_t s = ns / 1000000000, r = ns % 1000000000;
  if (r < 0) {
    r += 1000000000;
    --s;
  }
  t.sec = static_cast<std::int32_t>(s);
  t.nanosec = static_cast<std::uint32_t>(r);
  return t;
}

MessageType message_type(const std::string& ros_type) {
  std::string t = ros_type;
  const auto msg = t.find("/msg/");
  if (msg != std::string::npos) t.erase(msg, 4);
  if (t == "sensor_msgs/LaserScan") return MessageType::laser_scan;
  if (t == "nav_msgs/Odometry") return MessageType::odometry;
  if (t == "tf2_msgs/TFMessage") return MessageType::tf;
  if (t == "sensor_msgs/Imu") return MessageType::imu;
  return MessageType::other;
}

std::string ros1_type_name(MessageType t) {
  switch (t) {
    case MessageType::laser_scan: return "sensor_msgs/LaserScan";
    case MessageType::odometry: return "nav_msgs/Odometry";
    case MessageType::tf: return "tf2_msgs/TFMessage";
    case MessageType::imu: return "sensor_msgs/Imu";
    case MessageType::other: break;
  }
  return "";
}

std::string ros2_type_name(MessageType t) {
  std::string n = ros1_type_name(t);
  const auto slash = n.find('/');
  if (slash != std::string::npos) n.insert(slash, "/msg");
  return n;
}

MessageType message_type(const Message& m) {
  switch (m.index()) {
    case 0: return MessageType::laser_scan;
    case 1: return MessageType::odometry;
    case 2: return MessageType::tf;
    default: return MessageType::imu;
  }
}

std::vector<std::uint8_t> to_cdr(const Message& m) {
  // Serialised into zeroed memory, so that CDR's alignment padding is zeros and
  // a message always gives the same bytes: Fast-CDR's own growing buffer leaves
  // the padding uninitialised (bag_convert's bags differed from run to run).
  std::vector<char> bytes(4096);
  while (true) {
    std::fill(bytes.begin(), bytes.end(), 0);
    eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
    Cdr c(buffer, Cdr::LITTLE_ENDIANNESS, Cdr::DDS_CDR);
    try {
      c.serialize_encapsulation();
      std::visit([&](const auto& msg) { put(c, msg); }, m);
    } catch (const eprosima::fastcdr::exception::NotEnoughMemoryException&) {
      bytes.resize(bytes.size() * 2);
      continue;
    }
    const auto* p = reinterpret_cast<const std::uint8_t*>(bytes.data());
    return std::vector<std::uint8_t>(p, p + c.getSerializedDataLength());
  }
}

Message from_cdr(MessageType type, const std::uint8_t* data, std::size_t size, const std::string& where) {
  if (type == MessageType::other) fail(where, "not a message type this reader decodes");
  if (size < 4) fail(where, "CDR data of " + std::to_string(size) + " bytes is shorter than its 4-byte header");
  // Only the two plain CDR encapsulations (big/little endian, no parameter list) are ROS 2's.
  if (data[0] != 0 || data[1] > 1)
    fail(where, "unsupported CDR encapsulation " + std::to_string(data[0]) + "," + std::to_string(data[1]) +
                    " (expected 0,1: little-endian plain CDR)");
  std::vector<char> copy(data, data + size);  // Fast-CDR reads through a non-const buffer
  eprosima::fastcdr::FastBuffer buffer(copy.data(), copy.size());
  Cdr c(buffer, Cdr::DEFAULT_ENDIAN, Cdr::DDS_CDR);
  Message m;
  try {
    c.read_encapsulation();
    switch (type) {
      case MessageType::laser_scan: get(c, m.emplace<LaserScan>()); break;
      case MessageType::odometry: get(c, m.emplace<Odometry>()); break;
      case MessageType::tf: get(c, m.emplace<TFMessage>(), size); break;
      case MessageType::imu: get(c, m.emplace<Imu>()); break;
      case MessageType::other: break;
    }
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    fail(where, std::string("truncated or corrupt CDR data (") + e.what() + ")");
  }
  // Serializers may pad the end to the largest alignment; more than that is not this type.
  const std::size_t used = c.getSerializedDataLength();
  if (size - used >= 8)
    fail(where, std::to_string(size - used) + " bytes left over after decoding " + ros2_type_name(type) +
                    " (a different message type?)");
  return m;
}

double yaw_of(const Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

Quaternion quaternion_from_yaw(double yaw) {
  Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

}  // namespace slam::io::ros
