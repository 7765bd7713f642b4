#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <vector>

namespace slam::pose_graph {

/// Pose-graph refinement of a 2-D lidar trajectory (Cartographer-like):
/// keyframes, scan-to-local-map matching for sequential constraints, loop
/// closures against frozen submaps found by a branch-and-bound correlative
/// search, Levenberg-Marquardt graph optimisation (MRPT SPA) with rejection
/// of closures that the optimised graph does not support.
struct RefineOptions {
  // Keyframes
  double keyframe_distance = 0.20;       ///< m travelled (initial estimate) before a new keyframe
  double keyframe_angle = 0.17;          ///< rad turned before a new keyframe (~10 deg)
  // Scan points
  double min_range = 0.10;               ///< m; shorter beams are ignored
  double max_range = 30.0;               ///< m; longer beams (and "no return" codes) are ignored
  double match_voxel = 0.10;             ///< m; scan points used for matching are thinned to this voxel
  double match_range_margin = 2.0;       ///< m; matched points stop this much short of max_range (the map's reach)
  double surface_max_gap = 4.0;          ///< m; map points: consecutive beams this close are joined into a surface (0: points only)
  double surface_min_incidence = 0.05;   ///< rad; ... unless the join makes a smaller angle with the beam (a depth jump)
  double surface_max_offset = 0.02;      ///< m; ... and only where it continues a neighbouring join's line this closely
  // Likelihood grids
  double grid_resolution = 0.05;         ///< m per cell of the matching grids
  double grid_sigma = 0.05;              ///< m; std-dev of the Gaussian around each map point
  // Sequential (scan to local map) matching
  double local_map_m = 2.0;              ///< m; previous keyframes within this much travel form the local map ...
  int local_map_min_keyframes = 3;       ///< ... at least this many ...
  int local_map_keyframes = 30;          ///< ... at most this many
  double local_linear_window = 0.30;     ///< m; +- search around the odometry prediction
  double local_angular_window = 0.26;    ///< rad; +- search (~15 deg)
  double local_angular_step = 0.0175;    ///< rad (~1 deg; the sub-cell refinement does the rest)
  double local_prior_linear_sigma = 0.5; ///< m; soft pull towards the prediction (breaks ties in corridors)
  double local_prior_angular_sigma = 0.35;  ///< rad
  double local_prior_linear_sigma_odometry = 0.2;  ///< m; the same where the odometry predicts the motion
  double local_min_score = 0.30;         ///< below: fall back to the odometry increment (weak edge)
  double local_translation_weight = 0;   ///< per m; pull of the predicted pose on the sub-cell fit (0: none)
  double local_rotation_weight = 0;      ///< per rad; (mean squared point residual + (w |d|)^2)
  double odometry_agreement_xy = 0.10;   ///< m; odometry predicts the motion where it agrees with the estimate this well
  double odometry_agreement_phi = 0.10;  ///< rad
  double irregular_stamp_fraction = 0.3; ///< stamps closer than this times the median gap to a neighbour's do not pull
  double estimate_score_margin = 0.02;   ///< the estimate's prediction must match this much better than the odometry's
  // Submaps for loop closure (frozen, in the frame of their first keyframe)
  double submap_length = 4.0;            ///< m of travel per submap; submaps start every half of this
  int submap_keyframes = 60;             ///< at most this many keyframes per submap (turns on the spot)
  // Loop closure
  double loop_every_m = 0.6;             ///< m; search closures every this much travel ...
  int loop_every = 10;                   ///< ... or every this many keyframes
  int loop_max_candidates = 3;           ///< submap searches per loop_every_m travelled (the budget)
  double loop_min_gap_m = 12.0;          ///< m of travel between a submap's end and the query ...
  int loop_min_gap = 10;                 ///< ... and at least this many keyframes
  double loop_retry_m = 1.2;             ///< m; a submap searched is not searched again before this much travel
  // Search window: grows with the path length D between submap and keyframe along the graph.
  double loop_window_xy = 0.5;           ///< m; +- at D = 0 ...
  double loop_window_per_m = 0.025;      ///< ... plus this per metre of D ...
  double loop_max_window = 30.0;         ///< m; ... up to this
  double loop_angular_window = 0.1;      ///< rad; +- at D = 0 ...
  double loop_angular_window_per_m = 0.002;  ///< rad per m of D ...
  double loop_max_angular_window = 0.6;  ///< rad; ... up to this
  double loop_overlap_radius = 3.0;      ///< m; the keyframe must come this close to the submap's centre (+ window)
  double loop_angular_step = 0.0175;     ///< rad
  double loop_grid_resolution = 0.10;    ///< m; coarse grids the branch and bound searches
  double loop_grid_sigma = 0.10;         ///< m
  double loop_fine_sigma = 0.05;         ///< m; the sub-cell fit and the score use grid_resolution cells with this sigma
  int loop_branch_depth = 6;             ///< branch-and-bound levels (top step 2^depth coarse cells)
  int loop_cached_submaps = 24;          ///< submap grids kept in memory (rebuilt when needed again)
  double loop_min_coarse_score = 0.4;    ///< coarse matches below this are not refined
  int loop_match_candidates = 4;         ///< distinct coarse matches fitted per search
  double loop_match_separation = 1.0;    ///< m; ... at least this far apart
  double loop_ambiguity_margin = 0.05;   ///< a second place fitting within this of the best makes a match ambiguous
  double loop_min_score = 0.55;          ///< mean likelihood of the scan points to accept a closure (window <= 1 m) ...
  double loop_min_score_wide = 0.80;     ///< ... rising to this for windows of 5 m and more (more look-alikes inside)
  double loop_max_conflict = 0.005;      ///< share of beams newly contradicting free space that rejects a closure (1: no check) ...
  double loop_max_conflict_confirming = 0.03;  ///< ... and one found in a small window (confirming a pending one)
  double loop_min_eigen_ratio = 0.10;    ///< min/max eigenvalue of the translation information (rejects corridors)
  double loop_confirm_m = 4.0;           ///< m; a closure needs a consistent second one within this much travel
  double loop_confirm_xy = 0.25;         ///< m; agreement required between the two
  double loop_confirm_phi = 0.05;        ///< rad (~3 deg)
  // Graph
  double sequential_sigma_xy = 0.02;     ///< m; sequential edge std-dev
  double sequential_sigma_phi = 0.0087;  ///< rad
  double odometry_sigma_xy = 0.10;       ///< m; edge when scan matching failed
  double odometry_sigma_phi = 0.05;      ///< rad
  double loop_sigma_xy = 0.05;           ///< m; loop-closure edge std-dev
  double loop_sigma_phi = 0.0175;        ///< rad
  double outlier_xy = 0.30;              ///< m; closures with a larger residual after optimising are dropped
  double outlier_phi = 0.09;             ///< rad (~5 deg)
  int optimize_every = 20;               ///< min keyframes between optimisations triggered by new closures
  double optimize_growth = 0.05;         ///< ... and at least this fraction of the keyframes so far
  int optimizer_iterations = 10;         ///< Levenberg-Marquardt iterations per optimisation while mapping
  int final_optimizer_iterations = 30;   ///< ... and for the final one
  int rejection_rounds = 3;              ///< re-solves dropping inconsistent closures, while mapping (final: 20)
  // Non-keyframe scans
  bool refine_non_keyframes = true;      ///< match each non-keyframe scan against its keyframes' map (else follow the keyframe)
  int threads = 2;                       ///< worker threads (results do not depend on it)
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
  std::size_t loop_closures_conflicting = 0;  ///< matched, but contradicting the submap's free space
  std::size_t optimizations = 0;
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
/// result does not depend on `threads`. Throws std::invalid_argument when the
/// sizes differ.
std::vector<mrpt::poses::CPose2D> refine_trajectory(
    const std::vector<mrpt::poses::CPose2D>& poses,
    const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>& scans,
    const RefineOptions& options = {}, RefineStats* stats = nullptr,
    const std::vector<mrpt::poses::CPose2D>& odometry = {}, const std::vector<double>& stamps = {});

}  // namespace slam::pose_graph
