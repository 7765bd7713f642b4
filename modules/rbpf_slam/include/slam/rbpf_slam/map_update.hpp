#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>

#include <vector>

#include "slam/rbpf_slam/grid_map.hpp"
#include "slam/rbpf_slam/options.hpp"
#include "slam/rbpf_slam/scan_geometry.hpp"

namespace slam::rbpf_slam {

/// Log-odds update of `map` with one scan taken from body pose `pose`: every
/// cell whose centre lies inside the polygon (lidar, free end 0, ..., free end
/// N-1) gets one miss, every hit cell one hit (each at most once per scan).
/// Filling the visible polygon by scan lines visits each cell once, which is
/// far cheaper than casting 1 000 rays that overlap near the robot.
void insert_scan(GridMap& map, const ScanGeometry& scan, const mrpt::poses::CPose2D& pose, const MapOptions& options);

/// The same, and with `hit_means` (options.hit_means) the mean end point of every cell hit: a
/// running mean (weight 1/4) that restarts where the cell was not occupied before the hit.
void insert_scan(GridMap& map, GridMap* hit_means, const ScanGeometry& scan, const mrpt::poses::CPose2D& pose,
                 const MapOptions& options);

/// The packing of a cell's mean hit point in GridMap's int16 cells: the offset from the cell's
/// centre in 1/254 cell per axis (x low byte, y high byte); 0 = the centre.
std::int16_t pack_hit_offset(double fx, double fy);
void unpack_hit_offset(std::int16_t v, double& fx, double& fy);

/// A map built from known poses (e.g. a refined trajectory): scan i is
/// inserted at poses[i] whenever the robot moved `min_distance` or turned
/// `min_angle` since the last inserted scan, as the filter inserts them.
/// With `base` (a map being continued), the scans go into a copy of it.
GridMap map_from_trajectory(const std::vector<mrpt::obs::CObservation2DRangeScan::Ptr>& scans,
                            const std::vector<mrpt::poses::CPose2D>& poses, const MapOptions& map,
                            const MatchOptions& match, double min_distance, double min_angle,
                            const GridMap* base = nullptr);

}  // namespace slam::rbpf_slam
