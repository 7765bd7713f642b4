#pragma once
#include "graph.hpp"
#include "slam/pose_graph/refine.hpp"

namespace slam::pose_graph {

/// The final optimisation re-solves until every closure is consistent, within this many rounds.
constexpr int kFinalRejectionRounds = 20;

/// Levenberg-Marquardt over the active edges (MRPT's sparse SPA), keyframe 0
/// fixed; then drops the loop closures the result disagrees with (residual
/// beyond outlier_xy / outlier_phi) and solves again, until every active
/// closure is consistent or after `max_rounds` (while mapping, later
/// optimisations finish the job). Updates graph.poses and the stats.
void optimize(Graph& graph, const RefineOptions& o, int iterations, int max_rounds, RefineStats& stats);

}  // namespace slam::pose_graph
