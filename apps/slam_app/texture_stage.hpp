#pragma once
#include <string>
#include <vector>

#include "option_table.hpp"
#include "slam/io/map_image.hpp"
#include "slam/io/sensor_log.hpp"
#include "slam/odometry/wheel_odometry.hpp"

namespace slam::app {

/// [texture]: the floor texture map (and optional 3-D exports) from the
/// RGB-D frames; runs when [input] use_camera is on.
struct TextureStageOptions {
  std::string trajectory;            ///< TUM file to texture with (e.g. ground truth); empty = the SLAM estimate
  double rgb_pair_tolerance = 0.05;  ///< s; disparity frames without an RGB frame this close are skipped
  int stride = 2;
  double min_depth = 0.4, max_depth = 5.0;
  std::string floor_method = "ransac";  ///< ransac | height
  double height_threshold = 0.05;
  double ransac_band = 0.15, ransac_distance = 0.02, ransac_max_tilt_deg = 15.0;
  double resolution = 0.05;  ///< m per cell when no occupancy map gives the grid
  double margin = 5.0;       ///< m around the trajectory when no occupancy map gives the grid
  bool weight_by_distance = true;
  bool rgb_motion_compensation = true;
  std::string paint_cells = "free";  ///< all | known | free: which occupancy-map cells the texture may paint
  int threads = 2;
  bool export_3d = false;
  double voxel_leaf = 0.02;
  double octomap_resolution = 0.05, octomap_max_range = 5.0, octomap_lidar_max_range = 10.0;
  int lidar_scan_step = 5;
};

void bind_texture_options(OptionTable& table, TextureStageOptions& o);

struct TextureStageResult {
  std::string summary_json;  ///< a JSON object for summary.json's "texture" field
  std::vector<std::string> warnings;  ///< frames asked for but not textured, and why
  double seconds = 0;
};

/// Textures the run's frames with `estimate` (or the [texture] trajectory),
/// on the grid of `occupancy` when given (the SLAM map, so texture and map
/// align cell for cell), else (and always with a [texture] trajectory, which
/// may be in another frame) on a grid fitted to the trajectory plus the margin.
/// `occupancy_cells` (map.pgm's pixels on that grid) limit the cells painted
/// ([texture] paint_cells). Writes texture.png (RGBA; cells never seen have alpha 0),
/// texture.yaml, texture_path.png, and with export_3d floor.pcd, cloud.pcd,
/// map.bt, map_color.ot into `dir`.
TextureStageResult run_texture_stage(const TextureStageOptions& o, const io::SensorLog& log,
                                     const std::vector<odometry::TimedPose>& estimate, const io::GeoRef* occupancy,
                                     const std::vector<std::uint8_t>* occupancy_cells, const std::string& dir,
                                     bool quiet);

}  // namespace slam::app
