#pragma once
#include <mrpt/poses/CPose2D.h>

#include "slam/rbpf/grid_map.hpp"
#include "slam/rbpf/options.hpp"
#include "slam/rbpf/scan_geometry.hpp"

namespace slam::rbpf {

/// Log-odds update of `map` with one scan taken from body pose `pose`: every
/// cell whose centre lies inside the polygon (lidar, free end 0, ..., free end
/// N-1) gets one miss, every hit cell one hit (each at most once per scan).
/// Filling the visible polygon by scan lines visits each cell once, which is
/// far cheaper than casting 1 000 rays that overlap near the robot.
void insert_scan(GridMap& map, const ScanGeometry& scan, const mrpt::poses::CPose2D& pose, const MapOptions& options);

}  // namespace slam::rbpf
