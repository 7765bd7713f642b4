#include "slam_stage.hpp"

#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/serialization/CArchive.h>

#include <chrono>
#include <cmath>
#include <filesystem>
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

void write_gridmap(const std::string& path, const rbpf::GridMap& map) {
  io::AtomicFile file(path);
  {
    mrpt::io::CFileGZOutputStream out(file.temp_path());
    if (!out.fileOpenCorrectly()) io::fail(path, "cannot open for writing");
    const auto grid = map.to_mrpt();
    mrpt::serialization::archiveFrom(out) << grid;
  }
  file.commit();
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

SlamStageResult run_slam_stage(const SlamStageOptions& o, const odometry::MotionNoise& noise,
                               const io::SensorLog& log, const std::vector<odometry::TimedPose>& odometry_at_scans,
                               const std::string& dir_in, bool quiet) {
  const auto t_start = Clock::now();
  SlamStageResult result;
  const rbpf::RbpfOptions& fo = o.filter;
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
    try {
      slam.process({t, odometry_at_scans[i].pose, log.scans[i]});
    } catch (const std::exception& e) {
      io::fail(log.source, "scan " + std::to_string(i) + " (t = " + std::to_string(t) + " s): " + e.what());
    }
    dead_reckoning.push_back(odometry_at_scans[i]);
    if (o.snapshot_every > 0 && i % static_cast<std::size_t>(o.snapshot_every) == 0)
      write_snapshot(dir, i, slam, dead_reckoning);
    progress.update(i + 1);
    if (o.after_scan) o.after_scan(slam.stats().scans);
  }
  progress.finish();
  result.trajectory = slam.best_trajectory();
  if (result.trajectory.empty()) io::fail(log.source, "no scans were processed by the SLAM stage");

  // Outputs.
  const auto& map = slam.best_map();
  result.map_geo = write_map_outputs(dir, map, dead_reckoning, result.trajectory);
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
