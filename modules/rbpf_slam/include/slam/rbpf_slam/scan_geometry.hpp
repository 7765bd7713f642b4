#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>

#include <vector>

#include "slam/rbpf_slam/options.hpp"
#include "slam/scan_matching/point.hpp"

namespace slam::rbpf_slam {

using scan_matching::Point2;

/// One scan reduced to what the filter needs, in the robot BODY frame
/// (lidar mounting applied), computed once per scan and shared by all particles.
struct ScanGeometry {
  Point2 origin;                    ///< lidar position on the body
  std::vector<Point2> free_ends;    ///< one per beam, in beam order: free space reaches here
  std::vector<Point2> hits;         ///< end points of the hits (scan_matching::ScanRays, map ranges)
  std::vector<Point2> match_points;  ///< subsampled hits used by the scan matcher
};

/// Beams and hits by scan_matching's one rule (ScanRays) with the map's
/// min_range / max_range. Free space stops one cell short of a hit, reaches
/// max_range for longer returns and invalid_clear_range for no return, and
/// never passes max_clear_range (when > 0).
ScanGeometry make_scan_geometry(const mrpt::obs::CObservation2DRangeScan& scan, const MapOptions& map,
                                const MatchOptions& match);

}  // namespace slam::rbpf_slam
