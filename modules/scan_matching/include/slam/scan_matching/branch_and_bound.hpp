#pragma once
#include <mrpt/poses/CPose2D.h>

#include <vector>

#include "slam/scan_matching/likelihood_grid.hpp"
#include "slam/scan_matching/point.hpp"

namespace slam::scan_matching {

/// The window searched around a guess, and an optional Gaussian weight on
/// the distance from it.
struct SearchWindow {
  double linear = 0.3;         ///< m; +- around the guess, in x and y
  double angular = 0.2;        ///< rad; +- around the guess
  double angular_step = 0.01;  ///< rad
  double prior_linear_sigma = 0;   ///< m; > 0: score *= Gaussian of the distance to the guess
  double prior_angular_sigma = 0;  ///< rad
  /// > 0: only poses scoring above this count; branch and bound prunes
  /// below it from the start (a wide window costs what its few good places
  /// cost). None: the result keeps the guess with score 0.
  double min_score = 0;
  /// > 0: poses within this distance of `exclude` and within exclude_angle
  /// of its heading are no candidates (the best match elsewhere: a second,
  /// distinct place that fits as well means the first is ambiguous).
  double exclude_radius = 0;  ///< m
  double exclude_angle = 0;   ///< rad
  mrpt::poses::CPose2D exclude;
};

struct SearchResult {
  mrpt::poses::CPose2D pose;  ///< robot pose in the grid's frame
  double score = 0;           ///< mean likelihood of the points at `pose` (0..1), times the weight
};

/// Correlative search over the window (Olson 2009; Hess et al. 2016): the
/// pose maximising the mean grid value of `points` (robot frame) times the
/// weight, in whole cells and angular steps. Depth-first branch and bound
/// over `pyramid` (build_pyramid; one level = exhaustive) finds the same
/// optimum as the exhaustive search. Ties go to the first pose in a fixed
/// order, so the result is deterministic.
SearchResult correlative_search(const std::vector<LikelihoodGrid>& pyramid, const std::vector<Point2>& points,
                                const mrpt::poses::CPose2D& guess, const SearchWindow& window);

}  // namespace slam::scan_matching
