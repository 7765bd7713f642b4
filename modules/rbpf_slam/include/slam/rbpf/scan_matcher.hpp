#pragma once
#include <mrpt/poses/CPose2D.h>

#include <array>
#include <random>
#include <vector>

#include "slam/rbpf/grid_map.hpp"
#include "slam/rbpf/options.hpp"
#include "slam/rbpf/scan_geometry.hpp"

namespace slam::rbpf {

/// The local score surface around a predicted pose, summarised.
struct MatchResult {
  mrpt::poses::CPose2D best;  ///< grid offset with the highest posterior (likelihood x motion prior)
  double best_log_likelihood = 0;  ///< tempered log-likelihood of `best`
  /// Gaussian posterior: a quadratic fit of the log-likelihood surface around
  /// `best` (central differences) times the Gaussian motion prior.
  mrpt::poses::CPose2D mean;
  std::array<double, 9> cov{};  ///< its 3x3 covariance (x, y, theta), row-major
  double log_normalizer = 0;  ///< log of integral(likelihood x prior) (Laplace): the improved-proposal weight
  int evaluations = 0;        ///< refinement cost evaluations (each one pass over the points)
};

/// Correlates a scan's end points with a map over a grid of (dx, dy, dtheta)
/// offsets around a predicted pose. For each dtheta the end points are
/// transformed once; translations are whole-cell shifts, so every candidate
/// costs one table read per point. Blurring (3x3 binomial) is applied to the
/// score surface, which equals correlating with a blurred map.
class ScanMatcher {
 public:
  ScanMatcher(const MatchOptions& options, const MapOptions& map);

  /// sigma_xy / sigma_theta: the motion prior's standard deviations around
  /// `predicted`; temperature divides the log-likelihood.
  MatchResult match(const GridMap& map, const std::vector<Point2f>& points, const mrpt::poses::CPose2D& predicted,
                    double sigma_xy, double sigma_theta, double temperature) const;

  /// Draws a pose from the fitted Gaussian N(mean, cov).
  static mrpt::poses::CPose2D sample(const MatchResult& m, std::mt19937_64& rng);

  int window_cells() const { return radius_; }
  int theta_steps() const { return theta_steps_; }

 private:
  MatchOptions options_;
  double resolution_;
  double max_logodds_;  // the map's clamp: a cell at it scores beam_gain
  int radius_;       // translation window in cells (+-)
  int theta_steps_;  // rotation window in steps (+-)
};

}  // namespace slam::rbpf
