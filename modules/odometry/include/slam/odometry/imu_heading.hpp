#pragma once
#include <mrpt/obs/CObservationIMU.h>

#include <vector>

#include "slam/odometry/wheel_odometry.hpp"

namespace slam::odometry {

/// Odometry reports (in time order) with each heading change replaced by the
/// IMU's z-axis rate, low-passed (zero-phase, `cutoff_hz`; <= 0: raw) and
/// integrated over the interval; each increment keeps the odometry's own
/// translation, in the frame of the new heading. A gyro measures turning far
/// better than wheels that slip, as with the course robot's encoders.
/// Intervals the IMU samples do not span keep the odometry's heading change;
/// `fallback` counts them.
std::vector<TimedPose> with_imu_heading(const std::vector<TimedPose>& reports,
                                        const std::vector<mrpt::obs::CObservationIMU::Ptr>& imu, double cutoff_hz,
                                        std::size_t* fallback = nullptr);

}  // namespace slam::odometry
