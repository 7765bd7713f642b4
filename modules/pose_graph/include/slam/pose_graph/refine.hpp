#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <vector>

#include "slam/pose_graph/refine_options.hpp"

namespace slam::pose_graph {

/// Pose-graph refinement of a 2-D lidar trajectory (Cartographer-like):
/// keyframes, scan-to-local-map matching for sequential constraints, loop
/// closures against frozen submaps found by a branch-and-bound correlative
/// search, Levenberg-Marquardt graph optimisation (MRPT SPA) with rejection
/// of closures that the optimised graph does not support.
/// A loop closure in the final graph: the pose of scan `to` in the frame of scan `from`.
struct Closure {
  std::size_t from = 0, to = 0;
  mrpt::poses::CPose2D z;
};

struct RefineStats {
  std::size_t scans = 0;
  std::size_t keyframes = 0;
  std::size_t sequential_edges = 0;       ///< from scan matching
  std::size_t odometry_edges = 0;         ///< matching failed, odometry increment used
  std::size_t submaps = 0;
  std::size_t loop_closures_tested = 0;   ///< candidate (keyframe, submap) matches run
  std::size_t loop_closures_accepted = 0; ///< passed score and degeneracy checks
  std::size_t loop_closures_rejected = 0; ///< later dropped as inconsistent with the graph
  std::size_t loop_wide_searches = 0;     ///< (keyframe, submap) wide-window matches run
  std::size_t loop_wide_matches = 0;      ///< ... that passed the score, geometry and ambiguity checks
  std::size_t optimizations = 0;
  std::vector<Closure> closures;          ///< the closures active after the final optimisation
  double seconds = 0;                     ///< wall time of refine_trajectory, of which:
  double seconds_sequential = 0, seconds_loops = 0, seconds_optimize = 0, seconds_non_keyframes = 0;
};

/// Refines a trajectory. poses[i] is the initial estimate of scan i (robot
/// body pose in the world, e.g. raw odometry or the filter's best particle);
/// scans[i] carries its sensorPose (laser mount). odometry[i], when given,
/// is the wheel odometry at scan i: its increments predict the motion between
/// scans where they agree with the estimate's, and pull the scan matches
/// (local_*_weight) unless a scan's stamp, stamps[i] (s, file order), bunches
/// up with its neighbours'. Returns one refined pose per
/// scan, in the frame of the initial estimate (the first keyframe is fixed).
/// Null scans are allowed (they follow their keyframe). Deterministic: the
/// result does not depend on the thread count (slam::parallel, the caller's arena). Throws std::invalid_argument when the
/// sizes differ.
std::vector<mrpt::poses::CPose2D> refine_trajectory(
    const std::vector<mrpt::poses::CPose2D>& poses,
    const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>& scans,
    const RefineOptions& options = {}, RefineStats* stats = nullptr,
    const std::vector<mrpt::poses::CPose2D>& odometry = {}, const std::vector<double>& stamps = {});

}  // namespace slam::pose_graph
