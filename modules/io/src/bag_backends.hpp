#pragma once
// The bag containers behind BagReader / BagWriter (internal to slam_io).
#include <memory>
#include <string>

#include "slam/io/bag_file.hpp"

namespace slam::io::detail {

std::unique_ptr<BagReader> open_ros1_bag(const std::string& path);
std::unique_ptr<BagWriter> create_ros1_bag(const std::string& path);

/// `path`: a rosbag2 folder, its metadata.yaml, or one .db3 file.
std::unique_ptr<BagReader> open_ros2_bag(const std::string& path);
std::unique_ptr<BagWriter> create_ros2_bag(const std::string& folder);

/// Why an MCAP bag is not read here, and what to do about it.
inline const char* mcap_hint() {
  return "this program reads ROS 1 bags and rosbag2's sqlite3 storage (no maintained C++ MCAP reader is packaged "
         "for Debian 12); convert it with tools/mcap2db3/mcap2db3.py or `ros2 bag convert` (storage_id sqlite3)";
}

/// "a, b and c" style list of the bag's topics with their types, for errors.
std::string describe_topics(const std::vector<BagTopic>& topics);

}  // namespace slam::io::detail
