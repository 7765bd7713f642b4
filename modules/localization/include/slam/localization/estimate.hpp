#pragma once
#include <mrpt/poses/CPose2D.h>

#include <cstddef>

namespace slam::localization {

/// The filter's answer at one stamp.
struct Estimate {
  mrpt::poses::CPose2D pose;  ///< the main cluster's mean (refined on the map once converged)
  double xy_std = 0, theta_std = 0;  ///< the main cluster's spread
  double weight = 0;        ///< the main cluster's share of the weight
  double quality = 0;       ///< how well the scan fits the map at the main cluster (0..1), weighted mean
  double best_quality = 0;  ///< ... at its best particle
  std::size_t clusters = 0;
  mrpt::poses::CPose2D second;  ///< the next heaviest place (cluster or rival), if any
  double second_weight = 0;     ///< its share of the weight
  double second_quality = 0;    ///< how well the scan fits the map there (0..1)
  std::size_t rivals = 0;       ///< places followed on their own besides the main cloud
  bool converged = false;
  /// The next heaviest place holds at least ConvergenceOptions::ambiguous_weight.
  bool ambiguous = false;
};

/// One filter update, for the summary.
struct UpdateRecord {
  double t = 0;
  double distance = 0;         ///< odometry travel since the first stamp, m
  std::size_t particles = 0;   ///< particles weighted at this update
  std::size_t resampled_to = 0;  ///< particles after it (= particles when not resampled)
  std::size_t injected = 0;    ///< random particles among those (augmented MCL)
  double ess = 0;
  double temperature = 1;      ///< likelihood tempering (1 = none)
  double quality = 0;          ///< the prior-weighted mean quality of all particles
  bool coasting = false;       ///< converged, but the scan fit the map nowhere near: motion only
  double w_slow = 0, w_fast = 0;
  Estimate estimate;
};

/// A change of the converged state; `update` indexes history(), and t /
/// distance are those of the first update of the streak that decided it.
struct ConvergenceEvent {
  bool converged = false;  ///< true: converged; false: lost
  std::size_t update = 0;
  double t = 0, distance = 0;
};

}  // namespace slam::localization
