#pragma once
#include <vector>

#include "slam/io/sensor_log.hpp"
#include "slam/odometry/wheel_odometry.hpp"

namespace slam::odometry {

/// The odometry pose at each scan of a log without wheel encoders (CARMEN,
/// rawlog): the platform's odometry reports interpolated at the scan stamp
/// when `prefer_reports` (they can lead the pose stored with the scan, as in
/// the derived FR079 and ACES logs) or when the scans carry no pose, else the
/// pose stored with each scan. `repair_reversing` as in
/// from_odometry_observations. With `use_imu` and IMU samples the reports'
/// heading changes come from the gyro (with_imu_heading, low-passed at
/// imu_cutoff_hz). Where most scan stamps repeat, the reports cannot be placed
/// and the stored poses are used. Repairs, IMU gaps and that fallback are
/// reported in log.warnings.
/// Throws io::InputError when the log has no odometry at all.
std::vector<TimedPose> odometry_at_scans(io::SensorLog& log, bool prefer_reports, bool repair_reversing,
                                         bool use_imu = false, double imu_cutoff_hz = 0);

}  // namespace slam::odometry
