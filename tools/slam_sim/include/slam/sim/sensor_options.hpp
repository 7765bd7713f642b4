#pragma once
// The simulated sensors' rates, noise and geometry ([encoders], [imu], [lidar], [kinect]).
#include <cmath>
#include <cstdint>

namespace slam::sim {

/// One sensor's clock: nominal rate, Gaussian stamp jitter, and where its
/// stream starts and ends relative to the run (the real IMU starts ~0.3 s
/// late and stops ~2 s early).
struct ClockOptions {
  double rate = 40;
  double jitter = 0.002;
  double start_delay = 0;
  double end_early = 0;
};

struct EncoderOptions {
  ClockOptions clock{40, 0.003, 0, 0};
  double scale[4] = {1, 1, 1, 1};  ///< fixed per-wheel scale factors FR FL RR RL
  double scale_std = 0.0;          ///< extra random per-wheel scale error (drawn once)
  double slip_std = 0.02;          ///< relative white noise on each interval's travel
};

struct ImuOptions {
  ClockOptions clock{100, 0.001, 0.3, 2.0};
  double gyro_noise = 0.004;       ///< rad/s per sample
  double gyro_bias = 0.004;        ///< rad/s, std of the initial bias
  double gyro_bias_walk = 0.0005;  ///< rad/s/sqrt(s)
  double accel_noise = 0.01;       ///< g per sample
  double accel_bias = 0.005;       ///< g, std of the constant bias
};

struct LidarOptions {
  ClockOptions clock{40, 0.001, 0.0, 0.0};
  /// Beam layout: `beams` evenly spaced from angle_min by increment (rad,
  /// counter-clockwise, laser frame). Default: the course's Hokuyo UTM-30LX,
  /// which the ECE276A format requires; CARMEN output takes any layout.
  int beams = 1081;
  double angle_min = -135.0 * M_PI / 180, increment = 0.25 * M_PI / 180;
  double range_min = 0.1, range_max = 30.0;
  double range_noise = 0.015;      ///< m
  double dropout = 0.003;          ///< probability a beam returns nothing (written as 0)
  double dark_dropout = 0.6;       ///< same, for beams hitting dark surfaces
};

struct KinectOptions {
  bool enabled = true;
  ClockOptions clock{10, 0.003, 1.8, 0.2};
  double rgb_offset = 0.02;   ///< s; the RGB stream lags the disparity stream
  double min_depth = 0.45, max_depth = 6.0;
  double disparity_noise = 0;  ///< disparity units, Gaussian before rounding
  int max_frames = 0;          ///< 0 = no limit
};

}  // namespace slam::sim
