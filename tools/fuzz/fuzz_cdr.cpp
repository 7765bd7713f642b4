// libFuzzer target: the CDR decoding of ROS 2 bag messages (ros::from_cdr) on
// arbitrary bytes. The first byte picks the message type. Only InputError may
// escape; a blob that decodes must encode and decode again to the same bytes.
#include <cstdint>
#include <cstdlib>

#include "slam/io/error.hpp"
#include "slam/io/ros_messages.hpp"

namespace ros = slam::io::ros;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const ros::MessageType types[] = {ros::MessageType::laser_scan, ros::MessageType::odometry,
                                           ros::MessageType::tf, ros::MessageType::imu};
  const ros::MessageType type = types[data[0] % 4];
  try {
    const ros::Message m = ros::from_cdr(type, data + 1, size - 1, "fuzz.db3");
    if (ros::message_type(m) != type) std::abort();
    const auto bytes = ros::to_cdr(m);
    const auto again = ros::to_cdr(ros::from_cdr(type, bytes.data(), bytes.size(), "re-encoded"));
    if (again != bytes) std::abort();
  } catch (const slam::io::InputError&) {
  }
  return 0;
}
