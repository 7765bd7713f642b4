#pragma once
#include <string>

#include "option_table.hpp"
#include "slam/odometry/motion_model.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam_stage.hpp"
#include "map_check.hpp"
#include "refine_stage.hpp"
#include "rosbag_input.hpp"
#include "texture_stage.hpp"

namespace slam::app {

struct InputOptions {
  std::string format = "ece276a";  ///< ece276a | carmen | rawlog | rosbag
  std::string path;                ///< data folder (ece276a) or log file
  int dataset = 20;                ///< ECE276A set number <N>
  bool use_lidar = true;
  bool use_imu = true;
  bool use_camera = false;  ///< read the RGB-D frames (texture stage)
  double max_seconds = 0;  ///< process only the first seconds of data; 0 = all
};

struct RobotOptions {
  double lidar_x = 0.29833, lidar_y = 0.0, lidar_z = 0.51435, lidar_yaw = 0.0;
};

struct CarmenInputOptions {
  double fov_deg = 180;
  std::string odometry = "odom";  ///< odom: ODOM lines interpolated at scan stamps; laser: the FLASER pose
  bool repair_reversing = true;   ///< reverse ODOM increments that move forward while the velocity is negative
};

struct OutputOptions {
  std::string dir = "out";
};

struct AppConfig {
  InputOptions input;
  RobotOptions robot;
  CarmenInputOptions carmen;
  RosbagInputOptions rosbag;
  odometry::OdometryOptions odometry;
  odometry::MotionNoise motion_noise;
  OutputOptions output;
  TextureStageOptions texture;
  SlamStageOptions slam;
  RefineStageOptions refine;
  MapCheckOptions check;
  bool quiet = false;

  /// Every ini key, bound to the fields above with its help text.
  OptionTable table();
};

}  // namespace slam::app
