#include "slam/pipeline/recording.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "slam/io/carmen.hpp"
#include "slam/io/ece276a.hpp"
#include "slam/io/error.hpp"
#include "slam/io/log_checks.hpp"
#include "slam/io/rawlog.hpp"
#include "slam/io/rosbag.hpp"
#include "slam/odometry/scan_odometry.hpp"

namespace slam::pipeline {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

const char* const kTextureFiles = "texture.png, texture.yaml, texture_path.png";
const char* const k3dFiles = "floor.pcd, cloud.pcd, map.bt, map_color.ot";

std::string not_written(const Config& c) {
  return std::string(kTextureFiles) + (c.texture.builder.export_3d ? std::string(", ") + k3dFiles : std::string());
}

/// The [robot] lidar mount: x, y, z, yaw.
std::tuple<double, double, double, double> mount(const RobotOptions& r) {
  return {r.lidar_x, r.lidar_y, r.lidar_z, r.lidar_yaw};
}

// Decides whether the camera can be used, before loading: a run asked for the
// texture goes on without it when the folder holds no camera data, and inputs
// that are there but switched off are named (every such case is a warning).
bool camera_available(const Config& c, std::vector<std::string>& warnings) {
  namespace fs = std::filesystem;
  if (c.input.format != "ece276a") {
    if (c.input.use_camera)
      warnings.push_back("[input] use_camera: " + c.input.format + " logs hold no camera frames; not written: " +
                         not_written(c));
    return false;
  }
  const fs::path dir(c.input.path);
  const std::string N = std::to_string(c.input.dataset);
  auto has = [&](const std::string& stem) { return fs::exists(dir / (stem + N + ".npz")); };
  const fs::path disparity = dir / "dataRGBD" / ("Disparity" + N), rgb = dir / "dataRGBD" / ("RGB" + N);
  const bool kinect = has("Kinect"), images = fs::is_directory(disparity) && fs::is_directory(rgb);
  if (!c.input.use_camera) {
    if (kinect || images)
      warnings.push_back(c.input.path + ": camera data present (" +
                         std::string(kinect ? "Kinect" + N + ".npz" : "") + (kinect && images ? ", " : "") +
                         (images ? "dataRGBD/" : "") + ") but [input] use_camera = false: no floor texture");
    if (c.texture.builder.export_3d)
      warnings.push_back("[texture] export_3d = true needs [input] use_camera = true; not written: " +
                         std::string(k3dFiles));
  }
  if (!c.input.use_lidar && has("Hokuyo"))
    warnings.push_back(c.input.path + ": Hokuyo" + N +
                       ".npz present but [input] use_lidar = false: dead reckoning only, no map");
  if (!c.input.use_imu && has("Imu"))
    warnings.push_back(c.input.path + ": Imu" + N +
                       ".npz present but [input] use_imu = false: the yaw rate comes from the wheels");
  if (!c.input.use_camera) return false;
  if (kinect && images) return true;
  std::string missing;
  if (!kinect) missing = "Kinect" + N + ".npz";
  if (!fs::is_directory(disparity)) missing += (missing.empty() ? "" : ", ") + disparity.string();
  if (!fs::is_directory(rgb)) missing += (missing.empty() ? "" : ", ") + rgb.string();
  warnings.push_back(c.input.path + ": no camera data (" + missing + " not found): running without the floor " +
                     "texture; not written: " + not_written(c));
  return false;
}

// The readers name the [robot] lidar mount lidar_* (ECE276A) or laser_* (CARMEN, bags).
io::SensorLog load_ece276a_folder(const Config& c, bool camera) {
  io::Ece276aOptions o;
  o.folder = c.input.path;
  o.dataset = c.input.dataset;
  o.imu = c.input.use_imu;
  o.lidar = c.input.use_lidar;
  o.camera = camera;
  o.rgb_pair_tolerance = c.texture.rgb_pair_tolerance;
  std::tie(o.lidar_x, o.lidar_y, o.lidar_z, o.lidar_yaw) = mount(c.robot);
  return io::load_ece276a(o);
}

io::SensorLog load_log(const Config& c, bool camera) {
  if (c.input.format == "ece276a") return load_ece276a_folder(c, camera);
  if (c.input.format == "carmen") {
    io::CarmenOptions o;
    o.path = c.input.path;
    o.fov_deg = c.carmen.fov_deg;
    std::tie(o.laser_x, o.laser_y, std::ignore, o.laser_yaw) = mount(c.robot);
    return io::load_carmen(o);
  }
  if (c.input.format == "rosbag") {
    io::RosbagOptions o = c.rosbag.bag;
    o.path = c.input.path;
    o.imu = c.input.use_imu;
    std::tie(o.laser_x, o.laser_y, o.laser_z, o.laser_yaw) = mount(c.robot);
    return io::load_rosbag(o);
  }
  return io::load_rawlog(c.input.path);
}

// Drops everything stamped later than max_seconds after the first sample.
void clip(io::SensorLog& log, double max_seconds) {
  if (max_seconds <= 0) return;
  double t0 = std::numeric_limits<double>::max();
  if (!log.encoders.empty()) t0 = std::min(t0, log.encoders.front().t);
  if (!log.scans.empty()) t0 = std::min(t0, io::to_seconds(log.scans.front()->timestamp));
  const double end = t0 + max_seconds;
  auto keep = [&](auto& v, auto stamp) {
    v.erase(std::remove_if(v.begin(), v.end(), [&](const auto& x) { return stamp(x) > end; }), v.end());
  };
  keep(log.encoders, [](const io::EncoderSample& e) { return e.t; });
  keep(log.imu, [](const auto& m) { return io::to_seconds(m->timestamp); });
  keep(log.odometry, [](const auto& m) { return io::to_seconds(m->timestamp); });
  keep(log.rgbd, [](const io::RgbdFrame& f) { return f.t; });
  if (!log.scan_odometry.empty()) {
    std::size_t n = 0;
    while (n < log.scans.size() && io::to_seconds(log.scans[n]->timestamp) <= end) ++n;
    log.scans.resize(n);
    log.scan_odometry.resize(n);
  } else {
    keep(log.scans, [](const auto& m) { return io::to_seconds(m->timestamp); });
  }
}


/// ECE276A: dead reckoning from the encoders and the IMU, at every lidar stamp (every encoder stamp without lidar).
void wheel_odometry(const Config& c, Recording& r) {
  odometry::OdometryOptions oo = c.odometry;
  oo.use_imu = c.input.use_imu && !r.log.imu.empty();
  odometry::MotionStats motion;
  const auto steps = odometry::motion_steps(r.log, oo, &motion);
  odometry::check_motion(motion, steps.size(), oo, r.log.files.encoders.empty() ? r.log.source : r.log.files.encoders,
                         r.log.warnings);
  r.imu_fallback = motion.imu_fallback_steps;
  const auto odom = odometry::dead_reckoning(steps);
  if (odom.empty()) io::fail(r.log.source, "no encoder samples to process");
  r.path_length = odometry::path_length(steps);
  if (r.log.scans.empty()) r.dead_reckoning = odom;
  for (const auto& s : r.log.scans) {
    const double t = io::to_seconds(s->timestamp);
    r.dead_reckoning.push_back({t, odometry::interpolate(odom, t)});
  }
}

/// Logs with odometry reports: the odometry at each scan stamp.
void report_odometry(const Config& c, Recording& r) {
  if (r.log.scans.empty()) io::fail(r.log.source, "no laser scans to process");
  const bool bag = c.input.format == "rosbag";
  r.dead_reckoning = odometry::odometry_at_scans(r.log, bag || c.carmen.odometry == "odom",
                                                 bag ? c.rosbag.repair_reversing : c.carmen.repair_reversing,
                                                 bag && c.input.use_imu, c.odometry.imu_cutoff_hz);
  double fastest = 0;
  if (const std::size_t jumps = odometry::limit_speed(r.dead_reckoning, c.odometry.max_speed, &fastest))
    r.log.warnings.push_back(std::filesystem::path(r.log.source).filename().string() + ": " + std::to_string(jumps) +
                             " of " + std::to_string(r.dead_reckoning.size() - 1) +
                             " odometry steps between scans move faster than [odometry] max_speed (up to " +
                             std::to_string(std::lround(fastest)) + " m/s); they were taken as no motion");
  for (std::size_t i = 1; i < r.dead_reckoning.size(); ++i)
    r.path_length += r.dead_reckoning[i].pose.distanceTo(r.dead_reckoning[i - 1].pose);
}

}  // namespace

Recording load_recording(const Config& c, const std::atomic<bool>* stop) {
  Recording r;
  auto t0 = Clock::now();
  std::vector<std::string> input_warnings;
  r.camera = camera_available(c, input_warnings);
  try {
    r.log = load_log(c, r.camera);
  } catch (const std::bad_alloc&) {
    io::fail(c.input.path, "out of memory while loading (a corrupt file declaring more data than it holds?)");
  }
  r.log.warnings.insert(r.log.warnings.begin(), input_warnings.begin(), input_warnings.end());
  if (stop && *stop) throw Interrupted("interrupted while loading the data");
  clip(r.log, c.input.max_seconds);
  io::check_log(r.log);
  r.load_seconds = seconds_since(t0);
  t0 = Clock::now();
  if (c.input.format == "ece276a") wheel_odometry(c, r);
  else report_odometry(c, r);
  r.odometry_seconds = seconds_since(t0);
  return r;
}

}  // namespace slam::pipeline
