#pragma once
#include <mrpt/poses/CPose2D.h>

namespace slam::localization {

/// One filter's estimate at a stamp: its pose and the spread of its main
/// cluster (Estimate::xy_std, theta_std).
struct SpreadPose {
  mrpt::poses::CPose2D pose;
  double xy_std = 0, theta_std = 0;
};

/// Two-filter smoothing (Fraser and Potter 1969; Kitagawa 1996 for particle
/// filters): a filter run forwards and one run backwards over the same log
/// see the same stamp from its past and from its future, and their errors
/// there are nearly independent (along a corridor each drifts on the
/// odometry from the last feature on its own side). Their inverse-variance
/// weighted mean (spreads floored at min_std_xy / min_std_theta, heading
/// averaged on the circle). Two estimates further apart than gate_xy or
/// gate_theta are not one place: one filter is wrong there, and the forward
/// one is returned, as it is.
SpreadPose fuse(const SpreadPose& forward, const SpreadPose& backward, double gate_xy, double gate_theta,
                double min_std_xy = 0.01, double min_std_theta = 0.005);

}  // namespace slam::localization
