#pragma once
#include <mrpt/poses/CPose2D.h>

#include <random>
#include <vector>

namespace slam::localization {

/// How well one scan fits the map at one pose.
struct Score {
  double log_likelihood = 0;  ///< tempered log p(scan | pose): the particle's weight factor
  /// Share of the scan the map explains there, 0..1 (geometric-mean per-point
  /// likelihood relative to a perfect fit): comparable across scans, so its
  /// running averages tell a collapse of the likelihood (augmented MCL).
  double quality = 0;
};

/// One scan as the filter sees it: a score for any pose in the map.
class ScanModel {
 public:
  virtual ~ScanModel() = default;
  /// out[i] = the score at poses[i] (out is resized).
  virtual void score(const std::vector<mrpt::poses::CPose2D>& poses, std::vector<Score>& out) const = 0;
  /// The pose near `guess` that fits the scan best (the estimate once the
  /// cloud has converged: the particles resolve no finer than their spread).
  virtual mrpt::poses::CPose2D refine(const mrpt::poses::CPose2D& guess) const { return guess; }
};

/// What the filter needs of the map besides the scores: where a robot can be.
class FreeSpace {
 public:
  virtual ~FreeSpace() = default;
  /// A pose uniform over the free space, with a uniform heading.
  virtual mrpt::poses::CPose2D sample(std::mt19937_64& rng) const = 0;
};

}  // namespace slam::localization
