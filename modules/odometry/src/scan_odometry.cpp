#include "slam/odometry/scan_odometry.hpp"

#include <string>

#include "slam/io/error.hpp"

namespace slam::odometry {

std::vector<TimedPose> odometry_at_scans(io::SensorLog& log, bool prefer_reports, bool repair_reversing) {
  std::size_t repaired = 0;
  const auto reports = from_odometry_observations(log, repair_reversing, &repaired);
  if (repaired > 0)
    log.warnings.push_back(log.source + ": " + std::to_string(repaired) +
                           " odometry increments moved forward while the velocity was negative; reversed them");
  std::vector<TimedPose> out;
  out.reserve(log.scans.size());
  const bool use_reports = reports.size() >= 2 && (prefer_reports || log.scan_odometry.empty());
  if (!use_reports && log.scan_odometry.empty())
    io::fail(log.source, "no odometry: the log has neither odometry reports nor poses with its scans");
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    const double t = io::to_seconds(log.scans[i]->timestamp);
    out.push_back({t, use_reports ? interpolate(reports, t) : log.scan_odometry[i]});
  }
  return out;
}

}  // namespace slam::odometry
