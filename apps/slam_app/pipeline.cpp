#include "pipeline.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "json.hpp"
#include "map_check.hpp"
#include "trajectory_output.hpp"
#include "slam/io/atomic_file.hpp"
#include "slam/io/carmen.hpp"
#include "slam/io/ece276a.hpp"
#include "slam/io/rawlog.hpp"
#include "slam/io/rosbag.hpp"
#include "slam/odometry/imu_heading.hpp"
#include "slam/io/error.hpp"
#include "slam/io/log_checks.hpp"
#include "slam/io/map_image.hpp"
#include "slam/io/output_folder.hpp"
#include "slam/io/tum.hpp"
#include "slam/rbpf/map_update.hpp"
#include "texture_stage.hpp"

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
    o.rgb_pair_tolerance = c.texture.rgb_pair_tolerance;
    o.lidar_x = c.robot.lidar_x;
    o.lidar_y = c.robot.lidar_y;
    o.lidar_z = c.robot.lidar_z;
    o.lidar_yaw = c.robot.lidar_yaw;
    return io::load_ece276a(o);
  }
  if (c.input.format == "carmen") {
    io::CarmenOptions o;
    o.path = c.input.path;
    o.fov_deg = c.carmen.fov_deg;
    o.laser_x = c.robot.lidar_x;
    o.laser_y = c.robot.lidar_y;
    o.laser_yaw = c.robot.lidar_yaw;
    return io::load_carmen(o);
  }
  if (c.input.format == "rosbag") {
    io::RosbagOptions o = c.rosbag.bag;
    o.path = c.input.path;
    o.imu = c.input.use_imu;
    o.laser_x = c.robot.lidar_x;
    o.laser_y = c.robot.lidar_y;
    o.laser_z = c.robot.lidar_z;
    o.laser_yaw = c.robot.lidar_yaw;
    return io::load_rosbag(o);
  }
  return io::load_rawlog(c.input.path);
}

// The odometry pose at each scan: from the platform's ODOM reports
// interpolated at the scan stamp (they can lead the pose stored with the
// scan, as in the derived FR079 and ACES logs), or the pose stored with it.
// With IMU samples (use_imu), the reports' heading changes come from the gyro.
std::vector<odometry::TimedPose> odometry_at_scans(io::SensorLog& log, bool prefer_reports, bool repair_reversing,
                                                   bool use_imu, double imu_cutoff_hz) {
  std::size_t repaired = 0;
  auto reports = odometry::from_odometry_observations(log, repair_reversing, &repaired);
  if (repaired > 0)
    log.warnings.push_back(log.source + ": " + std::to_string(repaired) +
                           " odometry increments moved forward while the velocity was negative; reversed them");
  if (use_imu && !log.imu.empty() && reports.size() >= 2) {
    std::size_t fallback = 0;
    reports = odometry::with_imu_heading(reports, log.imu, imu_cutoff_hz, &fallback);
    if (fallback > 0)
      log.warnings.push_back(log.source + ": " + std::to_string(fallback) + " of " +
                             std::to_string(reports.size() - 1) +
                             " odometry intervals lie outside the IMU's samples; their heading is the odometry's");
  }
  std::vector<odometry::TimedPose> out;
  out.reserve(log.scans.size());
  // Reports are placed at the scans by stamp: with most scan stamps repeating
  // (some Radish logs have one stamp for all), only the pose stored with
  // each scan can place it.
  std::size_t repeats = 0;
  for (std::size_t i = 1; i < log.scans.size(); ++i) repeats += log.scans[i]->timestamp == log.scans[i - 1]->timestamp;
  const bool stamps_place_scans = repeats * 2 < log.scans.size();
  bool use_reports = reports.size() >= 2 && (prefer_reports || log.scan_odometry.empty());
  if (use_reports && !stamps_place_scans && !log.scan_odometry.empty()) {
    use_reports = false;
    log.warnings.push_back(std::filesystem::path(log.source).filename().string() + ": " + std::to_string(repeats) +
                           " of " + std::to_string(log.scans.size()) +
                           " scan stamps repeat the previous one, so the odometry reports cannot be placed at the "
                           "scans; used the pose stored with each scan instead");
  }
  if (!use_reports && log.scan_odometry.empty())
    io::fail(log.source, "no odometry: the log has neither odometry reports nor poses with its scans");
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    const double t = io::to_seconds(log.scans[i]->timestamp);
    out.push_back({t, use_reports ? odometry::interpolate(reports, t) : log.scan_odometry[i]});
  }
  return out;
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

}  // namespace

void Pipeline::run() {
  // The output folder is checked before any work; the run writes into its
  // staging folder, which replaces the previous outputs as a set at the end.
  io::OutputFolder output(config_.output.dir);
  try {
    run_into(output);
  } catch (const io::InputError& e) {
    // Name the output file where it was going, not where it was staged.
    std::string m = e.what();
    const std::string staged = output.staging();
    for (std::size_t p; (p = m.find(staged)) != std::string::npos;) m.replace(p, staged.size(), output.dir());
    throw io::InputError(m);
  }
}

void Pipeline::run_into(io::OutputFolder& output) {
  const auto& c = config_;
  const auto t_start = Clock::now();
  Json stages;
  stages.begin_object();
  const std::string& out_dir = output.staging();

  auto t0 = Clock::now();
  io::SensorLog log;
  try {
    log = load_log(c);
  } catch (const std::bad_alloc&) {
    io::fail(c.input.path, "out of memory while loading (a corrupt file declaring more data than it holds?)");
  }
  if (g_stop_requested) throw Interrupted("interrupted while loading the data");
  clip(log, c.input.max_seconds);
  io::check_log(log);
  if (output.stale_removed() > 0)
    log.warnings.push_back(c.output.dir + ": removed " + std::to_string(output.stale_removed()) +
                           " temporary files or folders that a killed run left behind");
  stages.field("load_s", seconds_since(t0));
  stages.field("peak_after_load_mib", peak_rss_mib());

  // Odometry. Poses are reported at every lidar stamp, or every encoder stamp
  // without lidar; dead_reckoning holds the odometry pose at each of those stamps.
  t0 = Clock::now();
  std::size_t imu_fallback = 0;
  double path_length = 0;
  std::vector<odometry::TimedPose> dead_reckoning;
  if (c.input.format == "ece276a") {
    odometry::OdometryOptions oo = c.odometry;
    oo.use_imu = c.input.use_imu && !log.imu.empty();
    odometry::MotionStats motion;
    const auto steps = odometry::motion_steps(log, oo, &motion);
    odometry::check_motion(motion, steps.size(), oo, log.files.encoders.empty() ? log.source : log.files.encoders,
                           log.warnings);
    imu_fallback = motion.imu_fallback_steps;
    const auto odom = odometry::dead_reckoning(steps);
    if (odom.empty()) io::fail(log.source, "no encoder samples to process");
    path_length = odometry::path_length(steps);
    if (log.scans.empty()) dead_reckoning = odom;
    for (const auto& s : log.scans) {
      const double t = io::to_seconds(s->timestamp);
      dead_reckoning.push_back({t, odometry::interpolate(odom, t)});
    }
  } else {
    if (log.scans.empty()) io::fail(log.source, "no laser scans to process");
    const bool bag = c.input.format == "rosbag";
    dead_reckoning = odometry_at_scans(log, bag || c.carmen.odometry == "odom",
                                       bag ? c.rosbag.repair_reversing : c.carmen.repair_reversing,
                                       bag && c.input.use_imu, c.odometry.imu_cutoff_hz);
    double fastest = 0;
    if (const std::size_t jumps = odometry::limit_speed(dead_reckoning, c.odometry.max_speed, &fastest))
      log.warnings.push_back(fs::path(log.source).filename().string() + ": " + std::to_string(jumps) + " of " +
                             std::to_string(dead_reckoning.size() - 1) +
                             " odometry steps between scans move faster than [odometry] max_speed (up to " +
                             std::to_string(std::lround(fastest)) + " m/s); they were taken as no motion");
    for (std::size_t i = 1; i < dead_reckoning.size(); ++i)
      path_length += dead_reckoning[i].pose.distanceTo(dead_reckoning[i - 1].pose);
  }
  stages.field("odometry_s", seconds_since(t0));
  if (!c.quiet)
    for (const auto& w : log.warnings) std::cerr << "warning: " << w << "\n";
  std::vector<odometry::TimedPose> estimate = dead_reckoning;  // replaced by the SLAM stage when it runs
  SlamStageResult slam;
  const bool run_slam = c.slam.enabled && c.input.use_lidar && !log.scans.empty();
  if (run_slam) {
    slam = run_slam_stage(c.slam, c.motion_noise, log, dead_reckoning, out_dir, c.quiet);
    estimate = slam.trajectory;
    // Stopped early, the estimate covers the scans processed: so does the odometry beside it.
    if (g_stop_requested && dead_reckoning.size() > estimate.size()) dead_reckoning.resize(estimate.size());
    stages.field("slam_s", slam.seconds);
    stages.field("peak_after_slam_mib", peak_rss_mib());
  }
  RefineStageResult refined;
  const bool run_refine = run_slam && c.refine.enabled && !g_stop_requested && estimate.size() == log.scans.size() &&
                          dead_reckoning.size() == log.scans.size();
  // The map check scores the filter's map, and the refined one against it.
  const bool check = run_slam && c.check.enabled && !g_stop_requested && estimate.size() == log.scans.size();
  MapScore filter_score, refined_score;
  bool kept_refined = false;
  std::vector<std::string> verdicts;  // warnings of the check, printed at the end
  if (check) filter_score = score_map(c.check, log, estimate);
  if (run_refine) {
    io::write_tum(out_dir + "/trajectory_filter.tum", to_tum(estimate), "the filter's best particle, before refinement");
    refined = run_refine_stage(c.refine, log, estimate, dead_reckoning);
    stages.field("refine_s", refined.seconds);
    stages.field("peak_after_refine_mib", peak_rss_mib());
    kept_refined = true;
    if (check) {
      refined_score = score_map(c.check, log, refined.trajectory);
      kept_refined = keep_refined(c.check, filter_score, refined_score);
    }
  }
  if (run_refine && !kept_refined) {
    // A refinement that contradicts its own scans more than the filter's map
    // did (a wrong closure) is not returned as the result.
    io::write_tum(out_dir + "/trajectory_refined.tum", to_tum(refined.trajectory),
                  "the rejected refinement (its map is less consistent than the filter's)");
    char b[160];
    std::snprintf(b, sizeof b, "%.1f %% excess against the filter's %.1f %%", 100 * refined_score.report.excess(),
                  100 * filter_score.report.excess());
    verdicts.push_back("refine: the refined map contradicts its own scans more than the filter's (" + std::string(b) +
                       "); kept the filter's trajectory and map (the refinement is in trajectory_refined.tum), which may not close its "
                       "loops: the map counts as suspect" + std::string(c.check.strict ? "" : " (--strict makes this exit code 3)"));
  }
  if (run_refine && kept_refined) {
    estimate = refined.trajectory;
    // The filter's map belongs to its own trajectory: rebuild it on the refined one.
    const auto t_map = Clock::now();
    std::vector<mrpt::poses::CPose2D> poses;
    for (const auto& p : estimate) poses.push_back(p.pose);
    const auto& f = c.slam.filter;
    const auto map = rbpf::map_from_trajectory(log.scans, poses, f.map, f.match, f.update_distance, f.update_angle);
    slam.map_geo = write_map_outputs(out_dir, map, dead_reckoning, estimate);
    stages.field("refined_map_s", seconds_since(t_map));
    stages.field("peak_after_refined_map_mib", peak_rss_mib());
  }

  const MapScore& final_score = kept_refined ? refined_score : filter_score;
  if (check) {
    stages.field("check_s", filter_score.seconds + refined_score.seconds);
    // A rejected refinement leaves the map suspect too: the filter's map may
    // show no contradiction only because its revisits land where the first
    // visit saw nothing (drift too large to close).
    suspect_ = final_score.suspect(c.check) || (run_refine && !kept_refined);
    if (final_score.suspect(c.check))
      verdicts.push_back("map: suspect, it contradicts its own scans: " + describe(c.check, final_score, estimate) +
                         ". Loops may be closed wrongly or not at all; check map.png near those scans" +
                         (c.check.strict ? "" : " (--strict makes this exit code 3)"));
  }
  for (const auto& v : verdicts) {
    std::cerr << "warning: " << v << "\n";  // even with --quiet: the result is in question
    log.warnings.push_back(v);
  }

  // Outputs.
  t0 = Clock::now();
  const std::string dir = out_dir + "/";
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
  stages.field("peak_after_outputs_mib", peak_rss_mib());

  // Texture: needs the final trajectory. Given the occupancy map's GeoRef (nullptr: none yet), the
  // texture is aligned with it cell for cell; otherwise it fits its own grid to the trajectory.
  TextureStageResult texture;
  if (c.input.use_camera) {
    texture = run_texture_stage(c.texture, log, estimate, run_slam ? &slam.map_geo : nullptr, out_dir, c.quiet);
    stages.field("texture_s", texture.seconds);
  }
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
  j.field("path_length_m", path_length);
  j.key("final_pose").begin_array().value(end.x()).value(end.y()).value(end.phi()).end_array();
  j.key("warnings").begin_array();
  for (const auto& w : log.warnings) j.value(w);
  j.end_array();
  j.raw("stages", stages.str());
  if (c.input.use_camera) j.raw("texture", texture.summary_json);
  if (run_slam) j.raw("slam", slam.summary_json);
  if (run_refine) j.raw("refine", refined.summary_json);
  if (check) {
    j.key("consistency").begin_object();
    j.field("kept", std::string(kept_refined ? "refined" : "filter"));
    j.field("suspect", suspect_);
    j.field("max_excess", c.check.max_excess);
    j.raw("final", to_json(c.check, final_score, estimate));
    if (run_refine) {
      j.raw("filter", to_json(c.check, filter_score, estimate));
      j.raw("refined", to_json(c.check, refined_score, refined.trajectory));
    }
    j.end_object();
  }
  j.field("total_s", seconds_since(t_start));
  j.field("peak_rss_mib", peak_rss_mib());
  j.end_object();
  io::write_text_file(dir + "summary.json", j.str() + "\n");
  output.commit();
  if (!c.quiet) {
    std::cerr << "wrote " << estimate.size() << " poses to " << c.output.dir << "/trajectory.tum; final pose " << end
              << "; path " << path_length << " m\n";
  }
}

}  // namespace slam::app
