#pragma once
// Trajectory accuracy metrics for 2-D SLAM:
//  - the relation metric of Kuemmerle et al. 2009 ("On measuring the accuracy
//    of SLAM algorithms"),
//  - absolute trajectory error (ATE) after a closed-form SE(2) alignment,
//  - relative pose error (RPE) at a fixed travelled distance or time delta.
// All poses are planar (x, y, yaw); TUM trajectories are projected onto the
// plane (z, roll, pitch ignored).
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <string>
#include <vector>

#include "slam/eval/relations.hpp"

namespace slam::eval {

/// Summary statistics of a set of non-negative errors. With n == 0 every
/// figure is NaN (and is written as null to JSON).
struct Stats {
  std::size_t n = 0;
  double mean = 0, std = 0;  ///< std is the population standard deviation (divides by n)
  double rmse = 0, median = 0, min = 0, max = 0;
};
Stats compute_stats(std::vector<double> values);

/// Index of the trajectory pose whose stamp is nearest to `t` if within
/// `tolerance` seconds (ties: the earlier stamp), else -1. `sorted` must be
/// sorted by stamp (see sort_by_stamp).
long find_nearest(const Trajectory2D& sorted, double t, double tolerance);
/// Stable sort by stamp (input files may be in log order, not stamp order).
Trajectory2D sort_by_stamp(Trajectory2D traj);

/// Error of one relation: eps = delta_ref^-1 (+) delta_est.
struct RelationError {
  std::size_t index = 0;  ///< into the relations vector
  double trans = 0;       ///< |translation(eps)|, m
  double rot_deg = 0;     ///< |rotation(eps)| wrapped to [-180, 180], degrees
};

struct RelationResult {
  std::size_t total = 0;      ///< relations in the file
  std::size_t evaluated = 0;  ///< both stamps matched a trajectory pose
  std::size_t unmatched = 0;  ///< at least one stamp had no pose within tolerance
  Stats trans;                ///< |translation error|, m
  Stats rot_deg;              ///< |rotation error|, deg
  Stats trans_sq;             ///< squared translation error, m^2
  Stats rot_sq_deg;           ///< squared rotation error, deg^2
  std::vector<RelationError> errors;      ///< one per evaluated relation, file order
  std::vector<std::size_t> unmatched_index;  ///< indices of unmatched relations
  /// Up to kWorstRelations evaluated relations, largest translation error first.
  std::vector<RelationError> worst;
  static constexpr std::size_t kWorstRelations = 5;
};

/// Kuemmerle et al.'s relation metric. For each relation (t1, t2, d_ref):
/// d = x(t1)^-1 (+) x(t2) with x the estimate at the matched stamps,
/// eps = d_ref^-1 (+) d. `tolerance` (s) bounds the stamp matching.
RelationResult evaluate_relations(const Trajectory2D& estimate, const std::vector<Relation>& relations,
                                  double tolerance = 1e-3);

/// Associated (estimate, ground truth) pose pairs, in estimate stamp order.
struct Association {
  Trajectory2D estimate, ground_truth;
  std::size_t unassociated = 0;  ///< estimate poses with no ground truth within tolerance
};
/// Each estimate pose is paired with the ground-truth pose nearest in time,
/// if within `tolerance` seconds.
Association associate(const Trajectory2D& estimate, const Trajectory2D& ground_truth, double tolerance);

/// Closed-form least-squares rigid SE(2) transform T (no scale) minimising
/// sum |T (+) p_i - q_i|^2 over the positions of the poses (2-D Umeyama/Horn).
/// With fewer than 2 pairs or all points coincident the rotation is identity.
mrpt::poses::CPose2D align_se2(const Trajectory2D& from, const Trajectory2D& to);

struct AteResult {
  std::size_t estimate_poses = 0;
  std::size_t associated = 0;
  std::size_t unassociated = 0;
  mrpt::poses::CPose2D alignment;  ///< applied to the estimate: gt ~ alignment (+) est
  Stats aligned;                   ///< translational error after alignment, m
  Stats unaligned;                 ///< translational error as given, m
  Stats aligned_rot_deg;           ///< heading error after alignment, deg
  Stats unaligned_rot_deg;         ///< heading error as given, deg
};
AteResult evaluate_ate(const Trajectory2D& estimate, const Trajectory2D& ground_truth, double tolerance = 1e-3);

struct RpeOptions {
  /// Pairs (i, j) with j the first associated pose after i whose travelled
  /// ground-truth distance from i is >= delta_m ...
  double delta_m = 1.0;
  /// ... or, when delta_s > 0, whose stamp is >= t_i + delta_s.
  double delta_s = 0.0;
};
struct RpeResult {
  std::size_t pairs = 0;
  double delta = 0;
  std::string unit;  ///< "m" or "s"
  Stats trans;       ///< |translation((gt_i^-1 gt_j)^-1 (est_i^-1 est_j))|, m
  Stats rot_deg;     ///< |rotation(...)|, deg
};
RpeResult evaluate_rpe(const Trajectory2D& estimate, const Trajectory2D& ground_truth, double tolerance = 1e-3,
                       const RpeOptions& options = {});

}  // namespace slam::eval
