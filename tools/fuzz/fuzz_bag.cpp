// libFuzzer target: slam::io::BagReader on a file made from the input — a ROS 1
// bag (rosbag_storage) or a rosbag2 .db3 (sqlite3 + Fast-CDR), told apart by
// content as slam_app does. Only InputError may escape (rosbag's and ROS's own
// exceptions must be turned into it); every message handed over must belong to
// a listed topic.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_files.hpp"
#include "slam/io/bag_file.hpp"
#include "slam/io/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = slam::fuzz::input_file("bag", ".bag");
  slam::fuzz::write_input(path, data, size);
  try {
    const auto bag = slam::io::BagReader::open(path);
    std::vector<std::string> decodable;
    for (const auto& t : bag->topics())
      if (slam::io::ros::message_type(t.type) != slam::io::ros::MessageType::other) decodable.push_back(t.name);
    bag->read(decodable, [&](const slam::io::BagMessage& m) {
      if (m.topic == nullptr) std::abort();
      bool listed = false;
      for (const auto& t : bag->topics()) listed = listed || &t == m.topic;
      if (!listed) std::abort();
    });
  } catch (const slam::io::InputError&) {
  }
  return 0;
}
