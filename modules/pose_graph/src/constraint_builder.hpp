#pragma once
#include <functional>
#include <vector>

#include "graph.hpp"
#include "motion_prediction.hpp"
#include "submaps.hpp"
#include "slam/pose_graph/refine.hpp"
#include "slam/scan_matching/branch_and_bound.hpp"

namespace slam::pose_graph {

/// Finds the graph's constraints by scan matching: the sequential one that
/// places each new keyframe against the local map of the keyframes before
/// it, and loop closures against old submaps.
class ConstraintBuilder {
 public:
  ConstraintBuilder(const RefineOptions& o, const MotionPrediction& prediction, RefineStats& stats)
      : o_(o), prediction_(prediction), st_(stats) {}

  /// Places keyframe k (k >= 1) after keyframe k-1: appends its pose, path
  /// length and the edge between them (odometry-weak when the match fails).
  void add_sequential(Graph& graph, int k) const;

  /// Tries the nearest old submaps for keyframe k, and those where a recent
  /// unconfirmed closure puts it; where none matches, now and then every old
  /// submap within the drift bound (the wide search). Adds the closures that
  /// are confirmed. True when one was added.
  bool add_loop_closures(Graph& graph, Submaps& submaps, int k);

 private:
  using Window = std::function<scan_matching::SearchWindow(const Submap&)>;
  /// Matches keyframe k, assumed at world pose `world`, against each submap
  /// in its window; the matches that pass the score and geometry checks
  /// (and, when `wide`, the ambiguity check).
  std::vector<Edge> match(const Graph& graph, Submaps& submaps, int k, const mrpt::poses::CPose2D& world,
                          const std::vector<int>& ids, const Window& window, double min_score, bool wide);
  /// Keyframe k's points with those of the n-1 keyframes before it, in k's
  /// frame, thinned to match_voxel (n <= 1: the keyframe's scan).
  std::vector<Point2> local_submap(const Graph& graph, int k, int n) const;
  /// Where the recent closures that the estimate does not yet follow put keyframe k.
  std::vector<mrpt::poses::CPose2D> pending_poses(const Graph& graph, int k) const;
  std::vector<Edge> wide_search(const Graph& graph, Submaps& submaps, int k);

  /// A closure joins the graph once another one, from a different recent
  /// keyframe, predicts the same pose for it (through the sequential motion in
  /// between): one good-looking match alone is too often a look-alike place.
  bool confirm(Graph& graph, const Edge& closure);

  const RefineOptions& o_;
  const MotionPrediction& prediction_;
  RefineStats& st_;
  std::vector<Edge> candidates_;  // recent closures that passed the match checks
  int misses_ = 0;                // loop searches in a row without a match
};

}  // namespace slam::pose_graph
