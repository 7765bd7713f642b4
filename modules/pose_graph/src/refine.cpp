#include "slam/pose_graph/refine.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "constraint_builder.hpp"
#include "graph.hpp"
#include "keyframes.hpp"
#include "motion_prediction.hpp"
#include "non_keyframe_pass.hpp"
#include "optimizer.hpp"
#include "submaps.hpp"

namespace slam::pose_graph {
namespace {

using mrpt::poses::CPose2D;

template <class F>
void timed(double& acc, F fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  acc += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void check_sizes(std::size_t poses, std::size_t other, const char* what) {
  if (other != poses)
    throw std::invalid_argument("refine_trajectory: " + std::to_string(poses) + " poses but " +
                                std::to_string(other) + " " + what);
}

/// Adds the keyframes one by one (sequential edge, submaps, loop closures),
/// optimising as closures arrive, and once more at the end.
void build_graph(Graph& graph, const MotionPrediction& prediction, const RefineOptions& o, RefineStats& st) {
  Submaps submaps(o);
  ConstraintBuilder constraints(o, prediction, st);
  graph.poses.push_back(graph.keyframes[0].init);
  graph.travel.push_back(0.0);
  graph.local_score.push_back(0.0);
  int last_opt = 0;
  bool pending = false;
  for (int k = 1; k < static_cast<int>(graph.keyframes.size()); ++k) {
    timed(st.seconds_sequential, [&] { constraints.add_sequential(graph, k); });
    submaps.add_if_complete(graph, k);
    timed(st.seconds_loops, [&] {
      if (k % std::max(1, o.loop_every) == 0 && constraints.add_loop_closures(graph, submaps, k)) pending = true;
    });
    // Optimising costs O(graph size): the interval grows with the graph.
    const int interval = std::max(o.optimize_every, static_cast<int>(o.optimize_growth * k));
    if (pending && k - last_opt >= interval) {
      timed(st.seconds_optimize, [&] { optimize(graph, o, o.optimizer_iterations, o.rejection_rounds, st); });
      pending = false, last_opt = k;
    }
  }
  st.submaps = submaps.size();
  if (pending || st.loop_closures_accepted > 0)
    timed(st.seconds_optimize, [&] { optimize(graph, o, o.final_optimizer_iterations, kFinalRejectionRounds, st); });
  for (const auto& e : graph.edges)
    if (e.loop && e.active) st.closures.push_back({graph.keyframes[e.from].scan, graph.keyframes[e.to].scan, e.z});
}

}  // namespace

std::vector<CPose2D> refine_trajectory(const std::vector<CPose2D>& poses, const ScanList& scans,
                                       const RefineOptions& options, RefineStats* stats,
                                       const std::vector<CPose2D>& odometry, const std::vector<double>& stamps) {
  check_sizes(poses.size(), scans.size(), "scans");
  if (!odometry.empty()) check_sizes(poses.size(), odometry.size(), "odometry poses");
  if (!stamps.empty()) check_sizes(poses.size(), stamps.size(), "stamps");
  const auto t0 = std::chrono::steady_clock::now();
  RefineStats st;
  st.scans = poses.size();
  Graph graph;
  graph.keyframes = select_keyframes(poses, scans, options);
  st.keyframes = graph.keyframes.size();
  std::vector<CPose2D> out = poses;
  if (!graph.keyframes.empty()) {
    const MotionPrediction prediction(poses, odometry, stamps, options);
    build_graph(graph, prediction, options, st);
    timed(st.seconds_non_keyframes, [&] { out = match_non_keyframe_scans(graph, scans, prediction, options); });
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
  return out;
}

}  // namespace slam::pose_graph
