#include "initial_map.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "slam/io/error.hpp"
#include "slam/io/occupancy_grid.hpp"

namespace slam::pipeline {

rbpf_slam::GridMap grid_from_occupancy(const io::OccupancyGrid& g, const rbpf_slam::MapOptions& o,
                                  std::vector<std::string>& warnings) {
  rbpf_slam::GridMap out(g.resolution);
  const double u0 = g.origin_x / g.resolution, v0 = g.origin_y / g.resolution;
  const int cx0 = static_cast<int>(std::lround(u0)), cy0 = static_cast<int>(std::lround(v0));
  const double off = std::hypot(u0 - cx0, v0 - cy0) * g.resolution;
  if (off > 1e-3 * g.resolution)
    warnings.push_back(g.source + ": the map's origin lies off the " + std::to_string(g.resolution) +
                       " m cell lattice; its cells are shifted by " + std::to_string(off) + " m onto it");
  const double lo = o.min_logodds * rbpf_slam::GridMap::kScale, hi = o.max_logodds * rbpf_slam::GridMap::kScale;
  out.reserve(cx0, cy0, cx0 + g.width - 1, cy0 + g.height - 1);
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      const double p = std::clamp(static_cast<double>(g.at(i, j)), 1e-6, 1 - 1e-6);
      const double l = std::clamp(std::log(p / (1 - p)) * rbpf_slam::GridMap::kScale, lo, hi);
      const int v = static_cast<int>(std::lround(l));
      if (v != 0) out.add(cx0 + i, cy0 + j, v, static_cast<int>(std::lround(lo)), static_cast<int>(std::lround(hi)));
    }
  return out;
}

InitialMap load_initial_map(const std::string& path, const std::string& initial_pose, const rbpf_slam::MapOptions& mo,
                            const LocalizeStageOptions& localize, const odometry::MotionNoise& noise,
                            const io::SensorLog& log, const std::vector<odometry::TimedPose>& odo,
                            std::vector<std::string>& warnings) {
  const auto t0 = std::chrono::steady_clock::now();
  const io::OccupancyGrid grid = io::read_occupancy_grid(path);
  if (std::abs(grid.resolution - mo.resolution) > 1e-6 * mo.resolution)
    io::fail(path, "the map's resolution is " + std::to_string(grid.resolution) + " m, the filter's ([slam] resolution) " +
                       std::to_string(mo.resolution) + " m: the filter extends a map at its own resolution (set "
                       "--set slam.resolution=" + std::to_string(grid.resolution) + " to continue this one)");
  const localization::FieldMap field(grid, localize.field);
  InitialMap out;
  std::string why;
  bool found = false;
  if (!initial_pose.empty()) {
    const mrpt::poses::CPose2D guess = parse_pose("[slam] initial_pose", initial_pose);
    check_start_pose(field, guess, "[slam] initial_pose", warnings);
    found = find_start_pose(field, localize, noise, log, odo, &guess, out.pose, why);
    out.found_by = "initial_pose";
  } else {
    found = find_start_pose(field, localize, noise, log, odo, nullptr, out.pose, why);
    out.found_by = "global localization";
  }
  if (!found)
    throw std::runtime_error(log.source + ": cannot place the log on the map " + path + ": " + why +
                             (initial_pose.empty() ? "; give the start with --set slam.initial_pose=X,Y,YAW" : ""));
  out.map = grid_from_occupancy(grid, mo, warnings);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace slam::pipeline
