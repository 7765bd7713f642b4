#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "option_table.hpp"
#include "slam/io/map_image.hpp"
#include "slam/io/sensor_log.hpp"
#include "slam/odometry/motion_model.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/rbpf/grid_map.hpp"
#include "slam/rbpf/options.hpp"

namespace slam::app {

/// [slam]: the Rao-Blackwellised particle filter over the lidar scans.
struct SlamStageOptions {
  bool enabled = true;       ///< false: the estimate stays dead reckoning
  int seed = 1;              ///< copied into filter.seed (the option table binds ints)
  int snapshot_every = 0;    ///< write snapshots/snapshot_<scan>.png every this many scans; 0 = off
  std::string initial_map;   ///< a saved map (.gridmap / map_server .yaml) to continue; empty = a new map
  std::string initial_pose;  ///< "X,Y,YAW": where the log starts in initial_map; empty = global localization
  rbpf::RbpfOptions filter;  ///< every filter knob, with its defaults
  /// Called after each scan the filter processed, with the scans done so far
  /// (not an ini key: a hook for callers and tests).
  std::function<void(std::size_t)> after_scan;
};

void bind_slam_options(OptionTable& table, SlamStageOptions& o);

struct SlamStageResult {
  std::vector<odometry::TimedPose> trajectory;  ///< final best particle at every lidar stamp processed
  std::string summary_json;                     ///< a JSON object for summary.json's "slam" field
  io::GeoRef map_geo;                           ///< where map.png / map.pgm lie in the world
  double seconds = 0;
};

/// Runs the filter over every scan (odometry_at_scans[i] is the odometry pose
/// at scan i), stopping early on SIGINT, and writes into `dir`: map.png (map,
/// estimated path in red, dead reckoning in blue), map.pgm + map.yaml
/// (map_server), map.gridmap (MRPT COccupancyGridMap2D, gz), trajectory_online.tum
/// and, when enabled, snapshots/.
/// Writes map.png (the map, `estimate` in red, `dead_reckoning` in blue),
/// map.pgm + map.yaml (map_server) and map.gridmap (MRPT, gz) into `dir`;
/// returns where the images lie in the world.
io::GeoRef write_map_outputs(const std::string& dir, const rbpf::GridMap& map,
                             const std::vector<odometry::TimedPose>& dead_reckoning,
                             const std::vector<odometry::TimedPose>& estimate);

struct InitialMap;

/// With `initial` (a saved map and the first scan's pose in it), the filter
/// continues that map in its frame.
SlamStageResult run_slam_stage(const SlamStageOptions& o, const odometry::MotionNoise& noise,
                               const io::SensorLog& log, const std::vector<odometry::TimedPose>& odometry_at_scans,
                               const std::string& dir, bool quiet, const InitialMap* initial = nullptr);

}  // namespace slam::app
