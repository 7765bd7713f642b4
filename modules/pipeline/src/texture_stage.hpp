#pragma once
#include <string>
#include <vector>

#include "slam/io/map_image.hpp"
#include "slam/io/sensor_log.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/pipeline/stage_options.hpp"
#include "stage.hpp"

namespace slam::pipeline {

struct TextureStageResult {
  Json summary;  ///< summary.json's "texture" object
  double seconds = 0;
};

/// Textures the run's frames with `estimate` (or the [texture] trajectory),
/// on the grid of `occupancy` when given (the SLAM map, so texture and map
/// align cell for cell), else (and always with a [texture] trajectory, which
/// may be in another frame) on a grid fitted to the trajectory plus the margin. Writes texture.png (RGBA; cells never seen have alpha 0),
/// texture.yaml, texture_path.png, and with export_3d floor.pcd, cloud.pcd,
/// map.bt, map_color.ot into the output folder. Frames are processed on the
/// caller's arena and merged in order; a set stop ends the frames early.
TextureStageResult run_texture_stage(const TextureStageOptions& o, const io::SensorLog& log,
                                     const std::vector<odometry::TimedPose>& estimate, const io::GeoRef* occupancy,
                                     const RunContext& run);

}  // namespace slam::pipeline
