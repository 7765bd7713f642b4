#include "slam/io/log_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "slam/io/error.hpp"

namespace slam::io {
namespace {

std::string fmt(double v, const char* f = "%.3f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string span_text(double a, double b) { return fmt(a) + " .. " + fmt(b) + " s"; }

struct Sensor {
  std::string what;  // "encoder", "scan", ...
  std::string file;  // for errors
  std::string name;  // for warnings
  std::vector<double> t;
  double lo() const { return *std::min_element(t.begin(), t.end()); }
  double hi() const { return *std::max_element(t.begin(), t.end()); }
};

Sensor sensor(const SensorLog& log, const std::string& what, const std::string& file) {
  Sensor s;
  s.what = what;
  s.file = file.empty() ? log.source : file;
  s.name = std::filesystem::path(s.file).filename().string();
  if (s.name.empty()) s.name = s.file;
  return s;
}

// All stamps equal is no recording, unless each sample carries its own
// pose (`placed`: CARMEN laser lines); repeats are counted.
void check_advances(const Sensor& s, bool placed, std::vector<std::string>& warnings) {
  if (s.t.size() < 2) return;
  const std::string all = "all " + std::to_string(s.t.size()) + " " + s.what + " stamps are equal (" + fmt(s.t.front()) + " s)";
  if (s.lo() == s.hi() && !placed) fail(s.file, all + ": the recorder's clock did not advance");
  if (s.lo() == s.hi()) {
    warnings.push_back(s.name + ": " + all + "; the scans are placed by the pose stored with each, in file order");
    return;
  }
  std::size_t repeats = 0;
  for (std::size_t i = 1; i < s.t.size(); ++i) repeats += s.t[i] == s.t[i - 1];
  if (repeats * 100 > s.t.size())  // a stray repeat or two is harmless
    warnings.push_back(s.name + ": " + std::to_string(repeats) + " of " + std::to_string(s.t.size()) + " " + s.what +
                       " stamps repeat the previous one");
}

std::size_t count_inside(const std::vector<double>& t, double lo, double hi) {
  return static_cast<std::size_t>(std::count_if(t.begin(), t.end(), [&](double v) { return v >= lo && v <= hi; }));
}

// Only scans within the encoders' span get odometry of their own.
void check_scans_in_encoder_span(const Sensor& enc, const Sensor& scans, std::vector<std::string>& warnings) {
  if (enc.t.empty() || scans.t.empty()) return;
  const std::size_t inside = count_inside(scans.t, enc.lo(), enc.hi());
  const std::size_t n = scans.t.size();
  if (inside == 0)
    fail(scans.file, "none of the " + std::to_string(n) + " scan stamps (" + span_text(scans.lo(), scans.hi()) +
                         ") lies within the encoder stamps (" + span_text(enc.lo(), enc.hi()) + " in " + enc.name +
                         "): the sensors do not overlap in time (stamps in other units?)");
  if ((n - inside) * 50 > n)
    warnings.push_back(scans.name + ": " + std::to_string(n - inside) + " of " + std::to_string(n) +
                       " scans lie outside the encoder stamps (" + span_text(enc.lo(), enc.hi()) +
                       "); their odometry is held at the nearest end");
}

// The IMU gives the yaw rate where it covers the encoders; elsewhere the wheels do.
void check_imu_covers_encoders(const Sensor& enc, const Sensor& imu, std::vector<std::string>& warnings) {
  if (enc.t.empty() || imu.t.empty() || !(enc.hi() > enc.lo())) return;
  const double covered = std::max(0.0, std::min(enc.hi(), imu.hi()) - std::max(enc.lo(), imu.lo()));
  const double fraction = covered / (enc.hi() - enc.lo());
  // Real IMUs start a little late and stop a little early (the course's by
  // 0.3 s and 2 s): only a larger gap is news.
  if (fraction < 0.9 && (1 - fraction) * (enc.hi() - enc.lo()) > 5.0)
    warnings.push_back(imu.name + ": the IMU stamps (" + span_text(imu.lo(), imu.hi()) + ") cover " +
                       fmt(100 * fraction, "%.0f") + " % of the encoders' (" + span_text(enc.lo(), enc.hi()) +
                       "); the yaw rate comes from the wheels elsewhere");
}

// Odometry reports are interpolated at the scans; outside them they are held.
void check_scans_in_odometry_span(const Sensor& odom, const Sensor& scans, std::vector<std::string>& warnings) {
  if (odom.t.size() < 2 || scans.t.empty()) return;
  const std::size_t n = scans.t.size(), inside = count_inside(scans.t, odom.lo(), odom.hi());
  if ((n - inside) * 50 > n)
    warnings.push_back(scans.name + ": " + std::to_string(n - inside) + " of " + std::to_string(n) +
                       " scans lie outside the odometry reports' stamps (" + span_text(odom.lo(), odom.hi()) +
                       "); their odometry is held at the nearest end");
}

// Beams: no valid one anywhere leaves an empty map.
void check_beams(const SensorLog& log, const Sensor& scans, std::vector<std::string>& warnings) {
  if (log.scans.empty()) return;
  std::size_t valid_total = 0, sparse = 0;
  for (const auto& s : log.scans) {
    std::size_t valid = 0;
    const std::size_t beams = s->getScanSize();
    for (std::size_t k = 0; k < beams; ++k)
      valid += s->getScanRangeValidity(k) && std::isfinite(s->getScanRange(k)) && s->getScanRange(k) > 0;
    valid_total += valid;
    sparse += valid * 20 < beams;
  }
  const std::size_t n = log.scans.size();
  if (valid_total == 0)
    fail(scans.file, "no valid beam in any of the " + std::to_string(n) +
                         " scans (every range is NaN, zero or beyond the maximum range): nothing to map");
  if (sparse * 10 > n)
    warnings.push_back(scans.name + ": " + std::to_string(sparse) + " of " + std::to_string(n) +
                       " scans have fewer than 5 % valid beams");
}

}  // namespace

void check_log(SensorLog& log) {
  auto& warnings = log.warnings;
  Sensor enc = sensor(log, "encoder", log.files.encoders);
  for (const auto& e : log.encoders) enc.t.push_back(e.t);
  Sensor imu = sensor(log, "IMU", log.files.imu);
  for (const auto& m : log.imu) imu.t.push_back(to_seconds(m->timestamp));
  Sensor scans = sensor(log, "scan", log.files.scans);
  for (const auto& s : log.scans) scans.t.push_back(to_seconds(s->timestamp));
  Sensor odom = sensor(log, "odometry", log.files.odometry);
  for (const auto& o : log.odometry) odom.t.push_back(to_seconds(o->timestamp));
  for (const Sensor* s : {&enc, &imu, &odom}) check_advances(*s, false, warnings);
  check_advances(scans, log.scan_odometry.size() == log.scans.size(), warnings);
  check_scans_in_encoder_span(enc, scans, warnings);
  check_imu_covers_encoders(enc, imu, warnings);
  check_scans_in_odometry_span(odom, scans, warnings);
  check_beams(log, scans, warnings);
}

}  // namespace slam::io
