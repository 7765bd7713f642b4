#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>

#include <cstddef>
#include <vector>

#include "slam/scan_matching/point.hpp"

namespace slam::scan_matching {

/// The ranges whose end points a consumer uses (m).
struct RangeLimits {
  double min_range = 0.1;   ///< shorter returns are invalid
  double max_range = 30.0;  ///< longer returns only tell free space
};

enum class BeamKind {
  Hit,          ///< the beam ended on an obstacle within the limits
  NoReturn,     ///< flagged invalid, not finite, too short, or the scanner's own no-return reading
  BeyondRange,  ///< a return farther than max_range: free space up to there, no obstacle used
};

/// The one scan -> points rule. Beam i of n points at -aperture/2 +
/// i * aperture/(n-1) in the sensor frame (mirrored unless rightToLeft),
/// then the sensor's yaw and position on the robot apply. A beam is a hit
/// when the scanner flagged it valid, it is finite, min_range <= r <=
/// max_range and r < the scanner's maxRange (its no-return reading).
class ScanRays {
 public:
  explicit ScanRays(const mrpt::obs::CObservation2DRangeScan& scan);

  std::size_t size() const { return cos_.size(); }
  /// The sensor's position on the robot.
  Point2 origin() const { return origin_; }
  double range(std::size_t i) const { return scan_.getScanRange(i); }
  BeamKind kind(std::size_t i, const RangeLimits& limits) const;
  /// The point `r` metres along beam i, in the robot frame.
  Point2 at(std::size_t i, double r) const { return {origin_.x + r * cos_[i], origin_.y + r * sin_[i]}; }

 private:
  const mrpt::obs::CObservation2DRangeScan& scan_;
  Point2 origin_;
  std::vector<double> cos_, sin_;  // beam directions on the robot
};

/// The end points of every hit, in the robot frame, in beam order.
std::vector<Point2> scan_points(const mrpt::obs::CObservation2DRangeScan& scan, const RangeLimits& limits);

/// Keeps the first point of each voxel (in order), so the result is deterministic.
std::vector<Point2> voxel_filter(const std::vector<Point2>& points, double voxel);

}  // namespace slam::scan_matching
