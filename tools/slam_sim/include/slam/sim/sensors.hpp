#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "slam/sim/raycast.hpp"
#include "slam/sim/trajectory.hpp"

namespace slam::sim {

/// Seed of one named random stream, derived from the scenario seed, so each
/// sensor draws from its own sequence: changing one sensor's noise settings
/// never changes another sensor's output.
std::uint64_t stream_seed(std::uint64_t seed, const std::string& stream);

/// Sample times (s since the run start) of one clock over [0, duration]:
/// start_delay + k / rate plus Gaussian jitter (clipped to +-1.5 sigma, so
/// stamps always increase), ending end_early before the run does.
std::vector<double> make_stamps(const ClockOptions& clock, double duration, std::mt19937_64& rng);

struct EncoderData {
  std::vector<double> t;
  std::vector<std::int16_t> counts;  ///< (4, T) row-major: FR, FL, RR, RL
  double scale[4] = {1, 1, 1, 1};    ///< the per-wheel scale factors actually used
};
/// Ticks per interval (t[i-1], t[i]] (the first interval is one nominal
/// period long). Counts come from the cumulative measured travel, so rounding
/// never accumulates drift.
EncoderData simulate_encoders(const TrueMotion& motion, const EncoderOptions& o, const RobotOptions& robot,
                              std::uint64_t seed);

struct ImuData {
  std::vector<double> t;
  std::vector<double> gyro;   ///< (3, M) row-major, rad/s, body frame
  std::vector<double> accel;  ///< (3, M) row-major, g, specific force (z ~ +1 at rest)
  double gyro_bias0[3] = {0, 0, 0}, accel_bias[3] = {0, 0, 0};
};
ImuData simulate_imu(const TrueMotion& motion, const ImuOptions& o, std::uint64_t seed);

struct LidarData {
  std::vector<double> t;
  std::vector<float> ranges;  ///< (beams, K) row-major; 0 = dropout, range_max = no return
};
/// Lidar pose = body pose (3-D, tilted on ramps) composed with the mounting.
mrpt::poses::CPose3D lidar_pose(const TrueMotion& motion, const RobotOptions& robot, double t);
LidarData simulate_lidar(const Scene& scene, const TrueMotion& motion, const LidarOptions& o,
                         const RobotOptions& robot, std::uint64_t seed);

/// MRPT pose as a fast rigid transform.
Rigid to_rigid(const mrpt::poses::CPose3D& p);

}  // namespace slam::sim
