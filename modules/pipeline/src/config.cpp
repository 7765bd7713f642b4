#include "app_config.hpp"

namespace slam::app {

config::OptionTable AppConfig::table() {
  config::OptionTable t;
  t.add_section("input", "What to read.", input);
  t.add_section("robot", "Sensor mounting on the robot body (x forward, y left, z up; metres, radians).", robot);
  t.add_section("carmen", "CARMEN logs only.", carmen);
  t.add_section("rosbag", "ROS bags only (input.format = rosbag): ROS 1 .bag, or a ROS 2 sqlite3 bag (folder, metadata.yaml or .db3).", rosbag);
  t.add_section("odometry", "Encoders + IMU to motion (ECE276A).", odometry);
  t.add_section("motion_noise", "Odometry noise of the particle filter's prediction.", motion_noise);
  t.section("output", "Where results go.").path("dir", output.dir, "Output folder (created; --out overrides).");
  t.section("run", "How the run uses the machine.")
      .add("threads", run.threads,
           "Worker threads of every stage (one TBB task arena); 0 = all cores. Results do not depend on it.");
  t.add_section("texture", "Floor texture map from the RGB-D frames (with [input] use_camera = true).", texture);
  t.add_section("slam", "Rao-Blackwellised particle filter SLAM over the lidar scans.", slam);
  t.add_section("refine", "Optional pose-graph refinement of the filter's trajectory (loop closures).", refine);
  return t;
}

}  // namespace slam::app
