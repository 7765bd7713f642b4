#include "texture_stage.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "progress.hpp"
#include "slam/io/error.hpp"
#include "slam/io/tum.hpp"
#include "slam/texture/texture_builder.hpp"

namespace slam::pipeline {
namespace {

std::vector<io::TumPose> trajectory_for(const TextureStageOptions& o, const std::vector<odometry::TimedPose>& estimate) {
  std::vector<io::TumPose> traj;
  if (!o.trajectory.empty()) {
    traj = io::read_tum(o.trajectory);
    if (traj.empty()) io::fail(o.trajectory, "trajectory has no poses");
  } else {
    for (const auto& p : estimate) traj.push_back({p.t, mrpt::poses::CPose3D(p.pose)});
  }
  std::stable_sort(traj.begin(), traj.end(), [](const io::TumPose& a, const io::TumPose& b) { return a.t < b.t; });
  return traj;
}

io::Polyline path_line(const std::vector<io::TumPose>& traj) {
  io::Polyline l;
  l.rgb = {220, 0, 0};
  l.thickness = 2;
  for (const auto& p : traj) l.xy.emplace_back(p.pose.x(), p.pose.y());
  return l;
}

// The texture over light grey (never-seen cells), with the trajectory on top.
void write_texture_path(const std::string& path, const texture::TextureMap& map, const io::Polyline& line) {
  std::vector<std::uint8_t> alpha;
  io::ColorImage img = map.image(&alpha);
  for (std::size_t c = 0; c < alpha.size(); ++c)
    if (!alpha[c]) img.rgb[3 * c] = img.rgb[3 * c + 1] = img.rgb[3 * c + 2] = 205;
  io::draw_polylines(img, map.geo(), {line});
  io::write_color_png(path, img);
}

/// summary.json's "texture" object.
Json texture_summary(const TextureStageOptions& o, const texture::PairingStats& pairing,
                     const texture::TextureBuilder& builder, const io::GeoRef& geo, bool on_map, double write_2d_s) {
  const auto& s = builder.stats();
  Json j;
  j["trajectory"] = o.trajectory.empty() ? std::string("estimate") : o.trajectory;
  j["floor_method"] = o.builder.floor.method;
  j["rgbd_frames"] = pairing.frames;
  j["unpaired_frames"] = pairing.unpaired;
  j["frames_outside_trajectory"] = pairing.outside_trajectory;
  j["frames_textured"] = s.frames;
  j["frames_without_floor"] = s.frames_without_floor;
  j["floor_samples"] = s.floor_points;
  j["points"] = s.cloud.points;
  j["pixels_invalid_disparity"] = s.cloud.invalid_disparity;
  j["pixels_out_of_range"] = s.cloud.out_of_range;
  j["pixels_outside_rgb"] = s.cloud.outside_rgb;
  j["observed_cells"] = builder.map().observed_cells();
  j["grid"] = {{"from_occupancy_map", on_map}, {"resolution", geo.resolution}, {"origin_x", geo.origin_x},
               {"origin_y", geo.origin_y},     {"width", geo.width},           {"height", geo.height}};
  j["frames_s"] = s.frames_seconds;
  j["frames_per_s"] = s.frames_seconds > 0 ? double(s.frames) / s.frames_seconds : 0.0;
  j["frames_cpu_s"] = s.frames_cpu_seconds;
  j["cpu_ms_per_frame"] = s.frames > 0 ? 1000.0 * s.frames_cpu_seconds / double(s.frames) : 0.0;
  j["write_2d_s"] = write_2d_s;
  j["export_3d"] = o.builder.export_3d;
  if (o.builder.export_3d) {
    j["export_3d_gather_s"] = s.export_3d_seconds;
    j["export_3d_write_s"] = builder.write_3d_seconds();
    j["lidar_scans_in_octomap"] = s.lidar_scans;
  }
  return j;
}

}  // namespace

TextureStageResult run_texture_stage(const TextureStageOptions& o, const io::SensorLog& log,
                                     const std::vector<odometry::TimedPose>& estimate, const io::GeoRef* occupancy,
                                     const RunContext& run) {
  const auto t0 = Clock::now();
  const auto traj = trajectory_for(o, estimate);
  texture::PairingStats pairing;
  const auto jobs = texture::make_jobs(log.rgbd, traj, o.rgb_pair_tolerance, &pairing);
  const auto line = path_line(traj);
  // The occupancy map lives in the estimate's frame; a trajectory from a file
  // (e.g. ground truth) may not, so it gets a grid of its own.
  const bool on_map = occupancy && o.trajectory.empty();
  const io::GeoRef geo = on_map ? *occupancy : io::fit_georef({line}, o.resolution, o.margin);

  texture::TextureBuilder builder(geo, o.builder);
  {
    Progress progress("texture", jobs.size(), !run.quiet);
    builder.add_frames(jobs, [&](std::size_t done) { progress.update(done); }, run.stop);
  }
  builder.add_lidar(log.scans, traj);

  const auto tw = Clock::now();
  const auto d = std::filesystem::path(run.dir);
  builder.map().write((d / "texture.png").string(), (d / "texture.yaml").string());
  write_texture_path((d / "texture_path.png").string(), builder.map(), line);
  const double write_2d_s = seconds_since(tw);
  builder.write_3d(run.dir);

  TextureStageResult r;
  r.summary = texture_summary(o, pairing, builder, geo, on_map, write_2d_s);
  r.seconds = seconds_since(t0);
  r.summary["total_s"] = r.seconds;
  const auto& s = builder.stats();
  if (!run.quiet)
    std::cerr << "texture: " << s.frames << " frames (" << pairing.unpaired << " unpaired, "
              << pairing.outside_trajectory << " outside the trajectory), " << builder.map().observed_cells()
              << " cells, " << (s.frames_seconds > 0 ? double(s.frames) / s.frames_seconds : 0.0) << " frames/s\n";
  return r;
}

}  // namespace slam::pipeline
