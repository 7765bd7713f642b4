#include "app_config.hpp"

namespace slam::app {

namespace {
/// The ini keys of one section, for options declared beside their struct (declare_options).
struct SectionKeys {
  OptionTable& t;
  std::string section;
  template <class T>
  void add(const char* key, T& field, const char* help) { t.add(section, key, &field, help); }
};
}  // namespace

OptionTable AppConfig::table() {
  OptionTable t;
  t.describe_section("input", "What to read.");
  t.add_choice("input", "format", &input.format, {"ece276a", "carmen", "rawlog", "rosbag"},
               "Data format: an ECE276A folder, a CARMEN log (.clf/.log, optionally .gz), an MRPT .rawlog, or a ROS "
               "bag (ROS 1 .bag; ROS 2 sqlite3 bag folder, metadata.yaml or .db3).");
  t.add_path("input", "path", &input.path,
             "ECE276A: folder with Encoders<N>.npz etc.; otherwise the log file. Relative to the ini file "
             "(relative to the working directory when given with --set).",
             true);
  t.add("input", "dataset", &input.dataset, "ECE276A data set number <N> in the file names.");
  t.add("input", "use_lidar", &input.use_lidar, "Read the lidar (false: dead reckoning only).");
  t.add("input", "use_imu", &input.use_imu, "ECE276A and ROS bags: read the IMU and take the yaw rate from its gyro.");
  t.add("input", "use_camera", &input.use_camera, "Read the RGB-D frames and build the floor texture map.");
  t.add("input", "max_seconds", &input.max_seconds, "Process only this many seconds from the start; 0 = all.");

  t.describe_section("robot", "Sensor mounting on the robot body (x forward, y left, z up; metres, radians).");
  t.add("robot", "lidar_x", &robot.lidar_x, "Lidar position ahead of the body centre.");
  t.add("robot", "lidar_y", &robot.lidar_y, "Lidar position to the left of the body centre.");
  t.add("robot", "lidar_z", &robot.lidar_z, "Lidar height above the floor.");
  t.add("robot", "lidar_yaw", &robot.lidar_yaw, "Lidar yaw on the body.");

  t.describe_section("carmen", "CARMEN logs only.");
  t.add("carmen", "fov_deg", &carmen.fov_deg, "Field of view of FLASER/RLASER scans (n beams span it).");
  t.add_choice("carmen", "odometry", &carmen.odometry, {"odom", "laser"},
               "Odometry at each scan: ODOM lines interpolated at the scan stamp, or the FLASER line's pose.");
  t.add("carmen", "repair_reversing", &carmen.repair_reversing,
        "ODOM increments that move forward while the line's velocity is negative (an integrator that lost the "
        "sign) are reversed before use.");

  bind_rosbag_options(t, rosbag);

  t.describe_section("odometry", "Encoders + IMU to motion (ECE276A); max_speed applies to every format.");
  t.add("odometry", "meters_per_tick", &odometry.meters_per_tick, "Wheel travel per encoder tick.");
  t.add("odometry", "track_width", &odometry.track_width,
        "Effective track width; gives the yaw rate from the wheels where the IMU has no samples.");
  t.add("odometry", "imu_cutoff_hz", &odometry.imu_cutoff_hz, "Gyro low-pass cut-off (zero-phase); 0 disables. Also for a ROS bag's IMU.");
  t.add("odometry", "max_speed", &odometry.max_speed,
        "Fastest possible wheel speed (m/s). Faster encoder intervals (corrupt counts) keep the previous speeds, "
        "faster odometry steps (CARMEN, rawlog, ROS bags) count as no motion; both are warned about, and more than "
        "5 % of impossible encoder intervals is an error.");

  t.describe_section("motion_noise", "Odometry noise of the particle filter's prediction.");
  t.add("motion_noise", "xy_per_m", &motion_noise.xy_per_m, "Position noise (m) per metre travelled.");
  t.add("motion_noise", "xy_per_rad", &motion_noise.xy_per_rad, "Position noise (m) per radian turned.");
  t.add("motion_noise", "theta_per_rad", &motion_noise.theta_per_rad, "Heading noise (rad) per radian turned.");
  t.add("motion_noise", "theta_per_m", &motion_noise.theta_per_m, "Heading noise (rad) per metre travelled.");
  t.add("motion_noise", "xy_min", &motion_noise.xy_min, "Floor on position noise per update (m).");
  t.add("motion_noise", "theta_min", &motion_noise.theta_min, "Floor on heading noise per update (rad).");

  t.describe_section("output", "Where results go.");
  t.add_path("output", "dir", &output.dir, "Output folder (created; --out overrides).");
  bind_texture_options(t, texture);
  bind_slam_options(t, slam);
  bind_refine_options(t, refine);

  t.describe_section("check", "Map consistency: does the final map contradict its own scans?");
  SectionKeys keys{t, "check"};
  declare_options(keys, check);
  return t;
}

}  // namespace slam::app
