#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>

#include <vector>

#include "slam/rbpf/options.hpp"

namespace slam::rbpf {

struct Point2f {
  float x = 0, y = 0;
};

/// One scan reduced to what the filter needs, in the robot BODY frame
/// (lidar mounting applied), computed once per scan and shared by all particles.
struct ScanGeometry {
  Point2f origin;                ///< lidar position on the body
  std::vector<Point2f> free_ends;  ///< one per beam, in beam order: free space reaches here
  std::vector<Point2f> hits;       ///< end points of valid beams within map range: occupied
  std::vector<Point2f> match_points;  ///< subsampled end points used by the scan matcher
};

/// Beam i points at -aperture/2 + i * aperture/(N-1) in the lidar frame
/// (reversed when !rightToLeft), then the sensor pose's yaw and position apply.
ScanGeometry make_scan_geometry(const mrpt::obs::CObservation2DRangeScan& scan, const MapOptions& map,
                                const MatchOptions& match);

}  // namespace slam::rbpf
