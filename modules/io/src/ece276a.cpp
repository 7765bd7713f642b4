#include "slam/io/ece276a.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "slam/io/error.hpp"
#include "slam/io/npz.hpp"

namespace slam::io {
namespace fs = std::filesystem;
namespace {

// UNIX seconds for the next thousand years; larger stamps are in other units
// (and overflow MRPT's 100 ns clock).
constexpr double kMaxAbsStamp = 1e11;

void check_stamps(const std::vector<double>& t, const std::string& file, const std::string& key) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) fail(file, "key '" + key + "': non-finite time stamp at index " + std::to_string(i));
    if (std::abs(t[i]) > kMaxAbsStamp)
      fail(file, "key '" + key + "': time stamp " + std::to_string(t[i]) + " at index " + std::to_string(i) +
                     " is out of range (not seconds since 1970?)");
    if (i > 0 && t[i] < t[i - 1])
      fail(file, "key '" + key + "': time stamps run backwards at index " + std::to_string(i) + " (" +
                     std::to_string(t[i - 1]) + " -> " + std::to_string(t[i]) + ")");
  }
  if (t.empty()) fail(file, "key '" + key + "': no samples");
}

void require_integer(const NpzFile& f, const std::string& key) {
  if (!f.at(key).is_integer())
    fail(f.path(), "key '" + key + "': expected an integer dtype, got " + dtype_name(f.at(key).dtype));
}

void require_float(const NpzFile& f, const std::string& key) {
  if (!f.at(key).is_float())
    fail(f.path(), "key '" + key + "': expected a float dtype, got " + dtype_name(f.at(key).dtype));
}

std::vector<double> stamps(const NpzFile& f, const std::string& key) {
  require_float(f, key);
  auto t = f.vector(key);
  check_stamps(t, f.path(), key);
  return t;
}

void check_length(const NpzFile& f, const std::string& key, std::size_t got, std::size_t want,
                  const std::string& stamp_key) {
  if (got != want)
    fail(f.path(), "key '" + key + "' has " + std::to_string(got) + " samples but '" + stamp_key + "' has " +
                       std::to_string(want));
}

void load_encoders(const std::string& path, SensorLog& log) {
  const NpzFile f = NpzFile::read(path);
  require_integer(f, "counts");
  const auto t = stamps(f, "time_stamps");
  std::size_t n = 0;
  const auto counts = f.matrix("counts", 4, &n);
  check_length(f, "counts", n, t.size(), "time_stamps");
  log.encoders.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& e = log.encoders[i];
    e.t = t[i];
    e.fr = static_cast<std::int32_t>(counts[0 * n + i]);
    e.fl = static_cast<std::int32_t>(counts[1 * n + i]);
    e.rr = static_cast<std::int32_t>(counts[2 * n + i]);
    e.rl = static_cast<std::int32_t>(counts[3 * n + i]);
  }
}

void load_imu(const std::string& path, SensorLog& log) {
  const NpzFile f = NpzFile::read(path);
  const auto t = stamps(f, "time_stamps");
  std::size_t n = 0, m = 0;
  require_float(f, "angular_velocity");
  require_float(f, "linear_acceleration");
  const auto w = f.matrix("angular_velocity", 3, &n);
  const auto a = f.matrix("linear_acceleration", 3, &m);
  check_length(f, "angular_velocity", n, t.size(), "time_stamps");
  check_length(f, "linear_acceleration", m, t.size(), "time_stamps");
  constexpr double g = 9.80665;  // file holds accelerations in g; MRPT wants m/s^2
  log.imu.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (!std::isfinite(w[k * n + i]) || !std::isfinite(a[k * n + i]))
        fail(path, "non-finite IMU value at sample " + std::to_string(i));
    }
    auto obs = mrpt::obs::CObservationIMU::Create();
    obs->sensorLabel = "IMU";
    obs->timestamp = from_seconds(t[i]);
    obs->set(mrpt::obs::IMU_WX, w[0 * n + i]);
    obs->set(mrpt::obs::IMU_WY, w[1 * n + i]);
    obs->set(mrpt::obs::IMU_WZ, w[2 * n + i]);
    obs->set(mrpt::obs::IMU_X_ACC, a[0 * n + i] * g);
    obs->set(mrpt::obs::IMU_Y_ACC, a[1 * n + i] * g);
    obs->set(mrpt::obs::IMU_Z_ACC, a[2 * n + i] * g);
    log.imu.push_back(std::move(obs));
  }
}

void load_hokuyo(const std::string& path, const Ece276aOptions& o, SensorLog& log) {
  const NpzFile f = NpzFile::read(path);
  const auto t = stamps(f, "time_stamps");
  const double angle_min = f.scalar("angle_min"), angle_max = f.scalar("angle_max");
  const double inc = f.scalar("angle_increment");
  const double range_min = f.scalar("range_min"), range_max = f.scalar("range_max");
  require_float(f, "ranges");
  const NpyArray& r = f.at("ranges");
  if (r.shape.size() != 2) fail(path, "key 'ranges': expected shape (beams, scans)");
  const std::size_t beams = r.shape[0], k = r.shape[1];
  check_length(f, "ranges", k, t.size(), "time_stamps");
  if (!(inc > 0) || !(angle_max > angle_min) || !std::isfinite(angle_min) || !std::isfinite(angle_max))
    fail(path, "angle_min/angle_max/angle_increment do not describe a scan");
  const double expected = std::round((angle_max - angle_min) / inc) + 1;
  if (std::abs(expected - static_cast<double>(beams)) > 1.0)
    fail(path, "key 'ranges' has " + std::to_string(beams) + " beams but the angles give " +
                   std::to_string(static_cast<long>(expected)));
  if (!(range_max > range_min) || !(range_min >= 0)) fail(path, "range_min/range_max are invalid");
  const auto ranges = r.as_double();
  const double aperture = inc * static_cast<double>(beams - 1);
  log.scans.reserve(k);
  for (std::size_t j = 0; j < k; ++j) {
    auto scan = mrpt::obs::CObservation2DRangeScan::Create();
    scan->sensorLabel = "HOKUYO";
    scan->timestamp = from_seconds(t[j]);
    scan->aperture = static_cast<float>(aperture);
    scan->rightToLeft = true;
    scan->maxRange = static_cast<float>(range_max);
    scan->sensorPose = mrpt::poses::CPose3D(o.lidar_x, o.lidar_y, o.lidar_z,
                                            o.lidar_yaw + angle_min + aperture / 2, 0, 0);  // centre beam
    scan->resizeScan(beams);
    for (std::size_t b = 0; b < beams; ++b) {
      const double v = ranges[b * k + j];
      const bool valid = std::isfinite(v) && v >= range_min && v < range_max;
      scan->setScanRange(b, valid ? static_cast<float>(v) : 0.0f);
      scan->setScanRangeValidity(b, valid);
    }
    log.scans.push_back(std::move(scan));
  }
}

void check_image(const std::string& image, const std::string& kind, const std::string& listed_in) {
  std::error_code ec;
  const auto status = fs::status(image, ec);
  if (!fs::exists(status)) fail(image, "missing " + kind + " image listed in " + listed_in);
  if (fs::is_directory(status)) fail(image, "is a directory, not the " + kind + " image listed in " + listed_in);
  if (!fs::is_regular_file(status)) fail(image, "is not a regular file, not the " + kind + " image listed in " + listed_in);
}

void load_kinect(const std::string& path, const Ece276aOptions& o, SensorLog& log) {
  const NpzFile f = NpzFile::read(path);
  const auto td = stamps(f, "disparity_time_stamps");
  const auto tr = stamps(f, "rgb_time_stamps");
  const std::string N = std::to_string(o.dataset);
  const fs::path dir = fs::path(o.folder) / "dataRGBD";
  auto image = [&](const std::string& kind, std::size_t k) {
    return (dir / (kind + N) / (std::string(kind == "Disparity" ? "disparity" : "rgb") + N + "_" +
                                std::to_string(k + 1) + ".png"))
        .string();
  };
  for (std::size_t i = 0; i < td.size(); ++i) {
    RgbdFrame fr;
    fr.t = td[i];
    fr.disparity_path = image("Disparity", i);
    check_image(fr.disparity_path, "disparity", path);
    // Nearest RGB stamp; the stamps are sorted, so a binary search finds it.
    const auto it = std::lower_bound(tr.begin(), tr.end(), fr.t);
    std::size_t best = tr.size();
    double best_dt = o.rgb_pair_tolerance;
    for (auto c : {it, it == tr.begin() ? it : it - 1}) {
      if (c == tr.end()) continue;
      const double dt = std::abs(*c - fr.t);
      if (dt <= best_dt) {
        best_dt = dt;
        best = static_cast<std::size_t>(c - tr.begin());
      }
    }
    if (best < tr.size()) {
      fr.rgb_t = tr[best];
      fr.rgb_path = image("RGB", best);
      check_image(fr.rgb_path, "RGB", path);
    }
    log.rgbd.push_back(std::move(fr));
  }
}

}  // namespace

SensorLog load_ece276a(const Ece276aOptions& o) {
  if (!fs::is_directory(o.folder)) fail(o.folder, "data folder not found");
  const std::string N = std::to_string(o.dataset);
  auto file = [&](const std::string& stem) { return (fs::path(o.folder) / (stem + N + ".npz")).string(); };
  SensorLog log;
  log.source = o.folder;
  log.files.encoders = file("Encoders");
  load_encoders(log.files.encoders, log);
  if (o.imu) {
    log.files.imu = file("Imu");
    load_imu(log.files.imu, log);
  }
  if (o.lidar) {
    log.files.scans = file("Hokuyo");
    load_hokuyo(log.files.scans, o, log);
  }
  if (o.camera) load_kinect(file("Kinect"), o, log);
  return log;
}

}  // namespace slam::io
