#include "texture_stage.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "json.hpp"
#include "pipeline.hpp"
#include "progress.hpp"
#include "slam/io/error.hpp"
#include "slam/io/tum.hpp"
#include "slam/texture/texture_builder.hpp"

namespace slam::app {

void bind_texture_options(OptionTable& t, TextureStageOptions& o) {
  t.describe_section("texture", "Floor texture map from the RGB-D frames (with [input] use_camera = true).");
  t.add_path("texture", "trajectory", &o.trajectory,
             "TUM trajectory to texture with (e.g. the ground truth); empty = the final SLAM estimate.");
  t.add("texture", "rgb_pair_tolerance", &o.rgb_pair_tolerance,
        "Seconds: a disparity frame pairs with the nearest RGB frame this close; others are skipped and counted.");
  t.add("texture", "stride", &o.stride, "Use every n-th depth pixel in both directions (bounds the work).");
  t.add("texture", "min_depth", &o.min_depth, "Depth readings nearer than this (m) are dropped.");
  t.add("texture", "max_depth", &o.max_depth, "Depth readings farther than this (m) are dropped.");
  t.add_choice("texture", "floor_method", &o.floor_method, {"ransac", "height"},
               "ransac: fit the floor plane per frame in the body frame (right on ramps); height: |world z| < "
               "height_threshold (the report's method).");
  t.add("texture", "height_threshold", &o.height_threshold, "Height method: floor points have |z| below this (m).");
  t.add("texture", "ransac_band", &o.ransac_band, "RANSAC fits points with |body z| below this (m).");
  t.add("texture", "ransac_distance", &o.ransac_distance, "RANSAC inlier distance to the plane (m).");
  t.add("texture", "ransac_max_tilt_deg", &o.ransac_max_tilt_deg, "Floor plane normal within this of body z.");
  t.add("texture", "resolution", &o.resolution, "Cell size (m) when no occupancy map sets the grid.");
  t.add("texture", "margin", &o.margin, "Metres around the trajectory when no occupancy map sets the grid.");
  t.add("texture", "weight_by_distance", &o.weight_by_distance,
        "Weigh colour samples by 1/depth^2 (near views are sharper); false = plain mean.");
  t.add("texture", "rgb_motion_compensation", &o.rgb_motion_compensation,
        "Register colours where the camera stood at the RGB frame's own stamp (the robot moves between the "
        "disparity and RGB stamps); false = as if both were taken at the disparity stamp.");
  t.add_choice("texture", "paint_cells", &o.paint_cells, {"all", "known", "free"},
               "Which cells of the occupancy map the floor texture may paint: free (a pose error cannot smear the "
               "floor into walls or beyond them), known (free or occupied), or all.");
  t.add("texture", "threads", &o.threads, "Worker threads over frames (the result does not depend on it).");
  t.add("texture", "export_3d", &o.export_3d, "Also write floor.pcd, cloud.pcd, map.bt and map_color.ot.");
  t.add("texture", "voxel_leaf", &o.voxel_leaf, "VoxelGrid leaf (m) of floor.pcd and cloud.pcd.");
  t.add("texture", "octomap_resolution", &o.octomap_resolution, "Leaf size (m) of map.bt and map_color.ot.");
  t.add("texture", "octomap_max_range", &o.octomap_max_range, "Camera rays are cut at this range (m).");
  t.add("texture", "octomap_lidar_max_range", &o.octomap_lidar_max_range, "Lidar rays are cut at this range (m).");
  t.add("texture", "lidar_scan_step", &o.lidar_scan_step, "Every n-th lidar scan goes into map.bt.");
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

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

texture::TextureOptions builder_options(const TextureStageOptions& o) {
  texture::TextureOptions t;
  t.cloud.stride = o.stride;
  t.cloud.min_depth = o.min_depth;
  t.cloud.max_depth = o.max_depth;
  t.floor.method = o.floor_method;
  t.floor.height_threshold = o.height_threshold;
  t.floor.band = o.ransac_band;
  t.floor.distance = o.ransac_distance;
  t.floor.max_tilt_deg = o.ransac_max_tilt_deg;
  t.weight_by_distance = o.weight_by_distance;
  t.rgb_motion_compensation = o.rgb_motion_compensation;
  t.threads = o.threads;
  t.export_3d = o.export_3d;
  t.voxel_leaf = o.voxel_leaf;
  t.octomap.resolution = o.octomap_resolution;
  t.octomap.max_range = o.octomap_max_range;
  t.octomap.lidar_max_range = o.octomap_lidar_max_range;
  t.lidar_scan_step = o.lidar_scan_step;
  return t;
}

io::Polyline path_line(const std::vector<io::TumPose>& traj) {
  io::Polyline l;
  l.rgb = {220, 0, 0};
  l.thickness = 3;
  for (const auto& p : traj) l.xy.emplace_back(p.pose.x(), p.pose.y());
  return l;
}

// The viewing image: the texture over light grey (never-seen cells), enlarged to read on a
// screen, with the trajectory and a scale bar. texture.png stays one pixel per cell, as its yaml says.
void write_texture_path(const std::string& path, const texture::TextureMap& map, const io::Polyline& line) {
  std::vector<std::uint8_t> alpha;
  io::ColorImage img = map.image(&alpha);
  for (std::size_t c = 0; c < alpha.size(); ++c)
    if (!alpha[c]) img.rgb[3 * c] = img.rgb[3 * c + 1] = img.rgb[3 * c + 2] = 205;
  const int scale = io::view_scale(map.geo());
  const io::GeoRef view = io::scaled(map.geo(), scale);
  img = io::upscale(img, scale);
  io::draw_polylines(img, view, {line});
  io::draw_scale_bar(img, view);
  io::write_color_png(path, img);
}

}  // namespace

TextureStageResult run_texture_stage(const TextureStageOptions& o, const io::SensorLog& log,
                                     const std::vector<odometry::TimedPose>& estimate, const io::GeoRef* occupancy,
                                     const std::vector<std::uint8_t>* occupancy_cells, const std::string& dir,
                                     bool quiet) {
  const auto t0 = Clock::now();
  const auto traj = trajectory_for(o, estimate);
  texture::PairingStats pairing;
  const auto jobs = texture::make_jobs(log.rgbd, traj, o.rgb_pair_tolerance, &pairing);
  const auto line = path_line(traj);
  // The occupancy map lives in the estimate's frame; a trajectory from a file
  // (e.g. ground truth) may not, so it gets a grid of its own.
  const bool on_map = occupancy && o.trajectory.empty();
  const io::GeoRef geo = on_map ? *occupancy : io::fit_georef({line}, o.resolution, o.margin);

  texture::TextureBuilder builder(geo, builder_options(o));
  const bool masked = on_map && occupancy_cells && o.paint_cells != "all" &&
                      occupancy_cells->size() == static_cast<std::size_t>(geo.width) * geo.height;
  if (masked) {
    std::vector<std::uint8_t> paintable(occupancy_cells->size());
    for (std::size_t i = 0; i < paintable.size(); ++i) {
      const std::uint8_t v = (*occupancy_cells)[i];  // map_server trinary: 0 occupied, 254 free, 205 unknown
      paintable[i] = o.paint_cells == "free" ? v == 254 : v != 205;
    }
    builder.set_paint_mask(std::move(paintable));
  }
  {
    Progress progress("texture", jobs.size(), !quiet);
    builder.add_frames(jobs, [&](std::size_t done) { progress.update(done); }, &g_stop_requested);
  }
  builder.add_lidar(log.scans, traj);

  const auto tw = Clock::now();
  const auto d = std::filesystem::path(dir);
  builder.map().write((d / "texture.png").string(), (d / "texture.yaml").string());
  write_texture_path((d / "texture_path.png").string(), builder.map(), line);
  const double write_2d_s = seconds_since(tw);
  builder.write_3d(dir);

  const auto& s = builder.stats();
  TextureStageResult r;
  r.seconds = seconds_since(t0);
  Json j;
  j.begin_object();
  j.field("trajectory", o.trajectory.empty() ? std::string("estimate") : o.trajectory);
  j.field("floor_method", o.floor_method);
  j.field("rgbd_frames", double(pairing.frames))
      .field("unpaired_frames", double(pairing.unpaired))
      .field("frames_outside_trajectory", double(pairing.outside_trajectory))
      .field("frames_textured", double(s.frames))
      .field("frames_without_floor", double(s.frames_without_floor))
      .field("floor_samples", double(s.floor_points))
      .field("paint_cells", masked ? o.paint_cells : std::string("all"))
      .field("masked_samples", double(s.masked_samples))
      .field("points", double(s.cloud.points))
      .field("pixels_invalid_disparity", double(s.cloud.invalid_disparity))
      .field("pixels_out_of_range", double(s.cloud.out_of_range))
      .field("pixels_outside_rgb", double(s.cloud.outside_rgb))
      .field("observed_cells", double(builder.map().observed_cells()));
  j.key("grid").begin_object();
  j.field("from_occupancy_map", on_map)
      .field("resolution", geo.resolution)
      .field("origin_x", geo.origin_x)
      .field("origin_y", geo.origin_y)
      .field("width", double(geo.width))
      .field("height", double(geo.height));
  j.end_object();
  j.field("frames_s", s.frames_seconds)
      .field("frames_per_s", s.frames_seconds > 0 ? double(s.frames) / s.frames_seconds : 0.0)
      .field("frames_cpu_s", s.frames_cpu_seconds)
      .field("cpu_ms_per_frame", s.frames > 0 ? 1000.0 * s.frames_cpu_seconds / double(s.frames) : 0.0)
      .field("write_2d_s", write_2d_s);
  j.field("export_3d", o.export_3d);
  if (o.export_3d) {
    j.field("export_3d_gather_s", s.export_3d_seconds)
        .field("export_3d_write_s", builder.write_3d_seconds())
        .field("lidar_scans_in_octomap", double(s.lidar_scans));
  }
  j.field("total_s", r.seconds);
  j.end_object();
  r.summary_json = j.str();
  if (pairing.unpaired > 0)
    r.warnings.push_back("texture: " + std::to_string(pairing.unpaired) + " of " + std::to_string(pairing.frames) +
                         " RGB-D frames have no RGB frame within " + std::to_string(o.rgb_pair_tolerance) +
                         " s ([texture] rgb_pair_tolerance) and were skipped");
  if (pairing.outside_trajectory > 0)
    r.warnings.push_back("texture: " + std::to_string(pairing.outside_trajectory) + " of " +
                         std::to_string(pairing.frames) +
                         " RGB-D frames lie outside the trajectory's time span and were skipped");
  if (s.frames == 0)
    r.warnings.push_back("texture: no frame was textured; texture.png is empty" +
                         std::string(o.export_3d ? " and the 3-D exports hold lidar rays only" : ""));
  if (!quiet)
    std::cerr << "texture: " << s.frames << " frames (" << pairing.unpaired << " unpaired, "
              << pairing.outside_trajectory << " outside the trajectory), " << builder.map().observed_cells()
              << " cells, " << (s.frames_seconds > 0 ? double(s.frames) / s.frames_seconds : 0.0) << " frames/s\n";
  return r;
}

}  // namespace slam::app
