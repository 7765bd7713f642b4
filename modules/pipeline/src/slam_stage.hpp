#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "slam/io/map_image.hpp"
#include "slam/io/sensor_log.hpp"
#include "slam/odometry/motion_model.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/rbpf/grid_map.hpp"
#include "slam/rbpf/options.hpp"

namespace slam::app {

/// [slam]: the Rao-Blackwellised particle filter over the lidar scans.
struct SlamStageOptions {
  bool enabled = true;
  int snapshot_every = 0;
  rbpf::RbpfOptions filter;
  /// Called after each scan the filter processed, with the scans done so far
  /// (not an ini key: a hook for callers and tests).
  std::function<void(std::size_t)> after_scan;
};

template <class Keys>
void declare_options(Keys& k, SlamStageOptions& o) {
  k.add("enabled", o.enabled, "Run the particle filter (false: the estimate is dead reckoning).");
  declare_options(k, o.filter);
  k.add("snapshot_every", o.snapshot_every, "Write snapshots/snapshot_<scan>.png every N scans; 0 = off.");
}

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

SlamStageResult run_slam_stage(const SlamStageOptions& o, const odometry::MotionNoise& noise,
                               const io::SensorLog& log, const std::vector<odometry::TimedPose>& odometry_at_scans,
                               const std::string& dir, bool quiet);

}  // namespace slam::app
