// bag_convert: writes a ROS 2 (rosbag2 sqlite3) or ROS 1 bag
//  - from another bag (ROS 1 -> ROS 2, or back): every topic of the types
//    slam_app reads (LaserScan, Odometry, TFMessage, Imu) with its receive
//    times and header stamps; other topics are skipped and listed;
//  - from an ECE276A-format folder (the course data, the simulator's output):
//    /scan, /odom + /tf (wheel odometry from the encoders alone), /imu and
//    /tf_static (base_link -> laser, base_link -> imu_link), so a bag made
//    from simulated data carries the same things a robot's recording does.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>

#include "slam/config/command_line.hpp"
#include "slam/io/bag_file.hpp"
#include "slam/io/ece276a.hpp"
#include "slam/io/error.hpp"
#include "slam/odometry/wheel_odometry.hpp"

namespace {

namespace ros = slam::io::ros;

ros::Header header(double t, const std::string& frame) {
  ros::Header h;
  h.stamp = ros::Time::from_nanoseconds(std::llround(t * 1e9));
  h.frame_id = frame;
  return h;
}

std::int64_t ns(double t) { return std::llround(t * 1e9); }

int from_bag(const std::string& in, const std::string& out, slam::io::BagFormat format) {
  auto bag = slam::io::BagReader::open(in);
  for (const auto& w : bag->warnings()) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::vector<std::string> topics;
  std::string skipped;
  for (const auto& t : bag->topics()) {
    if (ros::message_type(t.type) != ros::MessageType::other) topics.push_back(t.name);
    else skipped += (skipped.empty() ? "" : ", ") + t.name + " (" + t.type + ")";
  }
  if (topics.empty()) slam::io::fail(in, "no topic of a type this tool converts (LaserScan, Odometry, TFMessage, Imu)");
  if (!skipped.empty()) std::fprintf(stderr, "warning: %s: skipped topics of other types: %s\n", in.c_str(), skipped.c_str());
  auto writer = slam::io::BagWriter::create(out, format);
  std::map<std::string, std::size_t> count;
  bag->read(topics, [&](const slam::io::BagMessage& m) {
    writer->write(m.topic->name, m.receive_ns, m.message);
    ++count[m.topic->name];
  });
  writer->close();
  std::printf("bag_convert: %s (%s) -> %s (%s):", in.c_str(), bag->kind().c_str(), out.c_str(),
              format == slam::io::BagFormat::ros2 ? "ROS 2, sqlite3" : "ROS 1");
  for (const auto& [t, n] : count) std::printf(" %s %zu", t.c_str(), n);
  std::printf("\n");
  return 0;
}

struct EceOptions {
  slam::io::Ece276aOptions io;
  double max_seconds = 0;
  int odom_every = 1, imu_every = 1;
};

/// /tf_static: base_link -> laser (the scans' mount) and base_link -> imu_link (at the body origin).
ros::TFMessage static_transforms(const slam::io::SensorLog& log, double t0) {
  ros::TFMessage statics;
  const auto& mount = log.scans.front()->sensorPose;
  ros::TransformStamped laser;
  laser.header = header(t0, "base_link");
  laser.child_frame_id = "laser";
  laser.translation = {mount.x(), mount.y(), mount.z()};
  laser.rotation = ros::quaternion_from_yaw(mount.yaw());
  ros::TransformStamped imu_link = laser;
  imu_link.child_frame_id = "imu_link";
  imu_link.translation = {};
  imu_link.rotation = {};
  statics.transforms = {laser, imu_link};
  return statics;
}

/// /odom and the matching odom -> base_link on /tf.
void write_odometry(slam::io::BagWriter& writer, double t, const slam::odometry::TimedPose& pose,
                    const slam::odometry::MotionStep& step) {
  const auto& p = pose.pose;
  ros::Odometry od;
  od.header = header(t, "odom");
  od.child_frame_id = "base_link";
  od.pose.position = {p.x(), p.y(), 0};
  od.pose.orientation = ros::quaternion_from_yaw(p.phi());
  od.twist.linear.x = step.v;
  od.twist.angular.z = step.w;
  writer.write("/odom", ns(t), od);
  ros::TFMessage tf;
  ros::TransformStamped tr;
  tr.header = od.header;
  tr.child_frame_id = "base_link";
  tr.translation = od.pose.position;
  tr.rotation = od.pose.orientation;
  tf.transforms.push_back(tr);
  writer.write("/tf", ns(t), tf);
}

void write_imu(slam::io::BagWriter& writer, double t, const mrpt::obs::CObservationIMU& m) {
  ros::Imu imu;
  imu.header = header(t, "imu_link");
  imu.orientation_covariance[0] = -1;  // no orientation estimate (REP 145)
  imu.angular_velocity = {m.get(mrpt::obs::IMU_WX), m.get(mrpt::obs::IMU_WY), m.get(mrpt::obs::IMU_WZ)};
  imu.linear_acceleration = {m.get(mrpt::obs::IMU_X_ACC), m.get(mrpt::obs::IMU_Y_ACC), m.get(mrpt::obs::IMU_Z_ACC)};
  writer.write("/imu", ns(t), imu);
}

void write_scan(slam::io::BagWriter& writer, double t, const mrpt::obs::CObservation2DRangeScan& s) {
  const std::size_t beams = s.getScanSize();
  ros::LaserScan scan;
  scan.header = header(t, "laser");
  const double inc = beams > 1 ? s.aperture / static_cast<double>(beams - 1) : 0.0;
  scan.angle_min = static_cast<float>(s.rightToLeft ? -s.aperture / 2 : s.aperture / 2);
  scan.angle_max = static_cast<float>(s.rightToLeft ? s.aperture / 2 : -s.aperture / 2);
  scan.angle_increment = static_cast<float>(s.rightToLeft ? inc : -inc);
  scan.range_min = 0;
  scan.range_max = s.maxRange;
  scan.ranges.resize(beams);
  for (std::size_t k = 0; k < beams; ++k)
    scan.ranges[k] = s.getScanRangeValidity(k) ? s.getScanRange(k) : INFINITY;  // REP 117: no return
  writer.write("/scan", ns(t), scan);
}

int from_ece276a(const EceOptions& o, const std::string& out, slam::io::BagFormat format) {
  slam::io::SensorLog log = slam::io::load_ece276a(o.io);
  for (const auto& w : log.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (log.scans.empty() || log.encoders.empty()) slam::io::fail(o.io.folder, "needs lidar scans and encoder samples");
  double t0 = std::min(log.encoders.front().t, slam::io::to_seconds(log.scans.front()->timestamp));
  const double end = o.max_seconds > 0 ? t0 + o.max_seconds : 1e300;
  // Wheel odometry alone (the bag's /imu carries the gyro), as a robot's base driver publishes it.
  slam::odometry::OdometryOptions wheels;
  wheels.use_imu = false;
  const auto steps = slam::odometry::motion_steps(log, wheels);
  const auto poses = slam::odometry::dead_reckoning(steps);
  auto writer = slam::io::BagWriter::create(out, format);
  writer->write("/tf_static", ns(t0), static_transforms(log, t0));

  // Merge the streams in time order, as a recorder receives them.
  struct Item {
    double t;
    int kind;  // 0 odom, 1 imu, 2 scan
    std::size_t i;
  };
  std::vector<Item> items;
  for (std::size_t i = 1; i < poses.size(); i += static_cast<std::size_t>(o.odom_every)) items.push_back({poses[i].t, 0, i});
  for (std::size_t i = 0; i < log.imu.size(); i += static_cast<std::size_t>(o.imu_every))
    items.push_back({slam::io::to_seconds(log.imu[i]->timestamp), 1, i});
  for (std::size_t i = 0; i < log.scans.size(); ++i) items.push_back({slam::io::to_seconds(log.scans[i]->timestamp), 2, i});
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.t < b.t; });
  std::size_t n[3] = {0, 0, 0};
  for (const auto& it : items) {
    if (it.t > end) break;
    ++n[it.kind];
    if (it.kind == 0) write_odometry(*writer, it.t, poses[it.i], steps[it.i - 1]);
    else if (it.kind == 1) write_imu(*writer, it.t, *log.imu[it.i]);
    else write_scan(*writer, it.t, *log.scans[it.i]);
  }
  writer->close();
  std::printf("bag_convert: %s -> %s (%s): /scan %zu, /odom and /tf %zu, /imu %zu, /tf_static 1\n",
              o.io.folder.c_str(), out.c_str(), format == slam::io::BagFormat::ros2 ? "ROS 2, sqlite3" : "ROS 1", n[2],
              n[0], n[1]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string in, out, format = "ros2";
  EceOptions ece;
  ece.io.lidar_x = 0.29833;  // the course robot's mount
  ece.io.lidar_z = 0.51435;
  CLI::App cli{"bag_convert: writes a ROS 2 (rosbag2 sqlite3) or ROS 1 bag from another bag (the topics slam_app "
               "reads: LaserScan, Odometry, TFMessage, Imu) or from an ECE276A-format folder (/scan, /odom + /tf, "
               "/imu, /tf_static).",
               "bag_convert"};
  const auto& number = slam::config::number();
  auto* bag = cli.add_option("--in", in, "A ROS 1 .bag or a ROS 2 sqlite3 bag (folder, metadata.yaml or .db3)");
  auto* folder = cli.add_option("--ece276a", ece.io.folder, "ECE276A folder (Encoders<N>.npz, Hokuyo<N>.npz, Imu<N>.npz)");
  bag->excludes(folder);
  cli.add_option("--out", out, "ROS 2: a new bag folder (OUT/metadata.yaml, OUT/<name>_0.db3); ROS 1: a new .bag file")
      ->required();
  cli.add_option("--format", format, "Bag format to write")->check(CLI::IsMember({"ros2", "ros1"}))->capture_default_str();
  cli.add_option("--dataset", ece.io.dataset, "The <N> in the ECE276A file names")
      ->check(slam::config::whole_number(0))
      ->capture_default_str();
  cli.add_option("--lidar-x", ece.io.lidar_x, "Lidar mount, written to /tf_static, m")->check(number)->capture_default_str();
  cli.add_option("--lidar-y", ece.io.lidar_y, "... left, m")->check(number)->capture_default_str();
  cli.add_option("--lidar-z", ece.io.lidar_z, "... up, m")->check(number)->capture_default_str();
  cli.add_option("--max-seconds", ece.max_seconds, "ECE276A: only the first S seconds (0: all)")->check(number);
  cli.add_option("--odom-every", ece.odom_every, "ECE276A: one /odom and /tf message per K encoder samples")
      ->check(slam::config::whole_number(1))
      ->capture_default_str();
  cli.add_option("--imu-every", ece.imu_every, "ECE276A: one /imu message per K IMU samples")
      ->check(slam::config::whole_number(1))
      ->capture_default_str();
  if (const auto code = slam::config::parse_command_line(cli, argc, argv)) return *code;
  if (in.empty() == ece.io.folder.empty()) return slam::config::command_line_error(cli, "one of --in and --ece276a is required");
  const auto f = format == "ros1" ? slam::io::BagFormat::ros1 : slam::io::BagFormat::ros2;
  try {
    return in.empty() ? from_ece276a(ece, out, f) : from_bag(in, out, f);
  } catch (const slam::io::InputError& e) {
    std::fprintf(stderr, "bag_convert: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bag_convert: error: %s\n", e.what());
    return 1;
  }
}
