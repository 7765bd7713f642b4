#pragma once
// A simulated run: the world, the robot, its route and its sensors, as a
// scenario ini describes them (config/sim/*.ini).
#include <cstdint>
#include <string>
#include <vector>

#include "slam/kinect/kinect_model.hpp"
#include "slam/sim/sensor_options.hpp"
#include "slam/sim/world.hpp"

namespace slam::sim {

struct RobotOptions {
  double meters_per_tick = 0.0022;
  double track_width = 0.476;  ///< slam::odometry::OdometryOptions default
  double wheelbase = 0.32;     ///< front to rear axle; sets pitch on ramps
  double lidar_x = 0.30, lidar_y = 0.0, lidar_z = 0.51;
  kinect::KinectModel kinect;  ///< intrinsics and extrinsics (defaults: published ones)
};

/// A kidnapping: on reaching waypoint `waypoint` (1 = the first one after
/// the start, counted in driving order over all laps) the robot stops and is
/// lifted to `to`, facing `yaw`; neither the wheels nor the IMU see it.
struct Teleport {
  int waypoint = 1;
  V2 to;
  double yaw = 0;  ///< rad
};

struct MotionOptions {
  enum class Mode { Waypoints, Replay } mode = Mode::Waypoints;
  std::vector<V2> waypoints;  ///< first one is the start position
  bool closed = true;          ///< drive back to the first waypoint at the end of each lap
  int laps = 1;
  double start_yaw = 0;        ///< rad; NaN means "face the second waypoint"
  double max_speed = 0.9, max_yaw_rate = 1.9;
  double max_accel = 0.8, max_yaw_accel = 5.0;
  double corner_speed = 0.25;  ///< m/s through waypoints that turn more than 30 degrees
  double waypoint_tolerance = 0.15;
  double start_pause = 1.0, end_pause = 1.0;  ///< s standing still at either end
  double step = 0.002;          ///< s, control period of the simulated controller
  std::vector<Teleport> teleports;  ///< waypoint mode only
  // Replay of real encoder/IMU motion (paths resolved against the ini's folder).
  std::string replay_encoders, replay_imu;
  V2 replay_start;
};


/// What the data set looks like on disk.
struct OutputOptions {
  enum class Format { Ece276a, Carmen } format = Format::Ece276a;
  /// CARMEN: ODOM lines at the encoder stamps integrate the encoders' speed
  /// and, when true, the gyro's yaw rate (else the wheels' difference, as
  /// CARMEN robots book it); ROBOTLASER1 lines carry the odometry pose
  /// interpolated at each scan.
  bool carmen_imu = false;
};

/// Everything one ini file describes.
struct Scenario {
  std::string ini_path;
  std::string name;
  std::uint64_t seed = 1;
  int dataset = 20;
  double start_time = 1600000000.0;  ///< UNIX seconds of the first sample
  World world;
  RobotOptions robot;
  MotionOptions motion;
  EncoderOptions encoders;
  ImuOptions imu;
  LidarOptions lidar;
  KinectOptions kinect;
  OutputOptions output;
};

/// Reads a scenario ini (MRPT ini dialect). Throws io::InputError
/// "<file>: [section] key: problem" for missing files, unknown sections or
/// keys, and malformed values. `seed_override` (>= 0) replaces [world] seed
/// for every noise stream; generated geometry ([walls] rooms) keeps the
/// ini's own seed, so a different seed gives new noise in the same building.
/// `overrides` ("section.key=value") replace or add keys before reading.
Scenario load_scenario(const std::string& ini_path, long long seed_override = -1,
                       const std::vector<std::string>& overrides = {});

}  // namespace slam::sim
