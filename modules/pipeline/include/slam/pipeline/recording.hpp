#pragma once
#include <cstddef>
#include <vector>

#include "slam/io/sensor_log.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/pipeline/config.hpp"

namespace slam::pipeline {

/// A recorded run as the stages take it: the log, clipped to
/// [input] max_seconds, and the odometry pose at each of its stamps.
struct Recording {
  io::SensorLog log;
  /// The odometry pose at every lidar stamp (every encoder stamp without
  /// lidar): encoders + IMU for ECE276A data; for the other formats the
  /// platform's odometry interpolated at the scan stamps ([carmen] odometry,
  /// repair_reversing; a bag's IMU heading).
  std::vector<odometry::TimedPose> dead_reckoning;
  double path_length = 0;            ///< m, of the odometry
  std::size_t imu_fallback = 0;      ///< ECE276A encoder intervals without IMU samples
  double load_seconds = 0, odometry_seconds = 0;
};

/// Loads the [input] data with the [robot] mount, clips it and selects the
/// odometry as above. Throws io::InputError naming the file on bad input.
Recording load_recording(const Config& config);

}  // namespace slam::pipeline
