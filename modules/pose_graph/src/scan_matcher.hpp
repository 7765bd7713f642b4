#pragma once
#include <mrpt/poses/CPose2D.h>

#include <vector>

#include "likelihood_grid.hpp"

namespace slam::pose_graph {

struct SearchOptions {
  double linear_window = 0.3;   ///< m; +- around the guess, in x and y
  double angular_window = 0.2;  ///< rad; +- around the guess
  double angular_step = 0.01;   ///< rad
  double prior_linear_sigma = 0;   ///< m; > 0: score *= Gaussian of the distance to the guess
  double prior_angular_sigma = 0;  ///< rad
};

struct MatchResult {
  mrpt::poses::CPose2D pose;  ///< robot pose in the grid's frame
  double score = 0;           ///< mean likelihood of the points at `pose` (0..1)
  double eigen_ratio = 0;     ///< min/max eigenvalue of the translation information; ~0 = degenerate (corridor)
};

/// Correlative search over the window (Olson 2009; Hess et al. 2016): the
/// pose maximising the mean grid value of `points` (robot frame) times the
/// prior. Depth-first branch and bound over `pyramid` (build_pyramid; one
/// level = exhaustive) finds the same optimum as the exhaustive search. Ties
/// go to the first pose in a fixed order, so the result is deterministic.
MatchResult correlative_search(const std::vector<LikelihoodGrid>& pyramid, const std::vector<Point2>& points,
                               const mrpt::poses::CPose2D& guess, const SearchOptions& options);

/// The `n` best poses of the same search whose translations lie at least
/// `min_separation` m apart (local maxima: a look-alike place and the true
/// one), best first. n = 1 is correlative_search.
std::vector<MatchResult> correlative_search_top(const std::vector<LikelihoodGrid>& pyramid,
                                                const std::vector<Point2>& points, const mrpt::poses::CPose2D& guess,
                                                const SearchOptions& options, int n, double min_separation);

/// Soft pull towards a predicted pose (Cartographer's translation and
/// rotation weights): adds (translation_weight |t - t_p|)^2 and
/// (rotation_weight (phi - phi_p))^2 to the mean squared point residual, so
/// where the scan says nothing (along a corridor) the prediction decides.
struct MatchPrior {
  mrpt::poses::CPose2D pose;
  double translation_weight = 0;  ///< per m
  double rotation_weight = 0;     ///< per rad
};

/// Sub-cell refinement by Levenberg-Marquardt on mean (1 - M(T p))^2 (plus
/// the prior, when given) with the bilinear grid; also fills score,
/// eigen_ratio (of the scan term alone) at the result.
MatchResult refine_match(const LikelihoodGrid& grid, const std::vector<Point2>& points,
                         const mrpt::poses::CPose2D& start, const MatchPrior* prior = nullptr, int iterations = 10);

}  // namespace slam::pose_graph
