// log2rawlog: converts a CARMEN log, or an ECE276A-format folder (the course
// data, the simulator's output), into the action-observation MRPT rawlog that
// rbpf-slam reads, keeping the time stamps (MRPT's carmen2rawlog writes an
// observation-only rawlog rbpf-slam cannot use, and drops the stamps).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "slam/config/command_line.hpp"
#include "slam/io/carmen.hpp"
#include "slam/io/ece276a.hpp"
#include "slam/io/error.hpp"
#include "slam/io/rawlog.hpp"
#include "slam/odometry/wheel_odometry.hpp"

namespace {

/// ECE276A: odometry at the scan stamps is dead reckoning from the encoders and the IMU.
void convert_ece276a(const slam::io::Ece276aOptions& ece, const std::string& out,
                     const slam::io::RawlogWriteOptions& write) {
  const slam::io::SensorLog log = slam::io::load_ece276a(ece);
  for (const auto& w : log.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (log.scans.empty()) slam::io::fail(ece.folder, "no lidar scans");
  const auto trajectory = slam::odometry::dead_reckoning(slam::odometry::motion_steps(log, {}));
  std::vector<mrpt::poses::CPose2D> poses;
  for (const auto& s : log.scans) poses.push_back(slam::odometry::interpolate(trajectory, slam::io::to_seconds(s->timestamp)));
  slam::io::write_rawlog(log, out, poses, write);
  std::printf("log2rawlog: %zu scans, %zu encoder samples -> %s (odometry from encoders + IMU)\n", log.scans.size(),
              log.encoders.size(), out.c_str());
}

/// CARMEN: the laser lines' poses, or the ODOM lines interpolated at the scan stamps.
void convert_carmen(const slam::io::CarmenOptions& carmen, const std::string& odometry, const std::string& out,
                    const slam::io::RawlogWriteOptions& write) {
  const slam::io::SensorLog log = slam::io::load_carmen(carmen);
  for (const auto& w : log.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::vector<mrpt::poses::CPose2D> poses = log.scan_odometry;
  if (odometry == "odom") {
    if (log.odometry.empty()) slam::io::fail(carmen.path, "--odometry odom: the log has no ODOM lines");
    // The same repair as slam_app's [carmen] repair_reversing, so both see the same odometry.
    std::size_t repaired = 0;
    const auto trajectory = slam::odometry::from_odometry_observations(log, true, &repaired);
    if (repaired) std::fprintf(stderr, "warning: reversed %zu ODOM increments that lost the reverse sign\n", repaired);
    poses.clear();
    for (const auto& s : log.scans) poses.push_back(slam::odometry::interpolate(trajectory, slam::io::to_seconds(s->timestamp)));
  }
  slam::io::write_rawlog(log, out, poses, write);
  std::printf("log2rawlog: %zu scans, %zu ODOM lines -> %s (odometry from %s)\n", log.scans.size(),
              log.odometry.size(), out.c_str(), odometry == "odom" ? "ODOM lines" : "laser lines");
}

}  // namespace

int main(int argc, char** argv) {
  slam::io::CarmenOptions carmen;
  slam::io::RawlogWriteOptions write;
  slam::io::Ece276aOptions ece;
  std::string out, odometry = "laser";
  CLI::App cli{"log2rawlog: converts a CARMEN log, or an ECE276A-format folder, into the action-observation MRPT "
               "rawlog that rbpf-slam reads, keeping the time stamps.",
               "log2rawlog"};
  const auto& number = slam::config::number();
  auto* in = cli.add_option("--in", carmen.path, "CARMEN log (plain or .gz)");
  auto* folder = cli.add_option("--ece276a", ece.folder,
                                "ECE276A folder (Encoders<N>.npz, Hokuyo<N>.npz, Imu<N>.npz): odometry at the scan "
                                "stamps is dead reckoning from the encoders and the IMU yaw rate (slam_app's defaults)");
  in->excludes(folder);
  cli.add_option("--out", out, "The rawlog to write")->required();
  cli.add_option("--dataset", ece.dataset, "The <N> in the ECE276A file names")
      ->check(slam::config::whole_number(0))
      ->capture_default_str();
  cli.add_option("--fov", carmen.fov_deg, "Aperture of FLASER/RLASER scans, deg, in (0, 360]")->check(number)->capture_default_str();
  cli.add_option("--laser-x,--lidar-x", carmen.laser_x, "Laser position on the robot, forward, m (the course robot's is 0.30)")
      ->check(number)->capture_default_str();
  cli.add_option("--laser-y", carmen.laser_y, "Laser position on the robot, left, m")->check(number)->capture_default_str();
  cli.add_option("--laser-yaw", carmen.laser_yaw, "Laser heading on the robot, rad")->check(number)->capture_default_str();
  cli.add_option("--max-range", carmen.max_range, "Beams >= this are invalid, m (default: from the log)")->check(number);
  cli.add_option("--odometry", odometry, "Odometry per scan: the pose in each laser line, or interpolated from the ODOM lines")
      ->check(CLI::IsMember({"laser", "odom"}))
      ->capture_default_str();
  cli.add_option("--gzip", write.gzip_level, "0 = plain rawlog, 1..9 = gzip level")->check(CLI::Range(0, 9))->capture_default_str();
  if (const auto code = slam::config::parse_command_line(cli, argc, argv)) return *code;
  if (carmen.path.empty() == ece.folder.empty()) return slam::config::command_line_error(cli, "one of --in and --ece276a is required");
  if (!(carmen.fov_deg > 0 && carmen.fov_deg <= 360)) return slam::config::command_line_error(cli, "--fov must be in (0, 360]");
  try {
    if (!ece.folder.empty()) {
      ece.lidar_x = carmen.laser_x;
      ece.lidar_y = carmen.laser_y;
      ece.lidar_yaw = carmen.laser_yaw;
      convert_ece276a(ece, out, write);
    } else {
      convert_carmen(carmen, odometry, out, write);
    }
    return 0;
  } catch (const slam::io::InputError& e) {
    std::fprintf(stderr, "log2rawlog: %s\n", e.what());
    return 1;
  }
}
