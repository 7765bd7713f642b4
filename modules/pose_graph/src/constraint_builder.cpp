#include "constraint_builder.hpp"

#include <algorithm>

#include "keyframes.hpp"
#include "slam/parallel/parallel.hpp"
#include "slam/scan_matching/branch_and_bound.hpp"

namespace slam::pose_graph {

using mrpt::poses::CPose2D;
using scan_matching::correlative_search;
using scan_matching::refine_pose;

void ConstraintBuilder::add_sequential(Graph& graph, int k) const {
  const auto& kf = graph.keyframes;
  auto& est = graph.poses;
  bool from_odometry = false;
  const CPose2D odo = prediction_.motion(kf[k - 1].scan, kf[k].scan, &from_odometry);
  const CPose2D guess = est[k - 1] + odo;
  // Local map in the world frame (frame of keyframe k-1 would do equally).
  std::vector<Point2> pts;
  for (int j = std::max(0, k - o_.local_map_keyframes); j < k; ++j) append_transformed(kf[j].map_points, est[j], pts);
  // Only the part of the map the scan can reach within the window (speed).
  const auto box = reach(kf[k].match_points, guess, o_.local_linear_window + 1.0);
  const auto pyramid =
      scan_matching::build_pyramid(LikelihoodGrid(pts, o_.grid_resolution, o_.grid_sigma, &box), 3);
  scan_matching::SearchWindow so;
  so.linear = o_.local_linear_window, so.angular = o_.local_angular_window;
  so.angular_step = o_.local_angular_step;
  so.prior_linear_sigma = o_.local_prior_linear_sigma, so.prior_angular_sigma = o_.local_prior_angular_sigma;
  // Where the odometry is trusted, a look-alike stretch of corridor half a
  // metre away must not win on a marginally better score.
  if (from_odometry) so.prior_linear_sigma = o_.local_prior_linear_sigma_odometry;
  const auto& points = kf[k].match_points;
  const auto coarse = correlative_search(pyramid, points, guess, so);
  const auto fine = refine_pose(pyramid[0], points, coarse.pose, prediction_.prior(guess, from_odometry, points.size()), {});
  const bool ok = fine.score >= o_.local_min_score && (fine.pose - coarse.pose).norm() < 2 * o_.grid_resolution;
  const CPose2D pose = ok ? fine.pose : guess;
  est.push_back(pose);
  graph.travel.push_back(graph.travel.back() + (pose - est[k - 1]).norm());
  Edge e;
  e.from = k - 1, e.to = k, e.z = pose - est[k - 1];
  e.sigma_xy = ok ? o_.sequential_sigma_xy : o_.odometry_sigma_xy;
  e.sigma_phi = ok ? o_.sequential_sigma_phi : o_.odometry_sigma_phi;
  graph.edges.push_back(e);
  ++(ok ? st_.sequential_edges : st_.odometry_edges);
}

bool ConstraintBuilder::add_loop_closures(Graph& graph, Submaps& submaps, int k) {
  const std::vector<int> ids = submaps.candidates(graph, k);
  if (ids.empty()) return false;
  submaps.ensure_pyramids(ids);
  const auto& est = graph.poses;
  const auto& points = graph.keyframes[k].match_points;
  std::vector<scan_matching::Refinement> res(ids.size());
  parallel::for_each(ids.size(), [&](std::size_t i) {
    const Submap& m = submaps[ids[i]];
    scan_matching::SearchWindow so;
    // The estimate cannot have drifted more than the path since the anchor allows.
    so.linear = std::min(o_.loop_linear_window,
                                o_.loop_gate_xy + o_.loop_gate_per_m * (graph.travel[k] - graph.travel[m.first]));
    so.angular = o_.loop_angular_window;
    so.angular_step = o_.loop_angular_step;
    const CPose2D guess = est[k] - est[m.first];
    const auto coarse = correlative_search(*m.pyramid, points, guess, so);
    res[i] = refine_pose((*m.pyramid)[0], points, coarse.pose, {}, {});
    if ((res[i].pose - coarse.pose).norm() > 2 * o_.grid_resolution) res[i].score = 0;
  });
  st_.loop_closures_tested += ids.size();
  bool added = false;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (res[i].score < o_.loop_min_score || res[i].eigen_ratio < o_.loop_min_eigen_ratio) continue;
    Edge e;
    e.from = submaps[ids[i]].first, e.to = k, e.z = res[i].pose;
    e.sigma_xy = o_.loop_sigma_xy, e.sigma_phi = o_.loop_sigma_phi, e.loop = true;
    added = confirm(graph, e) || added;
  }
  return added;
}

bool ConstraintBuilder::confirm(Graph& graph, const Edge& c) {
  const auto& est = graph.poses;
  const auto too_old = [&](const Edge& p) { return c.to - p.to > o_.loop_confirm_keyframes; };
  candidates_.erase(std::remove_if(candidates_.begin(), candidates_.end(), too_old), candidates_.end());
  const CPose2D via_c = est[c.from] + c.z;
  bool accepted = false;
  for (auto& p : candidates_) {
    if (p.to == c.to) continue;
    const CPose2D via_p = est[p.from] + p.z + ((-est[p.to]) + est[c.to]);
    const CPose2D d = (-via_p) + via_c;
    if (d.norm() > o_.loop_confirm_xy || std::abs(d.phi()) > o_.loop_confirm_phi) continue;
    if (!p.active) {  // `active` marks candidates already in the graph
      p.active = true;
      graph.edges.push_back(p);
      ++st_.loop_closures_accepted;
    }
    accepted = true;
  }
  Edge e = c;
  e.active = accepted;
  if (accepted) {
    graph.edges.push_back(e);
    ++st_.loop_closures_accepted;
  }
  candidates_.push_back(e);
  return accepted;
}

}  // namespace slam::pose_graph
