#pragma once
#include <mrpt/poses/CPose2D.h>

#include <vector>

#include "graph.hpp"
#include "keyframes.hpp"
#include "motion_prediction.hpp"
#include "slam/pose_graph/refine.hpp"

namespace slam::pose_graph {

/// One pose per scan from the optimised keyframes: each scan follows the
/// last keyframe at or before it by the predicted motion; with
/// refine_non_keyframes every other scan is then matched, in a small
/// window, against the map of the keyframes around it, which recovers what
/// the odometry gets wrong in between.
std::vector<mrpt::poses::CPose2D> match_non_keyframe_scans(const Graph& graph, const ScanList& scans,
                                                           const MotionPrediction& prediction,
                                                           const RefineOptions& o);

}  // namespace slam::pose_graph
