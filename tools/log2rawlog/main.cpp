// log2rawlog: converts a CARMEN log, or an ECE276A-format folder (the course
// data, the simulator's output), into the action-observation MRPT rawlog that
// rbpf-slam reads, keeping the time stamps (MRPT's carmen2rawlog writes an
// observation-only rawlog rbpf-slam cannot use, and drops the stamps).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "slam/io/carmen.hpp"
#include "slam/io/ece276a.hpp"
#include "slam/io/error.hpp"
#include "slam/io/rawlog.hpp"
#include "slam/odometry/wheel_odometry.hpp"

namespace {

const char* const kUsage =
    "usage: log2rawlog --in LOG.clf[.gz] --out OUT.rawlog [options]\n"
    "       log2rawlog --ece276a DIR [--dataset N] --out OUT.rawlog [--laser-x M]...\n"
    "  --ece276a DIR       ECE276A folder (Encoders<N>.npz, Hokuyo<N>.npz, Imu<N>.npz):\n"
    "                      odometry at the scan stamps is dead reckoning from the\n"
    "                      encoders and the IMU yaw rate (slam_app's defaults)\n"
    "  --dataset N         the <N> in the ECE276A file names (default 20)\n"
    "  --fov DEG           aperture of FLASER/RLASER scans (default 180)\n"
    "  --laser-x M         laser position on the robot, forward (default 0;\n"
    "                      --lidar-x is the same; the course robot's is 0.30)\n"
    "  --laser-y M         laser position on the robot, left (default 0)\n"
    "  --laser-yaw RAD     laser heading on the robot (default 0)\n"
    "  --max-range M       beams >= this are invalid (default: from the log)\n"
    "  --odometry laser|odom  odometry per scan: the pose in each laser line\n"
    "                      (default) or interpolated from the ODOM lines\n"
    "  --gzip LEVEL        0 = plain rawlog, 1..9 = gzip level (default 1)\n";

[[noreturn]] void usage_error(const std::string& what) {
  std::fprintf(stderr, "log2rawlog: %s\n%s", what.c_str(), kUsage);
  std::exit(2);
}

double number(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0') usage_error(flag + " needs a number, got '" + text + "'");
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  slam::io::CarmenOptions carmen;
  slam::io::RawlogWriteOptions write;
  slam::io::Ece276aOptions ece;
  std::string out, odometry = "laser";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc) usage_error("missing value after " + a);
    const char* v = argv[++i];
    if (a == "--in") carmen.path = v;
    else if (a == "--out") out = v;
    else if (a == "--fov") carmen.fov_deg = number(a, v);
    else if (a == "--laser-x" || a == "--lidar-x") carmen.laser_x = number(a, v);
    else if (a == "--ece276a") ece.folder = v;
    else if (a == "--dataset") ece.dataset = static_cast<int>(number(a, v));
    else if (a == "--laser-y") carmen.laser_y = number(a, v);
    else if (a == "--laser-yaw") carmen.laser_yaw = number(a, v);
    else if (a == "--max-range") carmen.max_range = number(a, v);
    else if (a == "--gzip") write.gzip_level = static_cast<int>(number(a, v));
    else if (a == "--odometry") odometry = v;
    else usage_error("unknown option " + a);
  }
  if (carmen.path.empty() == ece.folder.empty() || out.empty())
    usage_error("one of --in and --ece276a, and --out, are required");
  if (odometry != "laser" && odometry != "odom") usage_error("--odometry must be 'laser' or 'odom'");
  if (!(carmen.fov_deg > 0 && carmen.fov_deg <= 360)) usage_error("--fov must be in (0, 360]");
  try {
    if (!ece.folder.empty()) {
      ece.lidar_x = carmen.laser_x;
      ece.lidar_y = carmen.laser_y;
      ece.lidar_yaw = carmen.laser_yaw;
      const slam::io::SensorLog log = slam::io::load_ece276a(ece);
      for (const auto& w : log.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
      if (log.scans.empty()) slam::io::fail(ece.folder, "no lidar scans");
      const auto trajectory = slam::odometry::dead_reckoning(slam::odometry::motion_steps(log, {}));
      std::vector<mrpt::poses::CPose2D> poses;
      for (const auto& s : log.scans)
        poses.push_back(slam::odometry::interpolate(trajectory, slam::io::to_seconds(s->timestamp)));
      slam::io::write_rawlog(log, out, poses, write);
      std::printf("log2rawlog: %zu scans, %zu encoder samples -> %s (odometry from encoders + IMU)\n",
                  log.scans.size(), log.encoders.size(), out.c_str());
      return 0;
    }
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
      for (const auto& s : log.scans)
        poses.push_back(slam::odometry::interpolate(trajectory, slam::io::to_seconds(s->timestamp)));
    }
    slam::io::write_rawlog(log, out, poses, write);
    std::printf("log2rawlog: %zu scans, %zu ODOM lines -> %s (odometry from %s)\n", log.scans.size(),
                log.odometry.size(), out.c_str(), odometry == "odom" ? "ODOM lines" : "laser lines");
    return 0;
  } catch (const slam::io::InputError& e) {
    std::fprintf(stderr, "log2rawlog: %s\n", e.what());
    return 1;
  }
}
