#include "slam/odometry/scan_odometry.hpp"

#include <filesystem>
#include <string>

#include "slam/io/error.hpp"
#include "slam/odometry/imu_heading.hpp"

namespace slam::odometry {

std::vector<TimedPose> odometry_at_scans(io::SensorLog& log, bool prefer_reports, bool repair_reversing, bool use_imu,
                                         double imu_cutoff_hz) {
  std::size_t repaired = 0;
  auto reports = from_odometry_observations(log, repair_reversing, &repaired);
  if (repaired > 0)
    log.warnings.push_back(log.source + ": " + std::to_string(repaired) +
                           " odometry increments moved forward while the velocity was negative; reversed them");
  if (use_imu && !log.imu.empty() && reports.size() >= 2) {
    std::size_t fallback = 0;
    reports = with_imu_heading(reports, log.imu, imu_cutoff_hz, &fallback);
    if (fallback > 0)
      log.warnings.push_back(log.source + ": " + std::to_string(fallback) + " of " +
                             std::to_string(reports.size() - 1) +
                             " odometry intervals lie outside the IMU's samples; their heading is the odometry's");
  }
  std::vector<TimedPose> out;
  out.reserve(log.scans.size());
  // Reports are placed at the scans by stamp: with most scan stamps repeating
  // (some Radish logs have one stamp for all), only the pose stored with
  // each scan can place it.
  std::size_t repeats = 0;
  for (std::size_t i = 1; i < log.scans.size(); ++i) repeats += log.scans[i]->timestamp == log.scans[i - 1]->timestamp;
  const bool stamps_place_scans = repeats * 2 < log.scans.size();
  bool use_reports = reports.size() >= 2 && (prefer_reports || log.scan_odometry.empty());
  if (use_reports && !stamps_place_scans && !log.scan_odometry.empty()) {
    use_reports = false;
    log.warnings.push_back(std::filesystem::path(log.source).filename().string() + ": " + std::to_string(repeats) +
                           " of " + std::to_string(log.scans.size()) +
                           " scan stamps repeat the previous one, so the odometry reports cannot be placed at the "
                           "scans; used the pose stored with each scan instead");
  }
  if (!use_reports && log.scan_odometry.empty())
    io::fail(log.source, "no odometry: the log has neither odometry reports nor poses with its scans");
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    const double t = io::to_seconds(log.scans[i]->timestamp);
    out.push_back({t, use_reports ? interpolate(reports, t) : log.scan_odometry[i]});
  }
  return out;
}

}  // namespace slam::odometry
