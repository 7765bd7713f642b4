#pragma once
#include <string>
#include <vector>

#include "slam/io/map_image.hpp"
#include "slam/io/sensor_log.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/texture/texture_builder.hpp"

namespace slam::app {

/// [texture]: the floor texture map (and optional 3-D exports) from the
/// RGB-D frames; runs when [input] use_camera is on.
struct TextureStageOptions {
  std::string trajectory;
  double rgb_pair_tolerance = 0.05;
  double resolution = 0.05, margin = 5.0;
  texture::TextureOptions builder;
};

template <class Keys>
void declare_options(Keys& k, TextureStageOptions& o) {
  k.path("trajectory", o.trajectory, "TUM trajectory to texture with (e.g. the ground truth); empty = the final SLAM estimate.");
  k.add("rgb_pair_tolerance", o.rgb_pair_tolerance, "Seconds: a disparity frame pairs with the nearest RGB frame this close; others are skipped and counted.");
  k.add("resolution", o.resolution, "Cell size (m) when no occupancy map sets the grid.");
  k.add("margin", o.margin, "Metres around the trajectory when no occupancy map sets the grid.");
  declare_options(k, o.builder);
}

struct TextureStageResult {
  std::string summary_json;  ///< a JSON object for summary.json's "texture" field
  double seconds = 0;
};

/// Textures the run's frames with `estimate` (or the [texture] trajectory),
/// on the grid of `occupancy` when given (the SLAM map, so texture and map
/// align cell for cell), else (and always with a [texture] trajectory, which
/// may be in another frame) on a grid fitted to the trajectory plus the margin. Writes texture.png (RGBA; cells never seen have alpha 0),
/// texture.yaml, texture_path.png, and with export_3d floor.pcd, cloud.pcd,
/// map.bt, map_color.ot into `dir`.
TextureStageResult run_texture_stage(const TextureStageOptions& o, const io::SensorLog& log,
                                     const std::vector<odometry::TimedPose>& estimate, const io::GeoRef* occupancy,
                                     const std::string& dir, bool quiet);

}  // namespace slam::app
