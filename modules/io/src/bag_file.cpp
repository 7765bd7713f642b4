#include "slam/io/bag_file.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

#include "bag_backends.hpp"
#include "slam/io/error.hpp"

namespace slam::io {

namespace fs = std::filesystem;

std::unique_ptr<BagReader> BagReader::open(const std::string& path) {
  std::error_code ec;
  if (path.empty()) fail("(no path)", "no bag given (set input.path)");
  if (!fs::exists(path, ec)) fail(path, "not found");
  const fs::path p(path);
  if (fs::is_directory(p, ec) || p.extension() == ".yaml") return detail::open_ros2_bag(path);
  if (p.extension() == ".mcap")
    fail(path, std::string("MCAP storage: ") + detail::mcap_hint());
  // Otherwise by content: the extension of a crashed recorder's file (.bag.active) is no guide.
  char magic[16] = {};
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
  in.read(magic, sizeof magic);
  const std::size_t got = static_cast<std::size_t>(in.gcount());
  if (got == 0) fail(path, "empty file (0 bytes)");
  if (got >= 13 && std::memcmp(magic, "#ROSBAG V2.0\n", 13) == 0) return detail::open_ros1_bag(path);
  if (got >= 9 && std::memcmp(magic, "#ROSBAG V", 9) == 0)
    fail(path, "ROS 1 bag of an old format (" + std::string(magic, 12) + "); `rosbag fix` upgrades it to 2.0");
  if (got >= 16 && std::memcmp(magic, "SQLite format 3\0", 16) == 0) return detail::open_ros2_bag(path);
  if (got >= 5 && std::memcmp(magic, "\x89MCAP", 5) == 0)
    fail(path, std::string("MCAP file: ") + detail::mcap_hint());
  fail(path, "not a ROS bag: neither a ROS 1 bag (#ROSBAG V2.0) nor a rosbag2 .db3, folder or metadata.yaml");
}

std::unique_ptr<BagWriter> BagWriter::create(const std::string& path, BagFormat format) {
  return format == BagFormat::ros1 ? detail::create_ros1_bag(path) : detail::create_ros2_bag(path);
}

namespace detail {

std::string describe_topics(const std::vector<BagTopic>& topics) {
  if (topics.empty()) return "the bag has no topics";
  std::string s = "the bag's topics:";
  for (const auto& t : topics) s += " " + t.name + " (" + t.type + ", " + std::to_string(t.messages) + " messages);";
  s.pop_back();
  return s;
}

}  // namespace detail
}  // namespace slam::io
