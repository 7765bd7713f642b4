#pragma once
#include <mrpt/poses/CPose2D.h>

#include <string>
#include <vector>

#include "slam/io/sensor_log.hpp"

namespace slam::odometry {

struct OdometryOptions {
  double meters_per_tick = 0.0022;  ///< wheel travel per encoder tick
  double track_width = 0.476;       ///< m; yaw rate from the wheels where the IMU has no data
  bool use_imu = true;              ///< yaw rate from the IMU z axis (else from the wheels)
  double imu_cutoff_hz = 10.0;      ///< low-pass cut-off for the gyro; <= 0 disables
  /// m/s; no wheel of the robots we serve turns faster. An encoder interval
  /// whose ticks imply more (a corrupt sample: a million ticks in 25 ms)
  /// takes the previous interval's wheel speeds instead, and is counted.
  double max_speed = 10.0;
};

/// What motion_steps had to make up for.
struct MotionStats {
  std::size_t imu_fallback_steps = 0;  ///< intervals whose yaw rate came from the wheels (no IMU cover)
  std::size_t clipped_steps = 0;       ///< intervals faster than max_speed, held at the previous speeds
  double max_clipped_speed = 0;        ///< m/s, the fastest of those
  double first_clipped_t = 0;          ///< s, stamp of the first of those
};

/// OdometryOptions' ini keys ([odometry]), each with its one line of doc.
template <class Keys>
void declare_options(Keys& k, OdometryOptions& o) {
  k.add("meters_per_tick", o.meters_per_tick, "Wheel travel per encoder tick.");
  k.add("track_width", o.track_width, "Effective track width; gives the yaw rate from the wheels where the IMU has no samples.");
  k.add("imu_cutoff_hz", o.imu_cutoff_hz, "Gyro low-pass cut-off (zero-phase); 0 disables. Also for a ROS bag's IMU.");
  k.add("max_speed", o.max_speed,
        "Fastest possible wheel speed (m/s). Faster encoder intervals (corrupt counts) keep the previous speeds, "
        "faster odometry steps (CARMEN, rawlog, ROS bags) count as no motion; both are warned about, and more than "
        "5 % of impossible encoder intervals is an error.");
}

/// Motion over one encoder interval (t - dt, t].
struct MotionStep {
  double t = 0, dt = 0;
  double v = 0;  ///< m/s, mean of right and left wheel speeds
  double w = 0;  ///< rad/s
  bool yaw_from_imu = false;
};

struct TimedPose {
  double t = 0;
  mrpt::poses::CPose2D pose;
};

/// Zero-phase second-order Butterworth low-pass (forward and backward), at
/// the samples' median rate. Offline data, so no lag is the right trade.
std::vector<double> lowpass(const std::vector<double>& t, const std::vector<double>& x, double cutoff_hz);

/// Linear speed from the encoders (right = (FR+RR)/2, left = (FL+RL)/2) and
/// yaw rate from the low-passed IMU z gyro, averaged over each encoder
/// interval. Intervals not fully covered by IMU samples (the real IMU starts
/// ~0.3 s late and ends ~2 s early) take the wheels' yaw rate
/// (right - left)/track_width instead. A wheel speed above max_speed
/// (ticks over the interval, or over the median interval when stamps bunch)
/// is physically impossible: that interval keeps the previous interval's
/// wheel speeds. `stats` (optional) counts both.
std::vector<MotionStep> motion_steps(const io::SensorLog& log, const OdometryOptions& o,
                                     MotionStats* stats = nullptr);

/// Turns motion_steps' repairs into a warning with counts in `warnings`, or,
/// when more than 5 % of the intervals were impossible (wrong
/// meters_per_tick, or a corrupt file), an InputError naming `source`.
void check_motion(const MotionStats& stats, std::size_t intervals, const OdometryOptions& o,
                  const std::string& source, std::vector<std::string>& warnings);

/// Replaces each step of `trajectory` (odometry poses in time or file order)
/// that moves faster than `max_speed` m/s, over its interval or the median
/// one, by no motion, and re-integrates the poses after it: an odometry
/// counter reset or a corrupt pose must not throw the robot kilometres.
/// Steps between equal stamps, when the median interval is zero too, cannot
/// be judged and are kept.
/// Returns how many steps it replaced; `max_seen` gets the fastest of them.
std::size_t limit_speed(std::vector<TimedPose>& trajectory, double max_speed, double* max_seen = nullptr);

/// Dead reckoning with the discrete model, one pose per encoder stamp
/// (the first is `start` at the first stamp).
std::vector<TimedPose> dead_reckoning(const std::vector<MotionStep>& steps,
                                      const mrpt::poses::CPose2D& start = {});

/// Path length over the encoder data, m.
double path_length(const std::vector<MotionStep>& steps);

/// The pose at time t, interpolated linearly (heading on the shortest arc);
/// held constant outside the trajectory's span.
mrpt::poses::CPose2D interpolate(const std::vector<TimedPose>& trajectory, double t);

/// Odometry poses from the platform's own reports (CARMEN ODOM lines,
/// rawlog odometry) as a trajectory, in time order.
///
/// With `repair_reversing`, an increment whose report says the robot drove
/// backwards (forward velocity < 0) while its pose moved forward is taken to
/// come from an integrator that lost the sign (as in the derived FR079 log):
/// its translation is reversed and the poses after it re-integrated. Reports
/// that agree with their velocity, or carry none, are left alone.
/// `repaired` counts the increments changed.
std::vector<TimedPose> from_odometry_observations(const io::SensorLog& log, bool repair_reversing = false,
                                                  std::size_t* repaired = nullptr);

}  // namespace slam::odometry
