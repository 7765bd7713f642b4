#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>

#include <array>
#include <vector>

#include "graph.hpp"
#include "slam/pose_graph/refine.hpp"

namespace slam::pose_graph {

using ScanList = std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>;

/// The scan's hits within [min_range, max_range], robot frame, thinned to `voxel`.
std::vector<Point2> thinned_points(const mrpt::obs::CObservation2DRangeScan& scan, const RefineOptions& o,
                                   double voxel);

/// Bounding box {xmin, ymin, xmax, ymax} of points seen from `pose`, grown by `margin`.
std::array<double, 4> reach(const std::vector<Point2>& pts, const mrpt::poses::CPose2D& pose, double margin);

/// Appends the points moved by T.
void append_transformed(const std::vector<Point2>& pts, const mrpt::poses::CPose2D& T, std::vector<Point2>& out);

/// A keyframe wherever the initial estimate moved keyframe_distance or turned
/// keyframe_angle since the last one, among scans with at least 10 points.
std::vector<Keyframe> select_keyframes(const std::vector<mrpt::poses::CPose2D>& poses, const ScanList& scans,
                                       const RefineOptions& o);

}  // namespace slam::pose_graph
