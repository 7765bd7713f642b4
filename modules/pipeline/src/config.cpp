#include "slam/pipeline/config.hpp"

#include <filesystem>

#include "slam/io/error.hpp"

namespace slam::pipeline {

config::OptionTable option_table(Config& c) {
  config::OptionTable t;
  t.add_section("input", "What to read.", c.input);
  t.add_section("robot", "Sensor mounting on the robot body (x forward, y left, z up; metres, radians).", c.robot);
  t.add_section("carmen", "CARMEN logs only.", c.carmen);
  t.add_section("rosbag", "ROS bags only (input.format = rosbag): ROS 1 .bag, or a ROS 2 sqlite3 bag (folder, metadata.yaml or .db3).", c.rosbag);
  t.add_section("odometry", "Encoders + IMU to motion (ECE276A); max_speed applies to every format.", c.odometry);
  t.add_section("motion_noise", "Odometry noise of the particle filter's prediction.", c.motion_noise);
  t.section("output", "Where results go.").path("dir", c.output.dir, "Output folder (created; --out overrides).");
  t.section("run", "How the run uses the machine.")
      .add("threads", c.run.threads,
           "Worker threads of every stage (one TBB task arena); 0 = all cores. Results do not depend on it.");
  t.add_section("texture", "Floor texture map from the RGB-D frames (with [input] use_camera = true).", c.texture);
  t.add_section("slam", "Rao-Blackwellised particle filter SLAM over the lidar scans.", c.slam);
  t.add_section("refine", "Optional pose-graph refinement of the filter's trajectory (loop closures).", c.refine);
  t.add_section("check", "Map consistency: does the final map contradict its own scans? (README: Is the map right?)", c.check);
  t.add_section("localize", "Monte-Carlo localization on a saved map instead of SLAM (set map to switch it on).", c.localize);
  return t;
}

Config load_config(const std::string& ini_path, const std::vector<std::string>& overrides) {
  auto ini = config::IniFile::read(ini_path);
  std::vector<std::string> cwd_keys;
  for (const auto& kv : overrides) {
    const auto eq = kv.find('='), dot = kv.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot > eq)
      throw io::InputError("--set expects SECTION.KEY=VALUE, got '" + kv + "'");
    ini.set(kv.substr(0, dot), kv.substr(dot + 1, eq - dot - 1), kv.substr(eq + 1));
    cwd_keys.push_back(kv.substr(0, eq));
  }
  Config c;
  const auto base = std::filesystem::absolute(ini_path).parent_path().string();
  option_table(c).load(ini, base, cwd_keys, " (see --help)");
  return c;
}

}  // namespace slam::pipeline
