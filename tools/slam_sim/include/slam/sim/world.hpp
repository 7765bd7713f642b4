#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "slam/sim/geometry.hpp"
#include "slam/kinect/kinect_model.hpp"

namespace slam::sim {

/// A vertical wall from the floor (z = 0) up to `height`.
struct Wall {
  V2 a, b;
  double height = 2.5;
  Rgb color{200, 200, 200};
  Material material = Material::Normal;
};

/// An upright box standing on the floor, rotated by `yaw` about its centre.
struct Box {
  V2 center, size;  ///< size: full extent along its own x and y
  double yaw = 0, height = 0.8;
  Rgb color{140, 100, 60};
  Material material = Material::Normal;
};

struct Cylinder {
  V2 center;
  double radius = 0.2, height = 0.8;
  Rgb color{60, 120, 160};
  Material material = Material::Normal;
};

/// A hump in the floor: along its axis (direction `yaw`) it rises linearly
/// from 0 to `rise` over (length - flat) / 2, stays flat for `flat`, and falls
/// back to 0; across the axis it spans `width`. The solid under it is convex,
/// so rays test it exactly by clipping against its planes. Its top surfaces
/// carry the floor texture (seen from above, in world x-y), its sides `side_color`.
struct Ramp {
  V2 center;
  double length = 4, width = 2, yaw = 0, rise = 0.2, flat = 1;
  Rgb side_color{120, 120, 120};
  /// Floor height of the ramp surface at p; 0 outside the footprint.
  double height_at(V2 p) const;
};

/// The procedural floor: tiles with grout, two octaves of value noise, and
/// randomly placed coloured patches (discs and rectangles), all deterministic
/// from `seed`. Rendered once into a raster that is the ground truth.
struct FloorStyle {
  std::uint64_t seed = 1;
  double resolution = 0.01;  ///< m per texel of the ground-truth raster
  double tile_size = 0.5;
  double grout_width = 0.012;
  Rgb tile_a{196, 186, 168}, tile_b{150, 160, 170}, grout{70, 66, 60};
  double tile_tint = 18;         ///< +- per-tile brightness variation
  double noise_amplitude = 30;   ///< grey levels of value noise
  double noise_scale = 0.03;     ///< m, finest noise cell
  int patches_per_m2 = 2;        ///< coloured patches per square metre
  double patch_min = 0.04, patch_max = 0.25;  ///< patch radius range, m
};

struct World {
  std::vector<Wall> walls;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Ramp> ramps;
  FloorStyle floor;
  double margin = 1.0;              ///< m of floor around the geometry's bounding box
  double occupancy_resolution = 0.05;
  /// Bounding box of all geometry, grown by `margin`.
  V2 lo, hi;
  void compute_bounds();
  /// Floor height (ramps) at p.
  double floor_height(V2 p) const;
};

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
