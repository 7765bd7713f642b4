#include "slam_stage.hpp"

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <limits>
#include <iostream>

#include "json.hpp"
#include "trajectory_output.hpp"
#include "pipeline.hpp"
#include "progress.hpp"
#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/io/tum.hpp"
#include "slam/rbpf/rbpf_slam.hpp"

namespace slam::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

io::GeoRef georef(const rbpf::GridMap& map) {
  io::GeoRef g;
  g.resolution = map.resolution();
  int x0 = 0, y0 = 0, x1 = 1, y1 = 1;
  map.bounds(x0, y0, x1, y1);
  g.origin_x = x0 * g.resolution;
  g.origin_y = y0 * g.resolution;
  g.width = x1 - x0;
  g.height = y1 - y0;
  return g;
}

// Log-odds of the cell under image pixel (col, row); row 0 is the top.
int cell_at(const rbpf::GridMap& map, const io::GeoRef& g, int col, int row) {
  const int cx = static_cast<int>(std::lround(g.origin_x / g.resolution)) + col;
  const int cy = static_cast<int>(std::lround(g.origin_y / g.resolution)) + (g.height - 1 - row);
  return map.at(cx, cy);
}

// map_server trinary image: 0 occupied, 254 free, 205 unknown.
std::vector<std::uint8_t> trinary(const rbpf::GridMap& map, const io::GeoRef& g) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(g.width) * g.height, 205);
  const double occ = std::log(0.65 / 0.35) * rbpf::GridMap::kScale, fre = std::log(0.196 / 0.804) * rbpf::GridMap::kScale;
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      const int v = cell_at(map, g, c, r);
      px[static_cast<std::size_t>(r) * g.width + c] = v > occ ? 0 : (v < fre ? 254 : 205);
    }
  return px;
}

// Continuous grey (white free, black occupied, mid-grey unknown) as RGB.
io::ColorImage grey_map(const rbpf::GridMap& map, const io::GeoRef& g) {
  io::ColorImage img;
  img.width = g.width;
  img.height = g.height;
  img.rgb.resize(static_cast<std::size_t>(g.width) * g.height * 3);
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      const int v = cell_at(map, g, c, r);
      const double p_occ = 1.0 / (1.0 + std::exp(-v / rbpf::GridMap::kScale));
      const auto grey = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - p_occ)));
      std::uint8_t* px = &img.rgb[(static_cast<std::size_t>(r) * g.width + c) * 3];
      px[0] = px[1] = px[2] = grey;
    }
  return img;
}

// Serialised in memory and written by io::write_gzip_file, which checks every
// write and the close (MRPT's gzip file stream does not check the close).
void write_gridmap(const std::string& path, const rbpf::GridMap& map) {
  mrpt::io::CMemoryStream buffer;
  const auto grid = map.to_mrpt();
  mrpt::serialization::archiveFrom(buffer) << grid;
  io::write_gzip_file(path, std::string_view(static_cast<const char*>(buffer.getRawBufferData()),
                                             static_cast<std::size_t>(buffer.getTotalBytesCount())));
}

void write_snapshot(const std::string& dir, std::size_t scan, const rbpf::RbpfSlam& slam,
                    const std::vector<odometry::TimedPose>& dead_reckoning) {
  const auto& map = slam.best_map();
  const io::GeoRef g = georef(map);
  io::ColorImage img = grey_map(map, g);
  std::vector<std::pair<double, double>> cloud;
  for (const auto& p : slam.particle_poses()) cloud.emplace_back(p.x(), p.y());
  io::draw_polylines(img, g, {polyline(dead_reckoning, {0, 90, 255}), polyline(slam.best_trajectory(), {220, 0, 0})});
  io::draw_points(img, g, cloud, {0, 170, 0}, 1);
  fs::create_directories(dir + "snapshots");
  io::write_color_png(dir + "snapshots/snapshot_" + std::to_string(scan) + ".png", img);
}

std::string gib(double bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return buf;
}

// Physical memory, or the address-space limit if lower.
double available_memory() {
  double bytes = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  rlimit as{};
  if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) bytes = std::min(bytes, double(as.rlim_cur));
  return bytes;
}

// Options no machine here can run (a billion particles, a micrometre grid)
// are refused before anything is allocated, naming the key to change. The
// map spans at least the odometry and the beam end points seen from it.
void check_memory(const rbpf::RbpfOptions& fo, const io::SensorLog& log,
                  const std::vector<odometry::TimedPose>& odometry) {
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  auto add = [&](double x, double y) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  };
  for (std::size_t i = 0; i < odometry.size() && i < log.scans.size(); ++i) {
    const auto& p = odometry[i].pose;
    add(p.x(), p.y());
    const auto& s = *log.scans[i];
    const std::size_t n = s.getScanSize();
    const mrpt::poses::CPose3D sensor = mrpt::poses::CPose3D(p) + s.sensorPose;
    for (std::size_t k = 0; k < n; ++k) {
      const double r = s.getScanRange(k);
      if (!s.getScanRangeValidity(k) || !(r > fo.map.min_range) || !(r < fo.map.max_range)) continue;
      const double a = n > 1 ? -0.5 * s.aperture + s.aperture * double(k) / double(n - 1) : 0.0;
      const double b = sensor.yaw() + (s.rightToLeft ? a : -a);
      add(sensor.x() + r * std::cos(b), sensor.y() + r * std::sin(b));
    }
  }
  if (x0 > x1) return;
  const double w = x1 - x0, h = y1 - y0;
  const double need = rbpf::RbpfSlam::memory_lower_bound(fo, w, h), have = available_memory();
  if (need <= have) return;
  const double particles_alone = rbpf::RbpfSlam::memory_lower_bound(fo, 0, 0);
  char area[96];
  std::snprintf(area, sizeof area, "%.0f x %.0f m", w, h);
  if (particles_alone > have / 2)
    throw std::runtime_error("[slam] particles = " + std::to_string(fo.particles) + ": the filter needs at least " +
                             gib(need) + ", more than the " + gib(have) + " available; lower [slam] particles");
  char res[32];
  std::snprintf(res, sizeof res, "%g", fo.map.resolution);
  throw std::runtime_error("[slam] resolution = " + std::string(res) + " m: maps of the " + area +
                           " the scans cover need at least " + gib(need) + " for " + std::to_string(fo.particles) +
                           " particles, more than the " + gib(have) +
                           " available; raise [slam] resolution (or check the odometry)");
}

}  // namespace

io::GeoRef write_map_outputs(const std::string& dir_in, const rbpf::GridMap& map,
                             const std::vector<odometry::TimedPose>& dead_reckoning,
                             const std::vector<odometry::TimedPose>& estimate) {
  const std::string dir = dir_in + "/";
  const io::GeoRef g = georef(map);
  io::write_gray_image(dir + "map.pgm", g.width, g.height, trinary(map, g));
  io::write_map_yaml(dir + "map.yaml", "map.pgm", g);
  io::ColorImage img = grey_map(map, g);
  io::draw_polylines(img, g, {polyline(dead_reckoning, {0, 90, 255}), polyline(estimate, {220, 0, 0})});
  io::write_color_png(dir + "map.png", img);
  write_gridmap(dir + "map.gridmap", map);
  return g;
}

void bind_slam_options(OptionTable& t, SlamStageOptions& o) {
  auto& f = o.filter;
  t.describe_section("slam", "Rao-Blackwellised particle filter SLAM over the lidar scans.");
  t.add("slam", "enabled", &o.enabled, "Run the particle filter (false: the estimate is dead reckoning).");
  t.add("slam", "particles", &f.particles, "Number of particles.");
  t.add("slam", "seed", &o.seed, "Random seed; the same seed gives the same result for any thread count.");
  t.add("slam", "threads", &f.threads, "Worker threads over particles; 0 = all cores.");
  t.add("slam", "single_map", &f.single_map,
        "The source report's method: one shared map updated from the best particle (else one map per particle).");
  t.add("slam", "update_distance", &f.update_distance, "Odometry travel (m) before a filter update.");
  t.add("slam", "update_angle", &f.update_angle, "Odometry rotation (rad) before a filter update.");
  t.add("slam", "improved_proposal", &f.improved_proposal,
        "Sample from the Gaussian fitted to the scan-match surface (else jump to its best offset).");
  t.add("slam", "temperature", &f.temperature, "Weights use log-likelihood / temperature.");
  t.add("slam", "resample_threshold", &f.resample_threshold, "Resample when ESS < this fraction of the particles.");
  t.add_choice("slam", "resampling", &f.resampling, {"systematic", "stratified"}, "Resampling scheme.");
  t.add_choice("slam", "online_estimate", &f.online_estimate, {"best", "mean"},
               "trajectory_online.tum: best particle or weighted mean at each stamp.");
  t.add("slam", "snapshot_every", &o.snapshot_every, "Write snapshots/snapshot_<scan>.png every N scans; 0 = off.");
  t.add("slam", "resolution", &f.map.resolution, "Map cell size (m).");
  t.add("slam", "hit_logodds", &f.map.hit_logodds, "Log-odds added to a cell holding a beam end point.");
  t.add("slam", "miss_logodds", &f.map.miss_logodds, "Log-odds added to cells a beam passes through.");
  t.add("slam", "min_logodds", &f.map.min_logodds, "Lower clamp of a cell's log-odds.");
  t.add("slam", "max_logodds", &f.map.max_logodds, "Upper clamp of a cell's log-odds.");
  t.add("slam", "min_range", &f.map.min_range, "Shorter returns are invalid (m).");
  t.add("slam", "max_range", &f.map.max_range, "Longer returns clear free space up to here but add no hit (m).");
  t.add("slam", "invalid_clear_range", &f.map.invalid_clear_range,
        "Invalid / no-return beams clear free space this far (m); 0 = not at all.");
  t.add("slam", "max_clear_range", &f.map.max_clear_range,
        "No beam clears free space farther than this (m); 0 = up to max_range. Scan matching reads only "
        "occupied cells, so this trades far free space in the map image for map-update time.");
  t.add("slam", "match_beam_spacing", &f.match.beam_min_spacing, "Scan matching: min spacing of used end points (m).");
  t.add("slam", "match_beam_stride", &f.match.beam_stride, "Scan matching: use at most every n-th beam.");
  t.add("slam", "match_max_range", &f.match.max_range, "Scan matching: ignore longer beams (m).");
  t.add("slam", "search_xy", &f.match.search_xy, "Scan matching: translation window +- (m).");
  t.add("slam", "search_theta", &f.match.search_theta, "Scan matching: rotation window +- (rad).");
  t.add("slam", "theta_step", &f.match.theta_step, "Scan matching: rotation step (rad).");
  t.add("slam", "blur", &f.match.blur, "Scan matching: correlate with a 3x3-blurred map.");
  t.add("slam", "beam_gain", &f.match.beam_gain, "Grid stage: log-likelihood of a beam ending in an occupied cell.");
  t.add("slam", "refine_iterations", &f.match.refine_iterations, "Gauss-Newton refinement steps (0 = grid only).");
  t.add("slam", "beam_sigma", &f.match.beam_sigma, "Refinement: std of (1 - evidence) per end point.");
}

SlamStageResult run_slam_stage(const SlamStageOptions& o, const odometry::MotionNoise& noise,
                               const io::SensorLog& log, const std::vector<odometry::TimedPose>& odometry_at_scans,
                               const std::string& dir_in, bool quiet) {
  const auto t_start = Clock::now();
  SlamStageResult result;
  rbpf::RbpfOptions fo = o.filter;
  fo.seed = static_cast<unsigned long long>(o.seed);
  check_memory(fo, log, odometry_at_scans);
  rbpf::RbpfSlam slam(fo, noise);
  const std::string dir = dir_in + "/";
  fs::create_directories(dir);

  const std::size_t n = std::min(log.scans.size(), odometry_at_scans.size());
  Progress progress("slam", n, !quiet);
  std::size_t skipped = 0;
  std::vector<odometry::TimedPose> dead_reckoning;
  double last_t = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n && !g_stop_requested; ++i) {
    // File order, even where stamps run backwards (counted for the summary).
    const double t = odometry_at_scans[i].t;
    if (t < last_t) ++skipped;
    last_t = t;
    slam.process({t, odometry_at_scans[i].pose, log.scans[i]});
    dead_reckoning.push_back(odometry_at_scans[i]);
    if (o.snapshot_every > 0 && i % static_cast<std::size_t>(o.snapshot_every) == 0)
      write_snapshot(dir, i, slam, dead_reckoning);
    progress.update(i + 1);
    if (o.after_scan) o.after_scan(slam.stats().scans);
  }
  progress.finish();
  result.trajectory = slam.best_trajectory();
  if (result.trajectory.empty() && g_stop_requested) throw Interrupted("interrupted before the first scan");
  if (result.trajectory.empty()) io::fail(log.source, "no scans were processed by the SLAM stage");

  // Outputs.
  const auto& map = slam.best_map();
  result.map_geo = write_map_outputs(dir_in, map, dead_reckoning, result.trajectory);
  const auto& g = result.map_geo;
  io::write_tum(dir + "trajectory_online.tum", to_tum(slam.online_trajectory()),
                "online SLAM estimate (" + fo.online_estimate + " particle as known at each stamp)");

  const auto& st = slam.stats();
  Json j;
  j.begin_object();
  j.field("particles", double(slam.particle_count()))
      .field("single_map", fo.single_map)
      .field("scans_processed", double(st.scans))
      .field("scans_out_of_stamp_order", double(skipped))
      .field("updates", double(st.updates))
      .field("resample_count", double(st.resample_scans.size()))
      .field("match_points_per_update", st.updates > 1 ? double(st.match_points) / double(st.updates - 1) : 0.0)
      .field("refine_evaluations_per_match", st.matches ? double(st.refine_evaluations) / double(st.matches) : 0.0);
  j.key("resample_scans").begin_array();
  for (auto s : st.resample_scans) j.value(double(s));
  j.end_array();
  j.field("ess", st.ess);
  j.key("stage_seconds").begin_object();
  j.field("predict", st.seconds.predict)
      .field("match", st.seconds.match)
      .field("weight", st.seconds.weight)
      .field("resample", st.seconds.resample)
      .field("map_update", st.seconds.map_update);
  j.end_object();
  j.key("map").begin_object();
  j.field("resolution", g.resolution).field("width", double(g.width)).field("height", double(g.height));
  j.field("origin_x", g.origin_x).field("origin_y", g.origin_y).field("tiles", double(map.allocated_tiles()));
  j.field("all_particles_mib", double(slam.map_memory_bytes()) / (1024.0 * 1024.0));
  j.end_object();
  result.seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  j.field("seconds", result.seconds);
  j.end_object();
  result.summary_json = j.str();
  if (!quiet)
    std::cerr << "slam: " << st.scans << " scans, " << st.updates << " updates, " << st.resample_scans.size()
              << " resamplings, " << result.seconds << " s\n";
  return result;
}

}  // namespace slam::app
