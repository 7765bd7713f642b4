#pragma once
#include <atomic>
#include <cstddef>
#include <stdexcept>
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

/// Thrown when a stop request leaves nothing to write (it came while the
/// data was loading): the run ends without outputs, and no input is blamed.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads the [input] data with the [robot] mount, clips it, checks it
/// (io::check_log) and selects the odometry as above; impossible odometry
/// steps ([odometry] max_speed) are warned about in log.warnings. Throws
/// io::InputError naming the file on bad input, Interrupted when `stop` was
/// set while loading.
Recording load_recording(const Config& config, const std::atomic<bool>* stop = nullptr);

}  // namespace slam::pipeline
