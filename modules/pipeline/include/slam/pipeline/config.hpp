#pragma once
#include <string>
#include <vector>

#include "slam/config/option_table.hpp"
#include "slam/odometry/motion_model.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/pipeline/input_options.hpp"
#include "slam/pipeline/stage_options.hpp"

namespace slam::pipeline {

struct OutputOptions {
  std::string dir = "out";
};

struct RunOptions {
  int threads = 0;
};

/// Everything a run is told: one plain struct per ini section.
struct Config {
  InputOptions input;
  RobotOptions robot;
  CarmenInputOptions carmen;
  RosbagInputOptions rosbag;
  odometry::OdometryOptions odometry;
  odometry::MotionNoise motion_noise;
  OutputOptions output;
  RunOptions run;
  TextureStageOptions texture;
  SlamStageOptions slam;
  RefineStageOptions refine;
  MapCheckOptions check;
  LocalizeStageOptions localize;
  bool quiet = false;  ///< no progress or summary on stderr (not an ini key)
};

/// Every ini key, bound to the fields of `c` with its help text: the ini
/// binding, --help and config/reference.ini come from it.
config::OptionTable option_table(Config& c);

/// The config of an ini file with command-line overrides ("SECTION.KEY=VALUE"):
/// relative paths in the file resolve against its folder, those of the
/// overrides against the working directory. Throws io::InputError naming the
/// file, section and key.
Config load_config(const std::string& ini_path, const std::vector<std::string>& overrides = {});

}  // namespace slam::pipeline
