#pragma once
#include <mrpt/poses/CPose2D.h>

#include <string>
#include <vector>

#include "localize_stage.hpp"
#include "slam/io/sensor_log.hpp"
#include "slam/odometry/motion_model.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/rbpf_slam/grid_map.hpp"
#include "slam/rbpf_slam/options.hpp"

namespace slam::pipeline {

/// A saved map to continue ([slam] initial_map) and where the new log starts in it.
struct InitialMap {
  rbpf_slam::GridMap map;
  mrpt::poses::CPose2D pose;  ///< the first scan's pose in the map's frame
  std::string found_by;       ///< "initial_pose" (refined on the map) or "global localization"
  double seconds = 0;
};

/// Reads the map (its resolution must be the filter's: an error otherwise),
/// turns it into the filter's log-odds grid, and finds the first scan's
/// pose: from `initial_pose` ("X,Y,YAW", checked against the map) tracked
/// to convergence and back, or by global localization when it is empty.
/// Throws io::InputError / std::runtime_error with the file or key and the
/// problem (a log that never localizes on the map included).
InitialMap load_initial_map(const std::string& path, const std::string& initial_pose, const rbpf_slam::MapOptions& map,
                            const LocalizeStageOptions& localize, const odometry::MotionNoise& noise,
                            const io::SensorLog& log, const std::vector<odometry::TimedPose>& odometry_at_scans,
                            std::vector<std::string>& warnings);

/// The log-odds grid of an occupancy map (cells never seen stay unknown),
/// clamped to the filter's bounds; origins off the filter's cell lattice
/// are snapped to it (with a warning).
rbpf_slam::GridMap grid_from_occupancy(const io::OccupancyGrid& grid, const rbpf_slam::MapOptions& map,
                                  std::vector<std::string>& warnings);

}  // namespace slam::pipeline
