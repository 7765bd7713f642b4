#include "pipeline.hpp"

#include <sys/resource.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "json.hpp"
#include "slam/io/atomic_file.hpp"
#include "slam/io/ece276a.hpp"
#include "slam/io/error.hpp"
#include "slam/io/map_image.hpp"
#include "slam/io/tum.hpp"

namespace slam::app {

std::atomic<bool> g_stop_requested{false};

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux reports KiB
}

io::SensorLog load_log(const AppConfig& c) {
  if (c.input.format == "ece276a") {
    io::Ece276aOptions o;
    o.folder = c.input.path;
    o.dataset = c.input.dataset;
    o.imu = c.input.use_imu;
    o.lidar = c.input.use_lidar;
    o.camera = c.input.use_camera;
    o.lidar_x = c.robot.lidar_x;
    o.lidar_y = c.robot.lidar_y;
    o.lidar_z = c.robot.lidar_z;
    return io::load_ece276a(o);
  }
  throw std::runtime_error("input format '" + c.input.format + "' is not supported by this build");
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

std::vector<io::TumPose> to_tum(const std::vector<odometry::TimedPose>& path) {
  std::vector<io::TumPose> out;
  out.reserve(path.size());
  for (const auto& p : path) out.push_back({p.t, mrpt::poses::CPose3D(p.pose)});
  return out;
}

io::Polyline polyline(const std::vector<odometry::TimedPose>& path, std::array<std::uint8_t, 3> rgb, int thickness) {
  io::Polyline l;
  l.rgb = rgb;
  l.thickness = thickness;
  for (const auto& p : path) l.xy.emplace_back(p.pose.x(), p.pose.y());
  return l;
}

}  // namespace

void Pipeline::run() {
  const auto& c = config_;
  const auto t_start = Clock::now();
  Json stages;
  stages.begin_object();

  auto t0 = Clock::now();
  io::SensorLog log = load_log(c);
  clip(log, c.input.max_seconds);
  stages.field("load_s", seconds_since(t0));
  for (const auto& w : log.warnings) std::cerr << "warning: " << w << "\n";

  // Odometry: one pose per encoder stamp.
  t0 = Clock::now();
  std::size_t imu_fallback = 0;
  odometry::OdometryOptions oo = c.odometry;
  oo.use_imu = c.input.use_imu && !log.imu.empty();
  const auto steps = odometry::motion_steps(log, oo, &imu_fallback);
  const auto odom = odometry::dead_reckoning(steps);
  if (odom.empty()) io::fail(log.source, "no odometry samples to process");
  stages.field("odometry_s", seconds_since(t0));

  // Poses are reported at every lidar stamp, or every encoder stamp without lidar.
  // dead_reckoning holds the odometry pose at each of those stamps.
  std::vector<odometry::TimedPose> dead_reckoning;
  if (!log.scans.empty()) {
    dead_reckoning.reserve(log.scans.size());
    for (const auto& s : log.scans) {
      const double t = io::to_seconds(s->timestamp);
      dead_reckoning.push_back({t, odometry::interpolate(odom, t)});
    }
  } else {
    dead_reckoning = odom;
  }
  std::vector<odometry::TimedPose> estimate = dead_reckoning;  // replaced by the SLAM stage when it runs

  // Outputs.
  t0 = Clock::now();
  fs::create_directories(c.output.dir);
  const std::string dir = c.output.dir + "/";
  io::write_tum(dir + "trajectory.tum", to_tum(estimate), "final estimate, one row per lidar (else encoder) stamp");
  io::write_tum(dir + "dead_reckoning.tum", to_tum(dead_reckoning), "dead reckoning from encoders + IMU");
  {
    std::vector<io::Polyline> lines = {polyline(dead_reckoning, {0, 90, 255}, 2), polyline(estimate, {220, 0, 0}, 2)};
    const io::GeoRef geo = io::fit_georef(lines, 0.02, 1.0);
    io::ColorImage img;
    img.width = geo.width;
    img.height = geo.height;
    img.rgb.assign(static_cast<std::size_t>(geo.width) * geo.height * 3, 255);
    io::draw_polylines(img, geo, lines);
    io::write_color_png(dir + "path.png", img);
  }
  stages.field("outputs_s", seconds_since(t0));
  stages.end_object();

  const auto& end = estimate.back().pose;
  Json j;
  j.begin_object();
  j.key("input").begin_object();
  j.field("format", c.input.format).field("path", c.input.path).field("dataset", double(c.input.dataset));
  j.end_object();
  j.key("counts").begin_object();
  j.field("encoder_samples", double(log.encoders.size()))
      .field("imu_samples", double(log.imu.size()))
      .field("scans", double(log.scans.size()))
      .field("odometry_samples", double(log.odometry.size()))
      .field("rgbd_frames", double(log.rgbd.size()))
      .field("poses_written", double(estimate.size()))
      .field("imu_fallback_steps", double(imu_fallback));
  j.end_object();
  j.field("interrupted", g_stop_requested.load());
  j.field("path_length_m", odometry::path_length(steps));
  j.key("final_pose").begin_array().value(end.x()).value(end.y()).value(end.phi()).end_array();
  j.key("warnings").begin_array();
  for (const auto& w : log.warnings) j.value(w);
  j.end_array();
  j.raw("stages", stages.str());
  j.field("total_s", seconds_since(t_start));
  j.field("peak_rss_mib", peak_rss_mib());
  j.end_object();
  io::write_text_file(dir + "summary.json", j.str() + "\n");
  if (!c.quiet) {
    std::cerr << "wrote " << estimate.size() << " poses to " << dir << "trajectory.tum; final pose " << end
              << "; path " << odometry::path_length(steps) << " m\n";
  }
}

}  // namespace slam::app
