#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "slam/io/ros_messages.hpp"

// ROS bags as topics of decoded messages, whatever the container:
//  - ROS 1 bags (`.bag`, format 2.0) through Debian's rosbag_storage library;
//  - ROS 2 bags in rosbag2's sqlite3 storage: a folder with metadata.yaml and
//    its .db3 files, the metadata.yaml itself, or one .db3 (CDR messages).
// The ROS headers stay inside the .cpp files.
namespace slam::io {

struct BagTopic {
  std::string name;
  std::string type;  ///< as the bag spells it ("sensor_msgs/LaserScan" or "sensor_msgs/msg/LaserScan")
  std::uint64_t messages = 0;
};

struct BagMessage {
  const BagTopic* topic = nullptr;
  std::int64_t receive_ns = 0;  ///< the recorder's receive time (ROS 1 bag time; rosbag2 `timestamp`)
  ros::Message message;
};

class BagReader {
 public:
  /// Opens a bag of either kind; throws InputError "<file>: ..." for a missing,
  /// unreadable, unindexed (a recorder that did not close it), truncated or
  /// otherwise corrupt bag, and for storage this reader does not have (MCAP,
  /// compressed rosbag2 files).
  static std::unique_ptr<BagReader> open(const std::string& path);
  virtual ~BagReader() = default;

  /// What was opened, for messages: "ROS 1 bag", "ROS 2 bag (sqlite3, 1 file)".
  virtual std::string kind() const = 0;
  /// The file named in error messages.
  virtual const std::string& path() const = 0;
  /// Every topic, with its type and message count.
  virtual const std::vector<BagTopic>& topics() const = 0;
  /// Anomalies the reader tolerated (e.g. a .db3 without its metadata.yaml).
  virtual const std::vector<std::string>& warnings() const = 0;
  /// Decodes the messages of `topic_names` (topics of the types in
  /// ros_messages.hpp) in receive-time order and hands each to `sink`.
  /// Throws InputError naming the file, topic and message for one that does
  /// not decode.
  virtual void read(const std::vector<std::string>& topic_names,
                    const std::function<void(const BagMessage&)>& sink) = 0;
};

enum class BagFormat { ros1, ros2 };

/// Writes a bag of either kind: ROS 1 through rosbag_storage (uncompressed
/// chunks), ROS 2 as a rosbag2 sqlite3 folder (`<dir>/<dir name>_0.db3` plus
/// metadata.yaml, what `ros2 bag record` makes). The output appears only on
/// close(): until then it is written under a temporary name, so a failure
/// leaves nothing half-written.
class BagWriter {
 public:
  static std::unique_ptr<BagWriter> create(const std::string& path, BagFormat format);
  virtual ~BagWriter() = default;
  /// Writes one message on `topic` (created on first use with the message's type).
  virtual void write(const std::string& topic, std::int64_t receive_ns, const ros::Message& message) = 0;
  /// Finishes the bag (ROS 1: index; ROS 2: metadata.yaml) and moves it into place.
  virtual void close() = 0;
};

}  // namespace slam::io
