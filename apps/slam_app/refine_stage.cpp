#include "refine_stage.hpp"

#include <stdexcept>

#include "json.hpp"

namespace slam::app {

void bind_refine_options(OptionTable& t, RefineStageOptions& o) {
  auto& g = o.graph;
  t.describe_section("refine", "Optional pose-graph refinement of the filter's trajectory (loop closures).");
  t.add("refine", "enabled", &o.enabled, "Refine the filter's best trajectory with a pose graph.");
  t.add("refine", "keyframe_distance", &g.keyframe_distance, "m travelled before a new keyframe.");
  t.add("refine", "keyframe_angle", &g.keyframe_angle, "rad turned before a new keyframe.");
  t.add("refine", "min_range", &g.min_range, "m; shorter beams are ignored.");
  t.add("refine", "max_range", &g.max_range, "m; longer beams (and no-return codes) are ignored.");
  t.add("refine", "match_voxel", &g.match_voxel, "m; scan points used for matching are thinned to this voxel.");
  t.add("refine", "local_translation_weight", &g.local_translation_weight,
        "per m; pull of the predicted pose on the sub-cell fit, against the mean squared point residual (0: none).");
  t.add("refine", "local_rotation_weight", &g.local_rotation_weight, "per rad; the same for the heading.");
  t.add("refine", "odometry_agreement_xy", &g.odometry_agreement_xy,
        "m; the odometry predicts the motion between scans where it agrees with the filter's this well.");
  t.add("refine", "odometry_agreement_phi", &g.odometry_agreement_phi, "rad; the same for the heading.");
  t.add("refine", "irregular_stamp_fraction", &g.irregular_stamp_fraction,
        "A scan whose stamp is closer than this times the median gap to a neighbour's gets no odometry pull.");
  t.add("refine", "grid_resolution", &g.grid_resolution, "m per cell of the matching grids.");
  t.add("refine", "estimate_score_margin", &g.estimate_score_margin, "The estimate's prediction must match this much better than the odometry's.");
  t.add("refine", "match_range_margin", &g.match_range_margin, "m; matched points stop this much short of max_range.");
  t.add("refine", "surface_max_gap", &g.surface_max_gap, "m; consecutive beams this close join into a surface (0: points).");
  t.add("refine", "surface_min_incidence", &g.surface_min_incidence, "rad; joins at a smaller angle to the beam are depth jumps.");
  t.add("refine", "surface_max_offset", &g.surface_max_offset, "m; joins must continue a neighbouring join's line this closely.");
  t.add("refine", "grid_sigma", &g.grid_sigma, "m; std-dev of the Gaussian around each map point.");
  t.add("refine", "local_map_m", &g.local_map_m, "m; previous keyframes within this much travel form the local map ...");
  t.add("refine", "local_map_min_keyframes", &g.local_map_min_keyframes, "... at least this many ...");
  t.add("refine", "local_map_keyframes", &g.local_map_keyframes, "... at most this many.");
  t.add("refine", "local_linear_window", &g.local_linear_window, "m; +- sequential search around the prediction.");
  t.add("refine", "local_angular_window", &g.local_angular_window, "rad; +- sequential search.");
  t.add("refine", "local_angular_step", &g.local_angular_step, "rad; angular step of the sequential search.");
  t.add("refine", "local_prior_linear_sigma", &g.local_prior_linear_sigma, "m; soft pull towards the prediction.");
  t.add("refine", "local_prior_angular_sigma", &g.local_prior_angular_sigma, "rad; soft pull towards the prediction.");
  t.add("refine", "local_prior_linear_sigma_odometry", &g.local_prior_linear_sigma_odometry,
        "m; the same where the odometry predicts the motion (see odometry_agreement_xy).");
  t.add("refine", "local_min_score", &g.local_min_score, "Below this match score, fall back to the odometry increment.");
  t.add("refine", "submap_length", &g.submap_length, "m of travel per loop-closure submap (they start every half of it).");
  t.add("refine", "submap_keyframes", &g.submap_keyframes, "At most this many keyframes per submap.");
  t.add("refine", "loop_every_m", &g.loop_every_m, "m; search closures every this much travel ...");
  t.add("refine", "loop_every", &g.loop_every, "... or every this many keyframes.");
  t.add("refine", "loop_max_candidates", &g.loop_max_candidates, "Nearest candidate submaps tried per keyframe.");
  t.add("refine", "loop_min_gap_m", &g.loop_min_gap_m, "m of travel between a submap's end and the query ...");
  t.add("refine", "loop_min_gap", &g.loop_min_gap, "... and at least this many keyframes.");
  t.add("refine", "loop_retry_m", &g.loop_retry_m, "m; a submap searched is not searched again before this much travel.");
  t.add("refine", "loop_window_xy", &g.loop_window_xy, "m; closure search window +- at no path length between submap and keyframe ...");
  t.add("refine", "loop_window_per_m", &g.loop_window_per_m, "... plus this per metre of path length along the graph ...");
  t.add("refine", "loop_max_window", &g.loop_max_window, "m; ... up to this.");
  t.add("refine", "loop_angular_window", &g.loop_angular_window, "rad; +- closure search at no path length ...");
  t.add("refine", "loop_angular_window_per_m", &g.loop_angular_window_per_m, "rad; ... plus this per metre ...");
  t.add("refine", "loop_max_angular_window", &g.loop_max_angular_window, "rad; ... up to this.");
  t.add("refine", "loop_overlap_radius", &g.loop_overlap_radius, "m; the keyframe must come this close to the submap centre, plus the window.");
  t.add("refine", "loop_grid_resolution", &g.loop_grid_resolution, "m; cells of the coarse closure search grids.");
  t.add("refine", "loop_grid_sigma", &g.loop_grid_sigma, "m; their kernel.");
  t.add("refine", "loop_fine_sigma", &g.loop_fine_sigma, "m; kernel of the fine closure fit (grid_resolution cells).");
  t.add("refine", "loop_min_coarse_score", &g.loop_min_coarse_score, "Coarse closure matches below this are not refined.");
  t.add("refine", "loop_min_score_wide", &g.loop_min_score_wide, "Closure score needed with a search window of 5 m and more.");
  t.add("refine", "loop_max_conflict", &g.loop_max_conflict, "Share of beams newly contradicting free space that rejects a closure (1: off).");
  t.add("refine", "loop_angular_step", &g.loop_angular_step, "rad; angular step of the closure search.");
  t.add("refine", "loop_branch_depth", &g.loop_branch_depth, "Branch-and-bound levels (top step 2^depth cells).");
  t.add("refine", "loop_cached_submaps", &g.loop_cached_submaps, "Submap grids kept in memory.");
  t.add("refine", "loop_min_score", &g.loop_min_score, "Mean likelihood of the scan points to accept a closure.");
  t.add("refine", "loop_min_eigen_ratio", &g.loop_min_eigen_ratio, "Rejects closures in featureless corridors.");
  t.add("refine", "loop_confirm_m", &g.loop_confirm_m, "m; a closure needs a consistent second one within this much travel.");
  t.add("refine", "loop_confirm_xy", &g.loop_confirm_xy, "m; agreement required between the two closures.");
  t.add("refine", "loop_confirm_phi", &g.loop_confirm_phi, "rad; agreement required between the two closures.");
  t.add("refine", "sequential_sigma_xy", &g.sequential_sigma_xy, "m; sequential edge std-dev.");
  t.add("refine", "sequential_sigma_phi", &g.sequential_sigma_phi, "rad; sequential edge std-dev.");
  t.add("refine", "odometry_sigma_xy", &g.odometry_sigma_xy, "m; edge std-dev when scan matching failed.");
  t.add("refine", "odometry_sigma_phi", &g.odometry_sigma_phi, "rad; edge std-dev when scan matching failed.");
  t.add("refine", "loop_sigma_xy", &g.loop_sigma_xy, "m; loop-closure edge std-dev.");
  t.add("refine", "loop_sigma_phi", &g.loop_sigma_phi, "rad; loop-closure edge std-dev.");
  t.add("refine", "outlier_xy", &g.outlier_xy, "m; closures with a larger residual after optimising are dropped.");
  t.add("refine", "outlier_phi", &g.outlier_phi, "rad; closures with a larger residual after optimising are dropped.");
  t.add("refine", "optimize_every", &g.optimize_every, "Min keyframes between optimisations triggered by closures.");
  t.add("refine", "optimize_growth", &g.optimize_growth, "... and at least this fraction of the keyframes so far.");
  t.add("refine", "optimizer_iterations", &g.optimizer_iterations, "Levenberg-Marquardt iterations while mapping.");
  t.add("refine", "final_optimizer_iterations", &g.final_optimizer_iterations, "... and for the final optimisation.");
  t.add("refine", "rejection_rounds", &g.rejection_rounds,
        "Re-solves that drop inconsistent closures per optimisation while mapping (the final one takes up to 20).");
  t.add("refine", "refine_non_keyframes", &g.refine_non_keyframes, "Match non-keyframe scans too (else they follow their keyframe).");
  t.add("refine", "threads", &g.threads, "Worker threads (results do not depend on it).");
}

RefineStageResult run_refine_stage(const RefineStageOptions& o, const io::SensorLog& log,
                                   const std::vector<odometry::TimedPose>& estimate,
                                   const std::vector<odometry::TimedPose>& odometry) {
  if (estimate.size() != log.scans.size() || odometry.size() != log.scans.size())
    throw std::logic_error("refine: the estimate and the odometry must hold one pose per scan");
  std::vector<mrpt::poses::CPose2D> odo;
  odo.reserve(odometry.size());
  std::vector<double> stamps;
  for (const auto& p : odometry) odo.push_back(p.pose), stamps.push_back(p.t);
  std::vector<mrpt::poses::CPose2D> poses;
  poses.reserve(estimate.size());
  for (const auto& p : estimate) poses.push_back(p.pose);
  const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr> scans(log.scans.begin(), log.scans.end());
  pose_graph::RefineStats st;
  const auto refined = pose_graph::refine_trajectory(poses, scans, o.graph, &st, odo, stamps);
  RefineStageResult r;
  r.trajectory.reserve(refined.size());
  for (std::size_t i = 0; i < refined.size(); ++i) r.trajectory.push_back({estimate[i].t, refined[i]});
  r.seconds = st.seconds;
  Json j;
  j.begin_object()
      .field("keyframes", double(st.keyframes))
      .field("sequential_edges", double(st.sequential_edges))
      .field("odometry_edges", double(st.odometry_edges))
      .field("submaps", double(st.submaps))
      .field("loop_closures_tested", double(st.loop_closures_tested))
      .field("loop_closures_accepted", double(st.loop_closures_accepted))
      .field("loop_closures_rejected", double(st.loop_closures_rejected))
      .field("loop_closures_conflicting", double(st.loop_closures_conflicting))
      .field("optimizations", double(st.optimizations))
      .field("seconds", st.seconds)
      .field("sequential_s", st.seconds_sequential)
      .field("loops_s", st.seconds_loops)
      .field("optimize_s", st.seconds_optimize)
      .field("non_keyframes_s", st.seconds_non_keyframes)
      .end_object();
  r.summary_json = j.str();
  return r;
}

}  // namespace slam::app
