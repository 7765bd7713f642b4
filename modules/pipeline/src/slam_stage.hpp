#pragma once
#include <vector>

#include "slam/io/map_image.hpp"
#include "slam/io/sensor_log.hpp"
#include "slam/odometry/motion_model.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/pipeline/stage_options.hpp"
#include "stage.hpp"

namespace slam::pipeline {

struct SlamStageResult {
  std::vector<odometry::TimedPose> trajectory;  ///< final best particle at every lidar stamp processed
  Json summary;                                 ///< summary.json's "slam" object
  io::GeoRef map_geo;                           ///< where map.png / map.pgm lie in the world
  double seconds = 0;
};

/// Runs the filter over the scans in file order (odometry_at_scans[i] is the
/// odometry pose at scan i), stopping early when asked, and writes into the
/// output folder the map (write_map_outputs), trajectory_online.tum and,
/// when enabled, snapshots/. An error at a scan names the log and the scan.
struct InitialMap;

/// With `initial` (a saved map and the first scan's pose in it, [slam]
/// initial_map), the filter continues that map in its frame.
SlamStageResult run_slam_stage(const SlamStageOptions& o, const odometry::MotionNoise& noise,
                               const io::SensorLog& log, const std::vector<odometry::TimedPose>& odometry_at_scans,
                               const RunContext& run, const InitialMap* initial = nullptr);

}  // namespace slam::pipeline
