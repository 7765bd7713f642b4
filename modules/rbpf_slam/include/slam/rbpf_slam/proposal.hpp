#pragma once
#include <mrpt/poses/CPose2D.h>

#include <array>
#include <random>
#include <vector>

#include "slam/rbpf_slam/grid_map.hpp"
#include "slam/rbpf_slam/options.hpp"
#include "slam/scan_matching/point.hpp"

namespace slam::rbpf_slam {

/// One particle's improved proposal: the score surface of its scan against
/// its map around the predicted pose, summarised.
struct Proposal {
  mrpt::poses::CPose2D best;  ///< grid offset with the highest posterior (likelihood x motion prior)
  double best_log_likelihood = 0;  ///< tempered log-likelihood of `best`
  /// Gaussian posterior (Laplace): the refined pose and the inverse of the
  /// refinement's Gauss-Newton Hessian, motion prior included.
  mrpt::poses::CPose2D mean;
  std::array<double, 9> cov{};  ///< 3x3 covariance (x, y, theta), row-major
  double log_normalizer = 0;  ///< log of integral(likelihood x prior) (Laplace): the improved-proposal weight
  int evaluations = 0;        ///< refinement cost evaluations (each one pass over the points)
  bool matched = true;        ///< match_sampled: the match succeeded (mean evidence >= min_score)
};

/// Correlates a scan's end points with a map over a grid of (dx, dy, dtheta)
/// offsets around a predicted pose, then refines the best one below a cell
/// with scan_matching::refine_pose on the map's evidence. For each dtheta
/// the end points are transformed once; translations are whole-cell shifts,
/// so every candidate costs one table read per point. Blurring (3x3
/// binomial) is applied to the score surface, which equals correlating with
/// a blurred map.
class ProposalMatcher {
 public:
  ProposalMatcher(const MatchOptions& options, const MapOptions& map);

  /// sigma_xy / sigma_theta: the motion prior's standard deviations around
  /// `predicted`; temperature divides the grid stage's log-likelihood. `hit_means`
  /// (MapOptions::hit_means): the refinement reads the cells' mean hit points.
  Proposal match(const GridMap& map, const std::vector<scan_matching::Point2>& points,
                 const mrpt::poses::CPose2D& predicted, double sigma_xy, double sigma_theta,
                 double temperature, const GridMap* hit_means = nullptr) const;

  /// Grisetti et al. 2007 (GMapping): matches on the scan alone from `predicted` (a prior as wide
  /// as the window only breaks ties), then evaluates likelihood x motion prior N(predicted,
  /// sigma) at the 3x3x3 poses sample_xy / sample_theta around the match: their weighted mean and
  /// covariance are the proposal, log of their sum the weight. matched = false when the match's
  /// mean evidence is below min_score (the caller falls back on the motion model).
  Proposal match_sampled(const GridMap& map, const std::vector<scan_matching::Point2>& points,
                         const mrpt::poses::CPose2D& predicted, double sigma_xy, double sigma_theta,
                         const GridMap* hit_means = nullptr) const;

  /// Log-likelihood of the scan at `pose`: -sum (1 - E)^2 / (2 beam_sigma^2), E the map's evidence.
  double log_likelihood(const GridMap& map, const std::vector<scan_matching::Point2>& points,
                        const mrpt::poses::CPose2D& pose, const GridMap* hit_means = nullptr) const;

  /// Draws a pose from the fitted Gaussian N(mean, cov).
  static mrpt::poses::CPose2D sample(const Proposal& p, std::mt19937_64& rng);

  int window_cells() const { return radius_; }
  int theta_steps() const { return theta_steps_; }

 private:
  MatchOptions options_;
  double resolution_;
  double max_logodds_;  // the map's clamp: a cell at it scores beam_gain
  int radius_;       // translation window in cells (+-)
  int theta_steps_;  // rotation window in steps (+-)
};

}  // namespace slam::rbpf_slam
