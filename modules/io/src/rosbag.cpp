#include "slam/io/rosbag.hpp"

#include <mrpt/math/CQuaternion.h>
#include <mrpt/poses/CPose3D.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "bag_backends.hpp"
#include "slam/io/bag_file.hpp"
#include "slam/io/error.hpp"
#include "stamp_order.hpp"

namespace slam::io {
namespace {

namespace fs = std::filesystem;
using mrpt::poses::CPose3D;
using ros::MessageType;

constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

CPose3D to_pose(const ros::Vector3& t, const ros::Quaternion& q) {
  const double norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  if (!(norm > 1e-9) || !std::isfinite(norm)) return CPose3D(t.x, t.y, t.z, 0, 0, 0);
  const mrpt::math::CQuaternionDouble mq(q.w / norm, q.x / norm, q.y / norm, q.z / norm);
  return CPose3D(mq, t.x, t.y, t.z);
}

// A transform edge parent -> child as the bag states it.
struct Edge {
  std::string parent;
  CPose3D pose;
  bool varies = false;  // dynamic tf: a later sample differs from the first
};

// Picks the topic for one role (see RosbagOptions).
class TopicChooser {
 public:
  TopicChooser(const BagReader& bag, std::vector<std::string>& warnings) : bag_(bag), warnings_(warnings) {}

  // "" when the bag has none and the role is optional.
  std::string choose(const char* key, const std::string& wanted, const std::string& default_name, MessageType type,
                     bool required) {
    const auto& topics = bag_.topics();
    const auto it = std::find_if(topics.begin(), topics.end(), [&](const BagTopic& t) { return t.name == wanted; });
    const std::string type_name = ros::ros1_type_name(type);
    if (it != topics.end()) {
      if (ros::message_type(it->type) != type)
        fail(bag_.path(), "topic " + wanted + " is " + it->type + ", expected " + type_name + " ([rosbag] " + key +
                              "); " + detail::describe_topics(topics));
      taken_.push_back(wanted);
      return wanted;
    }
    if (wanted != default_name)
      fail(bag_.path(), "no topic " + wanted + " ([rosbag] " + key + "); " + detail::describe_topics(topics));
    std::vector<std::string> candidates;
    for (const auto& t : topics)
      if (ros::message_type(t.type) == type && std::find(taken_.begin(), taken_.end(), t.name) == taken_.end() &&
          t.name != reserved_)
        candidates.push_back(t.name);
    if (candidates.size() > 1) {
      std::string list;
      for (const auto& c : candidates) list += (list.empty() ? "" : ", ") + c;
      fail(bag_.path(), "no topic " + wanted + " and " + std::to_string(candidates.size()) + " " + type_name +
                            " topics (" + list + "): choose one with [rosbag] " + key + "; " +
                            detail::describe_topics(topics));
    }
    if (candidates.empty()) {
      if (required)
        fail(bag_.path(), "no " + type_name + " topic (looked for " + wanted + "); " + detail::describe_topics(topics));
      return "";
    }
    warnings_.push_back(file() + ": no topic " + wanted + "; using " + candidates[0] + ", the only " + type_name +
                        " topic ([rosbag] " + key + ")");
    taken_.push_back(candidates[0]);
    return candidates[0];
  }

  // A name that by-type picking must not take (the tf topic's default while choosing the static one).
  void reserve(const std::string& name) { reserved_ = name; }
  std::string file() const { return fs::path(bag_.path()).filename().string(); }

 private:
  const BagReader& bag_;
  std::vector<std::string>& warnings_;
  std::vector<std::string> taken_;
  std::string reserved_;
};

using detail::StampOrder;

class Loader {
 public:
  explicit Loader(const RosbagOptions& o) : o_(o), bag_(BagReader::open(o.path)), choose_(*bag_, warnings_) {
    log_.source = o.path;
    for (const auto& w : bag_->warnings()) warnings_.push_back(w);
  }

  SensorLog run() {
    const auto& topics = bag_->topics();
    std::uint64_t total = 0;
    for (const auto& t : topics) total += t.messages;
    if (total == 0)
      fail(bag_->path(), "empty bag: no messages (" + bag_->kind() + "; " + detail::describe_topics(topics) + ")");
    if (o_.odometry != "odom" && o_.odometry != "tf")
      fail(bag_->path(), "[rosbag] odometry must be 'odom' or 'tf', not '" + o_.odometry + "'");
    if (o_.order != "receive" && o_.order != "seq")
      fail(bag_->path(), "[rosbag] order must be 'receive' or 'seq', not '" + o_.order + "'");
    if (o_.lidar_mount != "tf" && o_.lidar_mount != "robot")
      fail(bag_->path(), "[rosbag] lidar_mount must be 'tf' or 'robot', not '" + o_.lidar_mount + "'");
    const RosbagOptions defaults;
    scan_topic_ = choose_.choose("scan_topic", o_.scan_topic, defaults.scan_topic, MessageType::laser_scan, true);
    if (o_.odometry == "odom")
      odom_topic_ = choose_.choose("odom_topic", o_.odom_topic, defaults.odom_topic, MessageType::odometry, false);
    choose_.reserve(o_.tf_topic);
    static_topic_ =
        choose_.choose("tf_static_topic", o_.tf_static_topic, defaults.tf_static_topic, MessageType::tf, false);
    choose_.reserve("");
    tf_topic_ = choose_.choose("tf_topic", o_.tf_topic, defaults.tf_topic, MessageType::tf, false);
    if (o_.imu) imu_topic_ = choose_.choose("imu_topic", o_.imu_topic, defaults.imu_topic, MessageType::imu, false);
    if (count(scan_topic_) == 0) fail(bag_->path(), "topic " + scan_topic_ + " has no messages");
    tf_odometry_ = odom_topic_.empty() || count(odom_topic_) == 0;
    if (tf_odometry_ && o_.odometry == "odom" && !tf_topic_.empty())
      warnings_.push_back(choose_.file() + ": no nav_msgs/Odometry messages; odometry from the transforms on " +
                          tf_topic_);
    if (tf_odometry_ && (tf_topic_.empty() || count(tf_topic_) == 0))
      fail(bag_->path(), "no odometry: no nav_msgs/Odometry topic and no tf2_msgs/TFMessage topic; " +
                             detail::describe_topics(topics));
    base_ = o_.base_frame.empty() ? (tf_odometry_ ? "base_link" : "") : strip(o_.base_frame);

    std::vector<std::string> wanted;
    for (const auto* t : {&scan_topic_, &odom_topic_, &static_topic_, &tf_topic_, &imu_topic_})
      if (!t->empty()) wanted.push_back(*t);
    bag_->read(wanted, [&](const BagMessage& m) { take(m); });

    if (base_.empty()) base_ = "base_link";
    build_scans();
    build_odometry();
    build_imu();
    finish_warnings();
    log_.warnings = std::move(warnings_);
    return std::move(log_);
  }

 private:
  std::uint64_t count(const std::string& topic) const {
    for (const auto& t : bag_->topics())
      if (t.name == topic) return t.messages;
    return 0;
  }

  // The header stamp; the receive time where a driver left it zero.
  double stamp(const ros::Header& h, std::int64_t receive_ns) {
    if (h.stamp.sec == 0 && h.stamp.nanosec == 0) {
      ++zero_stamps_;
      return 1e-9 * static_cast<double>(receive_ns);
    }
    return h.stamp.seconds();
  }

  void take(const BagMessage& m) {
    const std::string& topic = m.topic->name;
    if (topic == scan_topic_) {
      const auto& s = std::get<ros::LaserScan>(m.message);
      scans_.push_back({stamp(s.header, m.receive_ns), s});
      // ROS 1 headers count messages per publisher: a count that runs backwards in
      // receive order means the recording's order was not its stamps' order.
      if (s.header.seq != 0 || any_seq_) {
        any_seq_ = true;
        if (s.header.seq < last_seq_) ++seq_back_;
        last_seq_ = s.header.seq;
      }
    } else if (topic == odom_topic_) {
      const auto& od = std::get<ros::Odometry>(m.message);
      odom_.push_back({stamp(od.header, m.receive_ns), od});
      if (base_.empty() && !od.child_frame_id.empty()) base_ = strip(od.child_frame_id);
    } else if (topic == imu_topic_) {
      imu_.push_back({stamp(std::get<ros::Imu>(m.message).header, m.receive_ns), std::get<ros::Imu>(m.message)});
    } else {
      const bool is_static = topic == static_topic_;
      for (const auto& t : std::get<ros::TFMessage>(m.message).transforms) {
        const std::string parent = strip(t.header.frame_id), child = strip(t.child_frame_id);
        const CPose3D pose = to_pose(t.translation, t.rotation);
        if (is_static) {
          static_[child] = {parent, pose, false};
          continue;
        }
        if (tf_odometry_ && child == base_) {
          tf_odom_.push_back({stamp(t.header, m.receive_ns), pose});
        }
        auto it = dynamic_.find(child);
        if (it == dynamic_.end()) dynamic_[child] = {parent, pose, false};
        else if (!it->second.varies && (it->second.pose.distanceTo(pose) > 1e-6 ||
                                        std::abs(it->second.pose.yaw() - pose.yaw()) > 1e-6))
          it->second.varies = true;
      }
    }
  }

  // tf2 frame ids carry no leading slash (ROS 1's tf did).
  static std::string strip(const std::string& f) { return !f.empty() && f[0] == '/' ? f.substr(1) : f; }

  // base -> frame through the static transforms, else fixed ones on the tf topic.
  std::optional<CPose3D> mount_of(const std::string& frame, std::string* source) {
    if (frame == base_) {
      *source = "the scans' frame is the body frame";
      return CPose3D();
    }
    for (const bool use_dynamic : {false, true}) {
      CPose3D pose;  // frame in its ancestor's coordinates, composed upwards
      std::string f = frame;
      for (int depth = 0; depth < 64; ++depth) {
        const Edge* e = nullptr;
        if (auto it = static_.find(f); it != static_.end()) e = &it->second;
        else if (auto d = dynamic_.find(f); use_dynamic && d != dynamic_.end() && !d->second.varies) e = &d->second;
        if (!e) break;
        pose = e->pose + pose;
        f = e->parent;
        if (f == base_) {
          *source = use_dynamic ? "fixed transforms on " + tf_topic_ + " (not " +
                                      (static_topic_.empty() ? std::string("/tf_static") : static_topic_) + ")"
                                : static_topic_;
          return pose;
        }
      }
    }
    return std::nullopt;
  }

  void sort_scans_by_seq() {
    if (any_seq_)
      std::stable_sort(scans_.begin(), scans_.end(),
                       [](const auto& a, const auto& b) { return a.second.header.seq < b.second.header.seq; });
    else
      warnings_.push_back(choose_.file() + ": [rosbag] order = seq, but the scans' headers carry no seq (a ROS 2 "
                          "bag?); kept the receive order");
  }

  /// The lidar mount on the body: the bag's transform to the scans' frame, or the configured one.
  CPose3D lidar_mount(const std::string& frame) {
    std::string source;
    const auto from_bag = mount_of(frame, &source);
    CPose3D mount(o_.laser_x, o_.laser_y, o_.laser_z, o_.laser_yaw, 0, 0);
    if (o_.lidar_mount == "tf") {
      if (!from_bag)
        fail(bag_->path(), "no transform from " + base_ + " to the scans' frame '" + frame + "' in " +
                               (static_topic_.empty() ? std::string("the bag (no tf2_msgs/TFMessage static topic)")
                                                      : static_topic_ + " or fixed transforms on " + tf_topic_) +
                               ": give the mount with --set rosbag.lidar_mount=robot and robot.lidar_x/_y/_yaw");
      return *from_bag;
    }
    if (from_bag && from_bag->distanceTo(mount) > 1e-3)
      warnings_.push_back(choose_.file() + ": the bag mounts the lidar at x " + fmt(from_bag->x()) + " y " +
                          fmt(from_bag->y()) + " yaw " + fmt(from_bag->yaw()) + " (" + source +
                          "); using the configured [robot] lidar_* instead");
    return mount;
  }

  /// Message k (n >= 2 beams) as an MRPT scan on a level plane; `flip` -1 for a lidar mounted upside down.
  mrpt::obs::CObservation2DRangeScan::Ptr to_scan(std::size_t k, double t, const ros::LaserScan& s,
                                                  const CPose3D& mount, double flip, double mount_yaw) const {
    const std::size_t n = s.ranges.size();
    const auto where = [&] { return "topic " + scan_topic_ + " message " + std::to_string(k + 1) + ": "; };
    if (!std::isfinite(s.angle_min) || !std::isfinite(s.angle_increment) || s.angle_increment == 0)
      fail(bag_->path(), where() + "angle_min " + fmt(s.angle_min) + " / angle_increment " + fmt(s.angle_increment) +
                             " do not describe a scan");
    const double aperture = (static_cast<double>(n) - 1) * std::abs(s.angle_increment);
    if (aperture > 2 * kPi + 1e-3)
      fail(bag_->path(), where() + std::to_string(n) + " beams of " + fmt(s.angle_increment) +
                             " rad span more than a full turn");
    if (!(s.range_max > 0) || !std::isfinite(s.range_max) || !std::isfinite(s.range_min))
      fail(bag_->path(), where() + "range_min " + fmt(s.range_min) + " / range_max " + fmt(s.range_max) +
                             " are not a valid range interval");
    auto scan = mrpt::obs::CObservation2DRangeScan::Create();
    scan->sensorLabel = "LASER";
    scan->timestamp = from_seconds(t);
    scan->aperture = static_cast<float>(aperture);
    // Beam i points at angle_min + i*increment in the laser frame, i.e. at
    // mount_yaw + flip*(centre + sign(increment)*local_i) on the body.
    const double centre = s.angle_min + 0.5 * (static_cast<double>(n) - 1) * s.angle_increment;
    scan->rightToLeft = flip * s.angle_increment > 0;
    scan->sensorPose = CPose3D(mount.x(), mount.y(), mount.z(), mount_yaw + flip * centre, 0, 0);
    scan->maxRange = s.range_max;
    scan->resizeScan(n);
    for (std::size_t i = 0; i < n; ++i) {
      const float r = s.ranges[i];
      scan->setScanRange(i, std::isfinite(r) ? r : 0.0f);
      // REP 117: outside [range_min, range_max] (or inf/NaN) is no measurement.
      scan->setScanRangeValidity(i, std::isfinite(r) && r >= s.range_min && r < s.range_max);
    }
    return scan;
  }

  void build_scans() {
    if (o_.order == "seq") sort_scans_by_seq();
    const std::string frame = strip(scans_.front().second.header.frame_id);
    const CPose3D mount = lidar_mount(frame);
    // The scan plane must be level; a lidar mounted upside down mirrors the beam order.
    mrpt::math::CMatrixDouble33 R;
    mount.getRotationMatrix(R);
    const double tilt = std::acos(std::min(1.0, std::abs(R(2, 2))));
    if (tilt > 5 * kPi / 180)
      warnings_.push_back(choose_.file() + ": the lidar's scan plane is tilted " + fmt(tilt * 180 / kPi) +
                          " deg from level; scans are used as if level");
    const double flip = R(2, 2) < 0 ? -1.0 : 1.0;
    const double mount_yaw = std::atan2(R(1, 0), R(0, 0));
    StampOrder order;
    std::size_t short_scans = 0, frames_differ = 0;
    for (std::size_t k = 0; k < scans_.size(); ++k) {
      const auto& [t, s] = scans_[k];
      if (s.ranges.size() < 2) {
        ++short_scans;
        continue;
      }
      if (strip(s.header.frame_id) != frame) ++frames_differ;
      log_.scans.push_back(to_scan(k, t, s, mount, flip, mount_yaw));
      order.add(t);
    }
    scans_.clear();
    if (log_.scans.empty()) fail(bag_->path(), "topic " + scan_topic_ + " has no scans with 2 or more beams");
    if (order.back)
      warnings_.push_back(choose_.file() + ": scan stamps run backwards " + std::to_string(order.back) +
                          " times in " + (o_.order == "seq" && any_seq_ ? "header.seq" : "receive") + " order (max " +
                          fmt(order.max_back) + " s); kept that order");
    if (short_scans) warnings_.push_back(choose_.file() + ": skipped " + std::to_string(short_scans) +
                                         " scans with fewer than 2 beams");
    if (frames_differ)
      warnings_.push_back(choose_.file() + ": " + std::to_string(frames_differ) + " scans are not in frame '" + frame +
                          "' (the first scan's); all use its mount");
  }

  void build_odometry() {
    StampOrder order;
    auto add = [&](double t, double x, double y, double yaw, const ros::Twist* twist) {
      auto obs = mrpt::obs::CObservationOdometry::Create();
      obs->sensorLabel = "ODOM";
      obs->timestamp = from_seconds(t);
      obs->odometry = mrpt::poses::CPose2D(x, y, yaw);
      if (twist) {
        obs->hasVelocities = true;
        obs->velocityLocal = mrpt::math::TTwist2D(twist->linear.x, twist->linear.y, twist->angular.z);
      }
      order.add(t);
      log_.odometry.push_back(std::move(obs));
    };
    if (!tf_odometry_) {
      std::size_t other_child = 0;
      for (const auto& [t, od] : odom_) {
        if (!od.child_frame_id.empty() && strip(od.child_frame_id) != base_) ++other_child;
        add(t, od.pose.position.x, od.pose.position.y, ros::yaw_of(od.pose.orientation), &od.twist);
      }
      if (other_child)
        warnings_.push_back(choose_.file() + ": " + std::to_string(other_child) + " Odometry messages on " +
                            odom_topic_ + " are not for frame '" + base_ + "'; used as if they were");
    } else {
      if (tf_odom_.empty())
        fail(bag_->path(), "no odometry: no transforms to '" + base_ + "' on " + tf_topic_ +
                               " (set [rosbag] base_frame?); " + detail::describe_topics(bag_->topics()));
      for (const auto& [t, p] : tf_odom_) add(t, p.x(), p.y(), p.yaw(), nullptr);
    }
    odom_.clear();
    tf_odom_.clear();
    if (order.back)
      warnings_.push_back(choose_.file() + ": odometry stamps run backwards " + std::to_string(order.back) +
                          " times (max " + fmt(order.max_back) + " s); used in stamp order");
  }

  void build_imu() {
    if (imu_.empty()) return;
    const std::string frame = strip(imu_.front().second.header.frame_id);
    std::string source;
    const auto mount = frame.empty() ? std::optional<CPose3D>(CPose3D()) : mount_of(frame, &source);
    if (!mount)
      warnings_.push_back(choose_.file() + ": no transform from " + base_ + " to the IMU's frame '" + frame +
                          "'; its axes are taken as the body's");
    mrpt::math::CMatrixDouble33 R;
    (mount ? *mount : CPose3D()).getRotationMatrix(R);
    for (const auto& [t, m] : imu_) {
      const auto& w = m.angular_velocity;
      const auto& a = m.linear_acceleration;
      if (!std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z)) {
        ++bad_imu_;
        continue;
      }
      auto obs = mrpt::obs::CObservationIMU::Create();
      obs->sensorLabel = "IMU";
      obs->timestamp = from_seconds(t);
      // Body-frame rates: R * w (R rotates IMU axes into the body's).
      obs->set(mrpt::obs::IMU_WX, R(0, 0) * w.x + R(0, 1) * w.y + R(0, 2) * w.z);
      obs->set(mrpt::obs::IMU_WY, R(1, 0) * w.x + R(1, 1) * w.y + R(1, 2) * w.z);
      obs->set(mrpt::obs::IMU_WZ, R(2, 0) * w.x + R(2, 1) * w.y + R(2, 2) * w.z);
      obs->set(mrpt::obs::IMU_X_ACC, R(0, 0) * a.x + R(0, 1) * a.y + R(0, 2) * a.z);
      obs->set(mrpt::obs::IMU_Y_ACC, R(1, 0) * a.x + R(1, 1) * a.y + R(1, 2) * a.z);
      obs->set(mrpt::obs::IMU_Z_ACC, R(2, 0) * a.x + R(2, 1) * a.y + R(2, 2) * a.z);
      log_.imu.push_back(std::move(obs));
    }
    imu_.clear();
  }

  void finish_warnings() {
    if (seq_back_ && o_.order == "receive")
      warnings_.push_back(choose_.file() + ": the scans' header.seq runs backwards " + std::to_string(seq_back_) +
                          " times in receive order: they were recorded in another order than their stamps' "
                          "(read, as ROS tools do, in receive order; [rosbag] order = seq keeps the recorded one)");
    if (zero_stamps_)
      warnings_.push_back(choose_.file() + ": " + std::to_string(zero_stamps_) +
                          " messages have a zero header stamp; used their receive time");
    if (bad_imu_)
      warnings_.push_back(choose_.file() + ": skipped " + std::to_string(bad_imu_) +
                          " IMU messages with non-finite angular velocity");
  }

  const RosbagOptions& o_;
  std::unique_ptr<BagReader> bag_;
  std::vector<std::string> warnings_;
  TopicChooser choose_;
  SensorLog log_;
  std::string scan_topic_, odom_topic_, static_topic_, tf_topic_, imu_topic_;
  bool tf_odometry_ = false;
  std::string base_;
  std::vector<std::pair<double, ros::LaserScan>> scans_;
  std::vector<std::pair<double, ros::Odometry>> odom_;
  std::vector<std::pair<double, ros::Imu>> imu_;
  std::vector<std::pair<double, CPose3D>> tf_odom_;
  std::map<std::string, Edge> static_, dynamic_;
  std::size_t zero_stamps_ = 0, bad_imu_ = 0, seq_back_ = 0;
  bool any_seq_ = false;
  std::uint32_t last_seq_ = 0;
};

}  // namespace

SensorLog load_rosbag(const RosbagOptions& options) { return Loader(options).run(); }

}  // namespace slam::io
