#include "constraint_builder.hpp"

#include <algorithm>
#include <cmath>

#include "keyframes.hpp"
#include "slam/parallel/parallel.hpp"
#include "slam/scan_matching/branch_and_bound.hpp"
#include "slam/scan_matching/scan_points.hpp"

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
  graph.local_score.push_back(fine.score);
  Edge e;
  e.from = k - 1, e.to = k, e.z = pose - est[k - 1];
  e.sigma_xy = ok ? o_.sequential_sigma_xy : o_.odometry_sigma_xy;
  e.sigma_phi = ok ? o_.sequential_sigma_phi : o_.odometry_sigma_phi;
  graph.edges.push_back(e);
  ++(ok ? st_.sequential_edges : st_.odometry_edges);
}

bool ConstraintBuilder::add_loop_closures(Graph& graph, Submaps& submaps, int k) {
  const auto& est = graph.poses;
  // The estimate cannot have drifted more than the path since the anchor allows.
  const Window near = [&](const Submap& m) {
    scan_matching::SearchWindow so;
    so.linear = std::min(o_.loop_linear_window,
                         o_.loop_gate_xy + o_.loop_gate_per_m * (graph.travel[k] - graph.travel[m.first]));
    so.angular = o_.loop_angular_window, so.angular_step = o_.loop_angular_step;
    return so;
  };
  std::vector<Edge> found = match(graph, submaps, k, est[k], submaps.candidates(graph, k, est[k]), near, o_.loop_min_score, false);
  // A closure the estimate does not follow yet (found by the wide search) is
  // confirmed where it says this keyframe is, within the gate.
  const Window gate = [&](const Submap&) {
    scan_matching::SearchWindow so;
    so.linear = o_.loop_gate_xy, so.angular = o_.loop_angular_window, so.angular_step = o_.loop_angular_step;
    return so;
  };
  if (o_.loop_wide_every > 0 && o_.loop_wide_follow)
    for (const CPose2D& pose : pending_poses(graph, k))
      for (Edge& e : match(graph, submaps, k, pose, submaps.candidates(graph, k, pose), gate, o_.loop_min_score, false))
        found.push_back(e);
  if (found.empty() && o_.loop_wide_every > 0 && ++misses_ % o_.loop_wide_every == 0) found = wide_search(graph, submaps, k);
  if (!found.empty()) misses_ = 0;
  bool added = false;
  for (const Edge& e : found) added = confirm(graph, e) || added;
  return added;
}

std::vector<Point2> ConstraintBuilder::local_submap(const Graph& graph, int k, int n) const {
  const auto& kf = graph.keyframes;
  if (n <= 1) return kf[k].match_points;
  // The sequential chain is right over a few metres: the keyframes before k
  // in k's frame show the corridor around it (the doors, rooms and turns
  // that set one room of a row apart from the next).
  std::vector<Point2> pts;
  const CPose2D inv = -graph.poses[k];
  for (int j = std::max(0, k - n + 1); j <= k; ++j) append_transformed(kf[j].match_points, inv + graph.poses[j], pts);
  return scan_matching::voxel_filter(pts, o_.match_voxel);
}

std::vector<Edge> ConstraintBuilder::match(const Graph& graph, Submaps& submaps, int k, const CPose2D& world,
                                           const std::vector<int>& ids, const Window& window, double min_score,
                                           bool wide) {
  // A look-alike place fits worse than the keyframe fits where it surely is
  // (its own sequential match): the bar scales with the sensor and the scene.
  const double relative = wide ? std::max(o_.loop_relative_score, o_.loop_wide_relative_score) : o_.loop_relative_score;
  if (ids.empty() || (wide && graph.local_score[k] <= 0)) return {};
  const bool merged = wide && o_.loop_wide_target_submaps > 0;
  if (!merged) submaps.ensure_pyramids(ids);
  const auto& est = graph.poses;
  const auto& points = graph.keyframes[k].match_points;
  const int n = wide ? o_.loop_wide_query_keyframes : o_.loop_query_keyframes;
  // The search places the query (the scan, or its local submap); the scan
  // alone is then scored where the query put it, so the bars keep their meaning.
  const std::vector<Point2> query = local_submap(graph, k, n);
  const double prune = n > 1 ? o_.loop_query_min_score : min_score;
  std::vector<scan_matching::Refinement> res(ids.size());
  parallel::for_each(ids.size(), [&](std::size_t i) {
    const Submap& m = submaps[ids[i]];
    const auto target = merged ? submaps.merged_pyramid(graph, k, ids[i], o_.loop_wide_target_submaps) : m.pyramid;
    const auto& pyramid = *target;
    scan_matching::SearchWindow so = window(m);
    if (wide) so.min_score = prune;
    const CPose2D guess = world - est[m.first];
    const auto coarse = correlative_search(pyramid, query, guess, so);
    const CPose2D placed = n > 1 ? refine_pose(pyramid[0], query, coarse.pose, {}, {}).pose : coarse.pose;
    res[i] = refine_pose(pyramid[0], points, placed, {}, {});
    if ((res[i].pose - coarse.pose).norm() > 2 * o_.grid_resolution) res[i].score = 0;
    if (!wide || coarse.score <= 0 || res[i].score < min_score) return;
    // Look-alike rooms: another place, clearly apart, that fits nearly as well.
    so.min_score = o_.loop_wide_ambiguity * coarse.score;
    so.exclude = coarse.pose, so.exclude_radius = o_.loop_wide_distinct, so.exclude_angle = M_PI;
    if (correlative_search(pyramid, query, guess, so).score > 0) res[i].score = 0;
  });
  (wide ? st_.loop_wide_searches : st_.loop_closures_tested) += ids.size();
  std::vector<Edge> out;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (res[i].score < min_score || res[i].eigen_ratio < o_.loop_min_eigen_ratio) continue;
    if (res[i].score < relative * graph.local_score[k]) continue;
    Edge e;
    e.from = submaps[ids[i]].first, e.to = k, e.z = res[i].pose;
    e.sigma_xy = o_.loop_sigma_xy, e.sigma_phi = o_.loop_sigma_phi, e.loop = true;
    out.push_back(e);
    if (wide) ++st_.loop_wide_matches;
  }
  return out;
}

std::vector<CPose2D> ConstraintBuilder::pending_poses(const Graph& graph, int k) const {
  const auto& est = graph.poses;
  std::vector<CPose2D> out;
  for (auto p = candidates_.rbegin(); p != candidates_.rend() && out.size() < 2; ++p) {
    if (p->to == k || k - p->to > o_.loop_confirm_keyframes) continue;
    const CPose2D pose = est[p->from] + p->z + ((-est[p->to]) + est[k]);
    if ((pose - est[k]).norm() <= o_.loop_gate_xy) continue;  // the near search covers it
    const auto same = [&](const CPose2D& q) { return (q - pose).norm() <= o_.loop_confirm_xy; };
    if (std::none_of(out.begin(), out.end(), same)) out.push_back(pose);
  }
  return out;
}

std::vector<Edge> ConstraintBuilder::wide_search(const Graph& graph, Submaps& submaps, int k) {
  const auto path = [&](const Submap& m) { return graph.travel[k] - graph.travel[m.first]; };
  const auto linear = [&](const Submap& m) {
    return std::min(o_.loop_wide_max_window, o_.loop_wide_xy + o_.loop_wide_per_m * path(m));
  };
  const Window wide = [&](const Submap& m) {
    scan_matching::SearchWindow so;
    so.linear = linear(m);
    so.angular = std::min(M_PI, o_.loop_wide_angular + o_.loop_wide_angular_per_m * path(m));
    so.angular_step = o_.loop_angular_step;
    return so;
  };
  const auto ids = submaps.wide_candidates(graph, k, [&](int id) { return linear(submaps[id]); });
  auto found = match(graph, submaps, k, graph.poses[k], ids, wide, o_.loop_wide_min_score, true);
  submaps.release_pyramids(ids);
  return found;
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
