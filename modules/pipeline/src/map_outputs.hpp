#pragma once
#include <string>
#include <vector>

#include "slam/io/map_image.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/rbpf_slam/grid_map.hpp"
#include "slam/rbpf_slam/rbpf_slam.hpp"

namespace slam::pipeline {

/// Where the map's images lie in the world: its allocated tiles.
io::GeoRef map_georef(const rbpf_slam::GridMap& map);

/// Writes map.png (the map, `estimate` in red, `dead_reckoning` in blue),
/// map.pgm + map.yaml (map_server) and map.gridmap (MRPT
/// COccupancyGridMap2D, gz) into `dir`; returns where the images lie, and
/// map.pgm's pixels in `cells` when given. map.pgm is one pixel per cell (what
/// map.yaml says); map.png is enlarged to read on a screen, with a scale bar.
io::GeoRef write_map_outputs(const std::string& dir, const rbpf_slam::GridMap& map,
                             const std::vector<odometry::TimedPose>& dead_reckoning,
                             const std::vector<odometry::TimedPose>& estimate,
                             std::vector<std::uint8_t>* cells = nullptr);

/// snapshots/snapshot_<scan>.png: the best map, both paths and the particle cloud.
void write_snapshot(const std::string& dir, std::size_t scan, const rbpf_slam::RbpfSlam& slam,
                    const std::vector<odometry::TimedPose>& dead_reckoning);

/// path.png: the estimated (red) and dead-reckoning (blue) paths on white,
/// about 1 600 pixels on the long side, with a scale bar.
void write_path_image(const std::string& path, const std::vector<odometry::TimedPose>& dead_reckoning,
                      const std::vector<odometry::TimedPose>& estimate);

}  // namespace slam::pipeline
