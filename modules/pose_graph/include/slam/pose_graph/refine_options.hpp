#pragma once

namespace slam::pose_graph {

/// Pose-graph refinement settings; keys and meanings in declare_options below.
struct RefineOptions {
  double keyframe_distance = 0.20, keyframe_angle = 0.17;
  double min_range = 0.10, max_range = 30.0, match_voxel = 0.10;
  double grid_resolution = 0.05, grid_sigma = 0.05;
  // Sequential matching: scan to local map
  int local_map_keyframes = 10;
  double local_linear_window = 0.30, local_angular_window = 0.26, local_angular_step = 0.0175;
  double local_prior_linear_sigma = 0.5, local_prior_angular_sigma = 0.35, local_prior_linear_sigma_odometry = 0.2;
  double local_min_score = 0.30;
  double local_translation_weight = 0, local_rotation_weight = 0;
  double odometry_agreement_xy = 0.10, odometry_agreement_phi = 0.10, irregular_stamp_fraction = 0.3;
  // Submaps and loop closure
  int submap_keyframes = 20;
  int loop_every = 3;
  double loop_search_radius = 6.0;
  int loop_max_candidates = 3, loop_min_gap = 60;
  double loop_linear_window = 2.0, loop_gate_xy = 0.5, loop_gate_per_m = 0.10;
  double loop_angular_window = 0.35, loop_angular_step = 0.0175;
  int loop_branch_depth = 6, loop_cached_submaps = 24;
  double loop_min_score = 0.55, loop_min_eigen_ratio = 0.10, loop_relative_score = 0;
  int loop_confirm_keyframes = 20;
  double loop_confirm_xy = 0.25, loop_confirm_phi = 0.05;
  // Wide loop search where the near one finds nothing (0 = off)
  int loop_wide_every = 0, loop_wide_candidates = 2, loop_wide_retry = 40;
  double loop_wide_xy = 1.0, loop_wide_per_m = 0.03, loop_wide_max_window = 16;
  double loop_wide_angular = 0.3, loop_wide_angular_per_m = 0.0005;
  double loop_wide_min_score = 0.65, loop_wide_ambiguity = 0.9, loop_wide_distinct = 1.5;
  double loop_wide_relative_score = 0.92;
  bool loop_wide_follow = false;
  // Match the keyframe's local submap (it and the keyframes before it), not its scan alone (1 = scan)
  int loop_query_keyframes = 1, loop_wide_query_keyframes = 1, loop_wide_target_submaps = 0;
  double loop_query_min_score = 0.35;
  // Graph
  double sequential_sigma_xy = 0.02, sequential_sigma_phi = 0.0087;
  double odometry_sigma_xy = 0.10, odometry_sigma_phi = 0.05;
  double loop_sigma_xy = 0.05, loop_sigma_phi = 0.0175;
  double outlier_xy = 0.30, outlier_phi = 0.09;
  int optimize_every = 20;
  double optimize_growth = 0.05;
  int optimizer_iterations = 10, final_optimizer_iterations = 30, rejection_rounds = 3;
  bool refine_non_keyframes = true;
};

/// RefineOptions' ini keys ([refine]), each with its one line of doc.
template <class Keys>
void declare_options(Keys& k, RefineOptions& o) {
  k.add("keyframe_distance", o.keyframe_distance, "m travelled (initial estimate) before a new keyframe.");
  k.add("keyframe_angle", o.keyframe_angle, "rad turned before a new keyframe.");
  k.add("min_range", o.min_range, "m; shorter beams are ignored.");
  k.add("max_range", o.max_range, "m; longer beams (and no-return codes) are ignored.");
  k.add("match_voxel", o.match_voxel, "m; scan points used for matching are thinned to this voxel.");
  k.add("grid_resolution", o.grid_resolution, "m per cell of the matching grids.");
  k.add("grid_sigma", o.grid_sigma, "m; std-dev of the Gaussian around each map point.");
  k.add("local_map_keyframes", o.local_map_keyframes, "Previous keyframes forming the local map.");
  k.add("local_linear_window", o.local_linear_window, "m; +- sequential search around the prediction.");
  k.add("local_angular_window", o.local_angular_window, "rad; +- sequential search.");
  k.add("local_angular_step", o.local_angular_step, "rad; angular step of the sequential search (the refinement resolves finer).");
  k.add("local_prior_linear_sigma", o.local_prior_linear_sigma, "m; soft pull of the search towards the prediction (breaks ties in corridors).");
  k.add("local_prior_angular_sigma", o.local_prior_angular_sigma, "rad; the same for the heading.");
  k.add("local_prior_linear_sigma_odometry", o.local_prior_linear_sigma_odometry, "m; the same where the odometry predicts the motion (see odometry_agreement_xy).");
  k.add("local_min_score", o.local_min_score, "Below this match score, fall back to the predicted increment (a weak edge).");
  k.add("local_translation_weight", o.local_translation_weight, "per m; pull of the predicted pose on the sub-cell fit, against the mean squared point residual (0: none).");
  k.add("local_rotation_weight", o.local_rotation_weight, "per rad; the same for the heading.");
  k.add("odometry_agreement_xy", o.odometry_agreement_xy, "m; the odometry predicts the motion between scans where it agrees with the estimate this well.");
  k.add("odometry_agreement_phi", o.odometry_agreement_phi, "rad; the same for the heading.");
  k.add("irregular_stamp_fraction", o.irregular_stamp_fraction, "A scan whose stamp is closer than this times the median gap to a neighbour's gets no odometry pull.");
  k.add("submap_keyframes", o.submap_keyframes, "Keyframes per loop-closure submap; one starts every half of this.");
  k.add("loop_every", o.loop_every, "Search closures for every n-th keyframe.");
  k.add("loop_search_radius", o.loop_search_radius, "m; submap centres nearer than this are candidates.");
  k.add("loop_max_candidates", o.loop_max_candidates, "Nearest candidate submaps tried per keyframe.");
  k.add("loop_min_gap", o.loop_min_gap, "Keyframes between a submap's end and the query.");
  k.add("loop_linear_window", o.loop_linear_window, "m; +- closure search around the estimate.");
  k.add("loop_gate_xy", o.loop_gate_xy, "m; closure window limit: gate_xy + gate_per_m * path length since the submap.");
  k.add("loop_gate_per_m", o.loop_gate_per_m, "Closure window growth per metre travelled since the submap (larger corrections are look-alike places).");
  k.add("loop_angular_window", o.loop_angular_window, "rad; +- closure search.");
  k.add("loop_angular_step", o.loop_angular_step, "rad; angular step of the closure search.");
  k.add("loop_branch_depth", o.loop_branch_depth, "Branch-and-bound levels (top step 2^depth cells).");
  k.add("loop_cached_submaps", o.loop_cached_submaps, "Submap grids kept in memory (rebuilt when needed again).");
  k.add("loop_min_score", o.loop_min_score, "Mean likelihood of the scan points to accept a closure.");
  k.add("loop_relative_score", o.loop_relative_score, "A closure must score this fraction of the keyframe's own sequential match (0: no such bar).");
  k.add("loop_min_eigen_ratio", o.loop_min_eigen_ratio, "min/max eigenvalue of the translation information; rejects closures in featureless corridors.");
  k.add("loop_confirm_keyframes", o.loop_confirm_keyframes, "A closure needs a consistent second one within this many keyframes.");
  k.add("loop_confirm_xy", o.loop_confirm_xy, "m; agreement required between the two closures.");
  k.add("loop_confirm_phi", o.loop_confirm_phi, "rad; agreement required between the two closures.");
  k.add("loop_wide_every", o.loop_wide_every, "Wide search on every n-th loop search that found no closure (0: off): every old submap the drift bound allows.");
  k.add("loop_wide_candidates", o.loop_wide_candidates, "Submaps a wide search tries at most, nearest first (the per-keyframe budget).");
  k.add("loop_wide_retry", o.loop_wide_retry, "Keyframes before a wide search tries the same submap again.");
  k.add("loop_wide_xy", o.loop_wide_xy, "m; wide window: the estimate may be loop_wide_xy + loop_wide_per_m * path since the submap off...");
  k.add("loop_wide_per_m", o.loop_wide_per_m, "... growing by this much per metre travelled (the drift bound of the sequential matches).");
  k.add("loop_wide_max_window", o.loop_wide_max_window, "m; wide window cap (the time budget).");
  k.add("loop_wide_angular", o.loop_wide_angular, "rad; wide window heading: +- this plus loop_wide_angular_per_m per metre, at most pi.");
  k.add("loop_wide_angular_per_m", o.loop_wide_angular_per_m, "rad per metre travelled since the submap.");
  k.add("loop_wide_min_score", o.loop_wide_min_score, "Mean likelihood of the scan points for a wide match (the window holds more look-alikes).");
  k.add("loop_wide_ambiguity", o.loop_wide_ambiguity, "A wide match is dropped when another place scores this fraction of it...");
  k.add("loop_wide_distinct", o.loop_wide_distinct, "... at least this many m away (look-alike rooms).");
  k.add("loop_wide_relative_score", o.loop_wide_relative_score, "The same bar for wide matches (the larger of the two applies).");
  k.add("loop_wide_follow", o.loop_wide_follow, "Look for a wide match's confirmation where it puts the next keyframes (else only independent matches confirm it).");
  k.add("loop_query_keyframes", o.loop_query_keyframes, "Keyframes (this one and those before it) whose points the near loop search places on an old submap (1: the keyframe's scan alone); the scan alone must then pass the score checks there.");
  k.add("loop_wide_query_keyframes", o.loop_wide_query_keyframes, "The same for the wide search (a row of look-alike rooms needs more of the corridor than one scan).");
  k.add("loop_wide_target_submaps", o.loop_wide_target_submaps, "The wide search matches against each candidate submap merged with this many old neighbours on each side (0: the submap alone), so that a wider query does not fit best where it overlaps a small submap most.");
  k.add("loop_query_min_score", o.loop_query_min_score, "Mean likelihood of a local submap's points below which the search prunes (with more than one query keyframe).");
  k.add("sequential_sigma_xy", o.sequential_sigma_xy, "m; sequential edge std-dev.");
  k.add("sequential_sigma_phi", o.sequential_sigma_phi, "rad; sequential edge std-dev.");
  k.add("odometry_sigma_xy", o.odometry_sigma_xy, "m; edge std-dev when scan matching failed.");
  k.add("odometry_sigma_phi", o.odometry_sigma_phi, "rad; edge std-dev when scan matching failed.");
  k.add("loop_sigma_xy", o.loop_sigma_xy, "m; loop-closure edge std-dev.");
  k.add("loop_sigma_phi", o.loop_sigma_phi, "rad; loop-closure edge std-dev.");
  k.add("outlier_xy", o.outlier_xy, "m; closures with a larger residual after optimising are dropped.");
  k.add("outlier_phi", o.outlier_phi, "rad; closures with a larger residual after optimising are dropped.");
  k.add("optimize_every", o.optimize_every, "Min keyframes between optimisations triggered by closures.");
  k.add("optimize_growth", o.optimize_growth, "... and at least this fraction of the keyframes so far.");
  k.add("optimizer_iterations", o.optimizer_iterations, "Levenberg-Marquardt iterations per optimisation while mapping.");
  k.add("final_optimizer_iterations", o.final_optimizer_iterations, "... and for the final optimisation.");
  k.add("rejection_rounds", o.rejection_rounds, "Re-solves that drop inconsistent closures per optimisation while mapping (the final one takes up to 20).");
  k.add("refine_non_keyframes", o.refine_non_keyframes, "Match non-keyframe scans too (else they follow their keyframe).");
}

}  // namespace slam::pose_graph
