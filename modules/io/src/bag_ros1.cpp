// ROS 1 bags through Debian's rosbag_storage (the official reader: chunk
// index, BZ2/LZ4 chunks). Its messages are converted to the plain structs of
// ros_messages.hpp right here, so no ROS 1 header leaves this file.
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "bag_backends.hpp"
#include "slam/io/error.hpp"

namespace slam::io::detail {
namespace {

namespace fs = std::filesystem;

// --- ROS 1 message <-> plain struct -------------------------------------------------

ros::Header plain(const std_msgs::Header& h) {
  ros::Header out;
  out.seq = h.seq;
  out.stamp.sec = static_cast<std::int32_t>(h.stamp.sec);
  out.stamp.nanosec = h.stamp.nsec;
  out.frame_id = h.frame_id;
  return out;
}
std_msgs::Header ros1(const ros::Header& h) {
  std_msgs::Header out;
  out.seq = h.seq;
  out.stamp.sec = static_cast<std::uint32_t>(h.stamp.sec);
  out.stamp.nsec = h.stamp.nanosec;
  out.frame_id = h.frame_id;
  return out;
}
template <class V>
ros::Vector3 plain_vector(const V& v) {
  return {v.x, v.y, v.z};
}
template <class V>
void ros1_vector(const ros::Vector3& v, V& out) {
  out.x = v.x;
  out.y = v.y;
  out.z = v.z;
}
ros::Quaternion plain(const geometry_msgs::Quaternion& q) { return {q.x, q.y, q.z, q.w}; }
geometry_msgs::Quaternion ros1(const ros::Quaternion& q) {
  geometry_msgs::Quaternion out;
  out.x = q.x;
  out.y = q.y;
  out.z = q.z;
  out.w = q.w;
  return out;
}
template <class A, std::size_t N>
void copy_array(const A& from, double (&to)[N]) {
  std::copy(from.begin(), from.end(), to);
}
template <class A, std::size_t N>
void copy_array(const double (&from)[N], A& to) {
  std::copy(from, from + N, to.begin());
}

ros::LaserScan plain(const sensor_msgs::LaserScan& m) {
  ros::LaserScan s;
  s.header = plain(m.header);
  s.angle_min = m.angle_min;
  s.angle_max = m.angle_max;
  s.angle_increment = m.angle_increment;
  s.time_increment = m.time_increment;
  s.scan_time = m.scan_time;
  s.range_min = m.range_min;
  s.range_max = m.range_max;
  s.ranges = m.ranges;
  s.intensities = m.intensities;
  return s;
}
sensor_msgs::LaserScan ros1(const ros::LaserScan& s) {
  sensor_msgs::LaserScan m;
  m.header = ros1(s.header);
  m.angle_min = s.angle_min;
  m.angle_max = s.angle_max;
  m.angle_increment = s.angle_increment;
  m.time_increment = s.time_increment;
  m.scan_time = s.scan_time;
  m.range_min = s.range_min;
  m.range_max = s.range_max;
  m.ranges = s.ranges;
  m.intensities = s.intensities;
  return m;
}

ros::Odometry plain(const nav_msgs::Odometry& m) {
  ros::Odometry o;
  o.header = plain(m.header);
  o.child_frame_id = m.child_frame_id;
  o.pose.position = plain_vector(m.pose.pose.position);
  o.pose.orientation = plain(m.pose.pose.orientation);
  copy_array(m.pose.covariance, o.pose_covariance);
  o.twist.linear = plain_vector(m.twist.twist.linear);
  o.twist.angular = plain_vector(m.twist.twist.angular);
  copy_array(m.twist.covariance, o.twist_covariance);
  return o;
}
nav_msgs::Odometry ros1(const ros::Odometry& o) {
  nav_msgs::Odometry m;
  m.header = ros1(o.header);
  m.child_frame_id = o.child_frame_id;
  ros1_vector(o.pose.position, m.pose.pose.position);
  m.pose.pose.orientation = ros1(o.pose.orientation);
  copy_array(o.pose_covariance, m.pose.covariance);
  ros1_vector(o.twist.linear, m.twist.twist.linear);
  ros1_vector(o.twist.angular, m.twist.twist.angular);
  copy_array(o.twist_covariance, m.twist.covariance);
  return m;
}

ros::TFMessage plain(const tf2_msgs::TFMessage& m) {
  ros::TFMessage out;
  for (const auto& t : m.transforms) {
    ros::TransformStamped p;
    p.header = plain(t.header);
    p.child_frame_id = t.child_frame_id;
    p.translation = plain_vector(t.transform.translation);
    p.rotation = plain(t.transform.rotation);
    out.transforms.push_back(std::move(p));
  }
  return out;
}
tf2_msgs::TFMessage ros1(const ros::TFMessage& m) {
  tf2_msgs::TFMessage out;
  for (const auto& p : m.transforms) {
    geometry_msgs::TransformStamped t;
    t.header = ros1(p.header);
    t.child_frame_id = p.child_frame_id;
    ros1_vector(p.translation, t.transform.translation);
    t.transform.rotation = ros1(p.rotation);
    out.transforms.push_back(std::move(t));
  }
  return out;
}

ros::Imu plain(const sensor_msgs::Imu& m) {
  ros::Imu i;
  i.header = plain(m.header);
  i.orientation = plain(m.orientation);
  copy_array(m.orientation_covariance, i.orientation_covariance);
  i.angular_velocity = plain_vector(m.angular_velocity);
  copy_array(m.angular_velocity_covariance, i.angular_velocity_covariance);
  i.linear_acceleration = plain_vector(m.linear_acceleration);
  copy_array(m.linear_acceleration_covariance, i.linear_acceleration_covariance);
  return i;
}
sensor_msgs::Imu ros1(const ros::Imu& i) {
  sensor_msgs::Imu m;
  m.header = ros1(i.header);
  m.orientation = ros1(i.orientation);
  copy_array(i.orientation_covariance, m.orientation_covariance);
  ros1_vector(i.angular_velocity, m.angular_velocity);
  copy_array(i.angular_velocity_covariance, m.angular_velocity_covariance);
  ros1_vector(i.linear_acceleration, m.linear_acceleration);
  copy_array(i.linear_acceleration_covariance, m.linear_acceleration_covariance);
  return m;
}

// --- record structure ----------------------------------------------------------
//
// rosbag_storage trusts the lengths and positions in the file: a record header
// that declares 4 GiB is allocated before it is read, a chunk's declared size
// is allocated to decompress into, and the index may point anywhere (found by
// tools/fuzz/fuzz_bag). So the records are walked first, reading lengths and
// headers only (format 2.0: <header_len><header><data_len><data>), and a bag
// whose lengths, positions or counts do not add up is refused before
// rosbag_storage opens it.

constexpr std::uint32_t kMaxRecordHeader = 1u << 20;  // rosbag's own headers are < 1 KiB
// A chunk's declared uncompressed size: rosbag writes 768 KiB chunks; more than
// this floor must be backed by its compressed bytes.
constexpr std::uint64_t kChunkSizeFloor = 64ull << 20;
constexpr std::uint64_t kMaxChunkRatio = 1000;

enum Op : std::uint8_t { kMessage = 2, kBagHeader = 3, kIndexData = 4, kChunk = 5, kChunkInfo = 6, kConnection = 7 };

class RecordWalk {
 public:
  explicit RecordWalk(std::string path) : path_(std::move(path)), in_(path_, std::ios::binary) {
    if (!in_) fail(path_, std::string("cannot open: ") + std::strerror(errno));
    size_ = static_cast<std::uint64_t>(fs::file_size(path_));
  }

  void check() {
    std::uint64_t pos = 13;  // after "#ROSBAG V2.0\n"
    Fields bag = record(pos, size_, "the bag header");
    if (op(bag, pos) != kBagHeader) corrupt(pos, "the first record is not the bag header");
    const std::uint64_t index_pos = u64(bag, "index_pos", pos);
    if (index_pos == 0) return;  // unindexed: rosbag_storage says so, with the remedy
    const std::uint64_t conn_count = u32(bag, "conn_count", pos), chunk_count = u32(bag, "chunk_count", pos);
    pos = next_;
    Chunks chunk;
    std::uint64_t connections = 0, chunk_infos = 0;
    bool index_seen = false;
    while (pos < size_) {
      if (pos == index_pos) index_seen = true;
      Fields f = record(pos, size_, "a record");
      const std::uint64_t data = data_pos_, end = next_;
      switch (op(f, pos)) {
        case kChunk: check_chunk(f, pos, data, end, chunk); break;
        case kIndexData: check_index_data(f, pos, data, end, chunk); break;
        case kChunkInfo: {
          ++chunk_infos;
          if (!chunk.starts.count(u64(f, "chunk_pos", pos))) corrupt(pos, "chunk info points at no chunk");
          if (end - data != 8 * std::uint64_t{u32(f, "count", pos)}) corrupt(pos, "chunk info of the wrong size");
          break;
        }
        case kConnection: ++connections; break;
        default: corrupt(pos, "a top-level record of op " + std::to_string(op(f, pos)));
      }
      pos = end;
    }
    index_seen = index_seen || pos == index_pos;  // a bag of no messages: the index is empty, at the end
    if (!index_seen) corrupt(index_pos, "the bag header's index position is not a record");
    if (connections != conn_count || chunk_infos != chunk_count)
      corrupt(index_pos, "the bag header counts " + std::to_string(conn_count) + " connections and " +
                             std::to_string(chunk_count) + " chunks; the index has " + std::to_string(connections) +
                             " and " + std::to_string(chunk_infos));
  }

 private:
  using Fields = std::map<std::string, std::string>;

  /// What check() keeps of the chunks seen so far.
  struct Chunks {
    std::set<std::uint64_t> starts;
    std::uint64_t size = 0;              // the last chunk's uncompressed size
    std::set<std::uint64_t> records;     // record offsets inside the last uncompressed chunk
    bool plain = false;                  // the last chunk is uncompressed
  };

  void check_chunk(const Fields& f, std::uint64_t pos, std::uint64_t data, std::uint64_t end, Chunks& c) {
    c.starts.insert(pos);
    c.size = u32(f, "size", pos);
    const std::string compression = text(f, "compression", pos);
    const std::uint64_t stored = end - data;
    c.plain = compression == "none";
    if (c.plain && c.size != stored)
      corrupt(pos, "an uncompressed chunk declares " + std::to_string(c.size) + " bytes and holds " +
                       std::to_string(stored));
    if (!c.plain && c.size > std::max(kChunkSizeFloor, kMaxChunkRatio * stored))
      corrupt(pos, "a " + compression + " chunk of " + std::to_string(stored) + " bytes declares " +
                       std::to_string(c.size) + " bytes uncompressed");
    c.records.clear();
    if (!c.plain) return;
    for (std::uint64_t inner = data; inner < end; inner = next_) {
      c.records.insert(inner - data);
      const Fields g = record(inner, end, "a record inside a chunk");
      const std::uint8_t o = op(g, inner);
      if (o != kMessage && o != kConnection) corrupt(inner, "a chunk holds a record of op " + std::to_string(o));
    }
  }

  void check_index_data(const Fields& f, std::uint64_t pos, std::uint64_t data, std::uint64_t end, const Chunks& c) {
    const std::uint64_t count = u32(f, "count", pos);
    if (c.starts.empty()) corrupt(pos, "index data before any chunk");
    if (end - data != 12 * count)
      corrupt(pos, "index data for " + std::to_string(count) + " messages holds " + std::to_string(end - data) +
                       " bytes");
    for (std::uint64_t k = 0; k < count; ++k) {
      const std::uint64_t offset = read_u32(data + 12 * k + 8);
      const bool ok = c.plain ? c.records.count(offset) > 0 : offset + 8 <= c.size;
      if (!ok) corrupt(pos, "index entry " + std::to_string(k) + " points outside its chunk's records");
    }
  }

  [[noreturn]] void corrupt(std::uint64_t pos, const std::string& what) const {
    fail(path_, "not a readable ROS 1 bag (truncated or corrupt?): record at byte " + std::to_string(pos) + ": " + what);
  }
  std::string read(std::uint64_t pos, std::uint64_t n) {
    std::string out(n, '\0');
    in_.seekg(static_cast<std::streamoff>(pos));
    in_.read(out.data(), static_cast<std::streamsize>(n));
    if (static_cast<std::uint64_t>(in_.gcount()) != n) corrupt(pos, "cannot read " + std::to_string(n) + " bytes");
    return out;
  }
  std::uint32_t read_u32(std::uint64_t pos) {
    const std::string b = read(pos, 4);
    std::uint32_t v = 0;
    std::memcpy(&v, b.data(), 4);  // little-endian, as the format and every ROS host
    return v;
  }
  // Reads the record at `pos`, which must end by `limit`; sets data_pos_ and next_.
  Fields record(std::uint64_t pos, std::uint64_t limit, const char* what) {
    if (pos + 4 > limit) corrupt(pos, std::string(what) + " is cut off");
    const std::uint64_t header_len = read_u32(pos);
    if (header_len > kMaxRecordHeader) corrupt(pos, std::string(what) + " declares a header of " +
                                                         std::to_string(header_len) + " bytes");
    if (pos + 8 + header_len > limit) corrupt(pos, std::string(what) + "'s header runs past its end");
    const std::string header = read(pos + 4, header_len);
    data_pos_ = pos + 8 + header_len;
    const std::uint64_t data_len = read_u32(pos + 4 + header_len);
    if (data_pos_ + data_len > limit)
      corrupt(pos, std::string(what) + " declares " + std::to_string(data_len) + " bytes of data, " +
                       std::to_string(limit - data_pos_) + " are left");
    next_ = data_pos_ + data_len;
    Fields fields;
    for (std::size_t at = 0; at < header.size();) {
      std::uint32_t n = 0;
      if (header.size() - at < 4) corrupt(pos, "a header field is cut off");
      std::memcpy(&n, header.data() + at, 4);
      at += 4;
      if (n > header.size() - at) corrupt(pos, "a header field runs past the header");
      const std::string field = header.substr(at, n);
      at += n;
      const auto eq = field.find('=');
      if (eq == std::string::npos) corrupt(pos, "a header field without '='");
      fields[field.substr(0, eq)] = field.substr(eq + 1);
    }
    return fields;
  }
  const std::string& value(const Fields& f, const char* name, std::size_t size, std::uint64_t pos) const {
    const auto it = f.find(name);
    if (it == f.end()) corrupt(pos, std::string("no '") + name + "' field");
    if (size && it->second.size() != size) corrupt(pos, std::string("field '") + name + "' of the wrong size");
    return it->second;
  }
  std::uint8_t op(const Fields& f, std::uint64_t pos) const {
    return static_cast<std::uint8_t>(value(f, "op", 1, pos)[0]);
  }
  std::uint32_t u32(const Fields& f, const char* name, std::uint64_t pos) const {
    std::uint32_t v = 0;
    std::memcpy(&v, value(f, name, 4, pos).data(), 4);
    return v;
  }
  std::uint64_t u64(const Fields& f, const char* name, std::uint64_t pos) const {
    std::uint64_t v = 0;
    std::memcpy(&v, value(f, name, 8, pos).data(), 8);
    return v;
  }
  const std::string& text(const Fields& f, const char* name, std::uint64_t pos) const {
    return value(f, name, 0, pos);
  }

  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0, data_pos_ = 0, next_ = 0;
};

// --- reader ----------------------------------------------------------------------

class Ros1Reader : public BagReader {
 public:
  explicit Ros1Reader(std::string path) : path_(std::move(path)) {
    RecordWalk(path_).check();
    try {
      bag_.open(path_, rosbag::bagmode::Read);
      rosbag::View all(bag_);
      std::map<std::string, std::size_t> index;
      for (const auto* c : all.getConnections()) {
        if (index.count(c->topic)) {
          if (topics_[index[c->topic]].type != c->datatype)
            warnings_.push_back(fs::path(path_).filename().string() + ": topic " + c->topic + " has connections of " +
                                "two types (" + topics_[index[c->topic]].type + ", " + c->datatype +
                                "); reading it as the first");
          continue;
        }
        index[c->topic] = topics_.size();
        topics_.push_back({c->topic, c->datatype, 0});
      }
      for (auto& t : topics_) t.messages = rosbag::View(bag_, rosbag::TopicQuery(t.name)).size();
    } catch (const rosbag::BagUnindexedException&) {
      fail(path_,
           "the bag has no index: its recorder did not close it (a crashed or killed `rosbag record` leaves it so, "
           "often named .bag.active); `rosbag reindex` repairs it");
    } catch (const rosbag::BagException& e) {
      fail(path_, std::string("not a readable ROS 1 bag (truncated or corrupt?): ") + e.what());
    }
  }

  std::string kind() const override {
    return "ROS 1 bag (format " + std::to_string(bag_.getMajorVersion()) + "." +
           std::to_string(bag_.getMinorVersion()) + ")";
  }
  const std::string& path() const override { return path_; }
  const std::vector<BagTopic>& topics() const override { return topics_; }
  const std::vector<std::string>& warnings() const override { return warnings_; }

  void read(const std::vector<std::string>& names, const std::function<void(const BagMessage&)>& sink) override {
    if (names.empty()) return;
    std::map<std::string, const BagTopic*> wanted;
    for (const auto& n : names)
      for (const auto& t : topics_)
        if (t.name == n) wanted[n] = &t;
    std::map<std::string, std::uint64_t> count;
    std::string topic_now;
    try {
      rosbag::View view(bag_, rosbag::TopicQuery(names));
      BagMessage out;
      for (const rosbag::MessageInstance& m : view) {
        topic_now = m.getTopic();
        const auto it = wanted.find(topic_now);
        if (it == wanted.end()) continue;
        const std::uint64_t k = ++count[topic_now];
        out.topic = it->second;
        out.receive_ns = static_cast<std::int64_t>(m.getTime().toNSec());
        switch (ros::message_type(m.getDataType())) {
          case ros::MessageType::laser_scan: out.message = plain(*instance<sensor_msgs::LaserScan>(m, k)); break;
          case ros::MessageType::odometry: out.message = plain(*instance<nav_msgs::Odometry>(m, k)); break;
          case ros::MessageType::tf: out.message = plain(*instance<tf2_msgs::TFMessage>(m, k)); break;
          case ros::MessageType::imu: out.message = plain(*instance<sensor_msgs::Imu>(m, k)); break;
          case ros::MessageType::other:
            fail(path_, "topic " + topic_now + ": type " + m.getDataType() + " is not one this reader decodes");
        }
        sink(out);
      }
    } catch (const rosbag::BagException& e) {
      fail(path_, "truncated or corrupt data while reading topic " + topic_now + " (message " +
                      std::to_string(count[topic_now] + 1) + "): " + e.what());
    } catch (const ::ros::Exception& e) {
      fail(path_, "message " + std::to_string(count[topic_now]) + " on topic " + topic_now +
                      " does not decode (truncated or corrupt?): " + e.what());
    }
  }

 private:
  template <class T>
  boost::shared_ptr<T> instance(const rosbag::MessageInstance& m, std::uint64_t k) const {
    auto p = m.instantiate<T>();
    if (!p)
      fail(path_, "topic " + m.getTopic() + " message " + std::to_string(k) + ": " + m.getDataType() +
                      " with definition checksum " + m.getMD5Sum() + ", not the standard one (" +
                      ::ros::message_traits::MD5Sum<T>::value() + ")");
    return p;
  }

  std::string path_;
  rosbag::Bag bag_;
  std::vector<BagTopic> topics_;
  std::vector<std::string> warnings_;
};

// --- writer ----------------------------------------------------------------------

class Ros1Writer : public BagWriter {
 public:
  explicit Ros1Writer(std::string path) : path_(std::move(path)), tmp_(path_ + ".partial") {
    try {
      bag_.open(tmp_, rosbag::bagmode::Write);
    } catch (const rosbag::BagException& e) {
      fail(path_, std::string("cannot create: ") + e.what());
    }
  }
  ~Ros1Writer() override {
    if (!closed_) {
      bag_.close();
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }

  void write(const std::string& topic, std::int64_t receive_ns, const ros::Message& message) override {
    ::ros::Time t;
    t.fromNSec(static_cast<std::uint64_t>(std::max<std::int64_t>(receive_ns, 0)));
    std::visit([&](const auto& m) { bag_.write(topic, t, ros1(m)); }, message);
  }

  void close() override {
    bag_.close();
    fs::rename(tmp_, path_);
    closed_ = true;
  }

 private:
  std::string path_, tmp_;
  rosbag::Bag bag_;
  bool closed_ = false;
};

}  // namespace

std::unique_ptr<BagReader> open_ros1_bag(const std::string& path) { return std::make_unique<Ros1Reader>(path); }
std::unique_ptr<BagWriter> create_ros1_bag(const std::string& path) { return std::make_unique<Ros1Writer>(path); }

}  // namespace slam::io::detail
