#pragma once
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <vector>

#include "slam/scan_matching/point.hpp"

namespace slam::pose_graph {

using scan_matching::Point2;

/// A scan chosen as a graph node, with its points in the robot frame.
struct Keyframe {
  std::size_t scan = 0;
  mrpt::poses::CPose2D init;         ///< initial estimate
  std::vector<Point2> map_points;    ///< thinned to the grid resolution
  std::vector<Point2> match_points;  ///< thinned to match_voxel
};

/// A constraint: the pose of keyframe `to` in the frame of keyframe `from`.
struct Edge {
  int from = 0, to = 0;
  mrpt::poses::CPose2D z;
  double sigma_xy = 0, sigma_phi = 0;
  bool loop = false, active = true;
};

/// The graph as it grows: every keyframe, the current pose of those added
/// so far, and the edges between them.
struct Graph {
  std::vector<Keyframe> keyframes;
  std::vector<mrpt::poses::CPose2D> poses;  ///< one per keyframe added so far
  std::vector<double> travel;               ///< path length up to each keyframe added, m
  std::vector<double> local_score;          ///< each keyframe's fit to its local map (sequential match score)
  std::vector<Edge> edges;
};

}  // namespace slam::pose_graph
