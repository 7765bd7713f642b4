#include "non_keyframe_pass.hpp"

#include <algorithm>
#include <utility>

#include "slam/parallel/parallel.hpp"
#include "slam/scan_matching/branch_and_bound.hpp"

namespace slam::pose_graph {
namespace {

using mrpt::poses::CPose2D;
using scan_matching::LikelihoodGrid;

/// Scan i matched against `grid` from each guess; the best good fit replaces out_i.
void match_scan(const std::vector<LikelihoodGrid>& grid, const std::vector<Point2>& match,
                const std::vector<std::pair<CPose2D, bool>>& guesses, const MotionPrediction& prediction,
                const RefineOptions& o, CPose2D& out_i) {
  scan_matching::SearchWindow so;
  so.linear = 2 * o.grid_resolution, so.angular = 3 * o.local_angular_step;
  so.angular_step = o.local_angular_step;
  double best = -1;
  for (const auto& [guess, from_odometry] : guesses) {
    const auto coarse = scan_matching::correlative_search(grid, match, guess, so);
    const auto fine =
        scan_matching::refine_pose(grid[0], match, coarse.pose, prediction.prior(guess, from_odometry, match.size()), {});
    if (fine.score >= o.local_min_score && (fine.pose - coarse.pose).norm() < 2 * o.grid_resolution &&
        fine.score > best)
      out_i = fine.pose, best = fine.score;
  }
}

/// Matches the scans that follow keyframe k (its `members`).
void match_members(const Graph& graph, int k, const std::vector<std::size_t>& members, const ScanList& scans,
                   const MotionPrediction& prediction, const RefineOptions& o, std::vector<CPose2D>& out) {
  const auto& kf = graph.keyframes;
  const auto& est = graph.poses;
  const int nk = static_cast<int>(kf.size());
  const int half = std::max(1, o.local_map_keyframes / 2);
  std::vector<Point2> pts;
  for (int j = std::max(0, k - half); j <= std::min(nk - 1, k + half); ++j)
    append_transformed(kf[j].map_points, est[j], pts);
  const std::vector<LikelihoodGrid> grid{LikelihoodGrid(pts, o.grid_resolution, o.grid_sigma)};
  for (std::size_t i : members) {
    const auto match = thinned_points(*scans[i], o, o.match_voxel);
    if (match.size() < 10) continue;
    // Odometry can be wrong for single scans (stamps out of order): the
    // scan is also tried where the next keyframe, and the interpolation
    // between the two keyframes, put it; the best fit wins.
    bool odo_a = false, odo_b = false;
    std::vector<std::pair<CPose2D, bool>> guesses{{est[k] + prediction.motion(kf[k].scan, i, &odo_a), odo_a}};
    if (k + 1 < nk) {
      guesses.emplace_back(est[k + 1] + prediction.motion(kf[k + 1].scan, i, &odo_b), odo_b);
      const double a = double(i - kf[k].scan) / double(kf[k + 1].scan - kf[k].scan);
      const CPose2D d = est[k + 1] - est[k];
      guesses.emplace_back(est[k] + CPose2D(a * d.x(), a * d.y(), a * d.phi()), false);
    }
    match_scan(grid, match, guesses, prediction, o, out[i]);
  }
}

}  // namespace

std::vector<CPose2D> match_non_keyframe_scans(const Graph& graph, const ScanList& scans,
                                              const MotionPrediction& prediction, const RefineOptions& o) {
  const auto& kf = graph.keyframes;
  const std::size_t n = scans.size();
  std::vector<CPose2D> out(n);
  std::vector<int> owner(n, 0);  // keyframe each scan follows
  for (std::size_t i = 0, k = 0; i < n; ++i) {
    while (k + 1 < kf.size() && kf[k + 1].scan <= i) ++k;
    owner[i] = static_cast<int>(k);
    out[i] = graph.poses[k] + prediction.motion(kf[k].scan, i);
  }
  if (!o.refine_non_keyframes) return out;
  std::vector<std::vector<std::size_t>> members(kf.size());
  for (std::size_t i = 0; i < n; ++i)
    if (scans[i] && kf[owner[i]].scan != i) members[owner[i]].push_back(i);
  parallel::for_each(kf.size(), [&](std::size_t k) {
    if (!members[k].empty()) match_members(graph, static_cast<int>(k), members[k], scans, prediction, o, out);
  });
  return out;
}

}  // namespace slam::pose_graph
