#pragma once
#include <vector>

#include "slam/io/map_image.hpp"
#include "slam/io/sensor_log.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/pipeline/stage_options.hpp"
#include "stage.hpp"

namespace slam::rbpf {
class GridMap;
}

namespace slam::pipeline {

struct RefineStageResult {
  std::vector<odometry::TimedPose> trajectory;  ///< one refined pose per input pose, same stamps
  Json summary;                                 ///< summary.json's "refine" object
  io::GeoRef map_geo;                           ///< where the rebuilt map lies
  std::vector<std::uint8_t> map_cells;          ///< its map.pgm's pixels
  double seconds = 0, map_seconds = 0;
};

/// Refines `estimate` (one pose per scan of `log`, in scan order) with the
/// pose graph, the odometry predicting and pulling the matches; then, since
/// a map belongs to its trajectory, rebuilds the map on the refined one (the
/// scans the filter would insert, with its map options) and writes it
/// (write_map_outputs); on `base_map` when the filter continued a saved one.
RefineStageResult run_refine_stage(const RefineStageOptions& o, const rbpf::RbpfOptions& mapping,
                                   const io::SensorLog& log, const std::vector<odometry::TimedPose>& estimate,
                                   const std::vector<odometry::TimedPose>& odometry, const RunContext& run,
                                   const rbpf::GridMap* base_map = nullptr);

}  // namespace slam::pipeline
