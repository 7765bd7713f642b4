#include "fault_inputs.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "slam/io/ece276a.hpp"
#include "slam/io/npz.hpp"
#include "slam/io/rawlog.hpp"
#include "slam/odometry/wheel_odometry.hpp"

namespace slam::fault {
namespace fs = std::filesystem;

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  if (!out.flush()) throw std::runtime_error(path + ": cannot write");
}

const std::string& base_set() {
  static const std::string dir = [] {
    const std::string ini = read_bytes(FAULT_WORLD_INI);
    struct stat st {};
    ::stat(SLAM_SIM_EXE, &st);
    // Keyed by the world and the simulator build, so either change remakes it.
    const std::string key = std::to_string(std::hash<std::string>{}(ini)) + "_" + std::to_string(st.st_mtime);
    const fs::path root = fs::path(SLAM_BINARY_DIR) / "tests" / "fault_data";
    const fs::path done = root / key;
    if (fs::exists(done / "Encoders20.npz") && fs::exists(done / "Kinect20.npz")) return done.string();
    // Made beside, then renamed: parallel test processes never see half a set.
    const fs::path tmp = root / (key + ".tmp" + std::to_string(::getpid()));
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    const std::string cmd = std::string(SLAM_SIM_EXE) + " --ini " + FAULT_WORLD_INI + " --out " + tmp.string() +
                            " --threads 1 --quiet > " + (tmp / "sim.log").string() + " 2>&1";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("slam_sim failed: " + read_bytes((tmp / "sim.log").string()));
    std::error_code ec;
    fs::rename(tmp, done, ec);
    if (ec) fs::remove_all(tmp);  // another process finished first
    if (!fs::exists(done / "Encoders20.npz")) throw std::runtime_error("no simulated set in " + done.string());
    return done.string();
  }();
  return dir;
}

std::string copy_set(const std::string& dir) {
  fs::create_directories(dir);
  for (const char* f : {"Encoders20.npz", "Hokuyo20.npz", "Imu20.npz", "Kinect20.npz"})
    fs::copy_file(fs::path(base_set()) / f, fs::path(dir) / f, fs::copy_options::overwrite_existing);
  fs::copy(fs::path(base_set()) / "dataRGBD", fs::path(dir) / "dataRGBD",
           fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  return dir;
}

void edit_npz(const std::string& path, const std::function<void(std::map<std::string, io::NpyArray>&)>& edit) {
  const auto f = io::NpzFile::read(path);
  std::map<std::string, io::NpyArray> arrays;
  for (const auto& k : f.keys()) arrays[k] = f.at(k);
  edit(arrays);
  io::write_npz(path, arrays, true);
}

std::string write_ece276a_ini(const std::string& ini_path, const std::string& data_dir, bool camera,
                              const std::string& extra) {
  std::ofstream out(ini_path);
  out << "[input]\nformat = ece276a\npath = " << data_dir << "\ndataset = 20\nuse_camera = "
      << (camera ? "true" : "false") << "\n[robot]\nlidar_x = 0.30\nlidar_y = 0\nlidar_z = 0.51\n"
      << "[slam]\nparticles = 20\n" << extra;
  return ini_path;
}

namespace {

io::SensorLog load_set(const std::string& set_dir) {
  io::Ece276aOptions o;
  o.folder = set_dir;
  o.lidar_x = 0.30;
  o.lidar_z = 0.51;
  return io::load_ece276a(o);
}

std::vector<odometry::TimedPose> dead_reckoning(const io::SensorLog& log) {
  return odometry::dead_reckoning(odometry::motion_steps(log, {}));
}

}  // namespace

void write_carmen_log(const std::string& set_dir, const std::string& path, bool equal_scan_stamps) {
  const auto log = load_set(set_dir);
  const auto odom = dead_reckoning(log);
  std::ostringstream out;
  out.precision(9);
  std::size_t e = 0;
  const double t_first = io::to_seconds(log.scans.front()->timestamp);
  for (const auto& s : log.scans) {
    const double t = io::to_seconds(s->timestamp);
    for (; e < odom.size() && odom[e].t <= t; ++e) {
      const auto& p = odom[e].pose;
      out << "ODOM " << p.x() << " " << p.y() << " " << p.phi() << " 0 0 0 " << odom[e].t << " sim " << odom[e].t
          << "\n";
    }
    const auto p = odometry::interpolate(odom, t);
    out << "FLASER " << s->getScanSize();
    for (std::size_t k = 0; k < s->getScanSize(); ++k) out << " " << (s->getScanRangeValidity(k) ? s->getScanRange(k) : 0.0f);
    const double stamp = equal_scan_stamps ? t_first : t;
    out << " " << p.x() << " " << p.y() << " " << p.phi() << " " << p.x() << " " << p.y() << " " << p.phi() << " "
        << stamp << " sim " << stamp << "\n";
  }
  write_bytes(path, out.str());
}

void write_rawlog_of(const std::string& set_dir, const std::string& path) {
  const auto log = load_set(set_dir);
  const auto odom = dead_reckoning(log);
  std::vector<mrpt::poses::CPose2D> at_scans;
  for (const auto& s : log.scans) at_scans.push_back(odometry::interpolate(odom, io::to_seconds(s->timestamp)));
  io::RawlogWriteOptions o;
  o.gzip_level = 0;
  io::write_rawlog(log, path, at_scans, o);
}

}  // namespace slam::fault
