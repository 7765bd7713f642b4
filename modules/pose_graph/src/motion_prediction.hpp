#pragma once
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <vector>

#include "slam/scan_matching/refiner.hpp"
#include "slam/pose_graph/refine.hpp"

namespace slam::pose_graph {

/// The motion between two scans, as the matching should expect it: from the
/// wheel odometry where it agrees with the initial estimate, else from the
/// estimate; and whether that prediction may pull the match.
class MotionPrediction {
 public:
  /// odometry and stamps hold one entry per scan, or are empty. The vectors must outlive this object.
  MotionPrediction(const std::vector<mrpt::poses::CPose2D>& estimate, const std::vector<mrpt::poses::CPose2D>& odometry,
                   const std::vector<double>& stamps, const RefineOptions& o);

  /// Predicted motion from scan a to scan b: the odometry's where it agrees
  /// with the initial estimate's (it is locally the more precise of the two;
  /// the estimate survives odometry glitches), else the estimate's.
  /// `from_odometry`: the odometry made it and both stamps are regular.
  mrpt::poses::CPose2D motion(std::size_t a, std::size_t b, bool* from_odometry = nullptr) const;

  /// The pull towards a predicted pose of a match of n points, where the
  /// odometry made it (the filter's own increments are no more precise than
  /// the scan match): local_translation_weight and local_rotation_weight
  /// act against the mean squared point residual, as Cartographer's do.
  scan_matching::PosePrior prior(const mrpt::poses::CPose2D& guess, bool from_odometry, std::size_t n) const;

 private:
  /// A stamp that bunches up with its neighbours' (logger buffering) says
  /// little about when the scan was taken, nor does the odometry read at it.
  bool regular_stamp(std::size_t i) const;

  const std::vector<mrpt::poses::CPose2D>& estimate_;
  const std::vector<mrpt::poses::CPose2D>& odometry_;
  const std::vector<double>& stamps_;
  const RefineOptions& o_;
  double median_gap_ = 0;  // between consecutive stamps
};

}  // namespace slam::pose_graph
