#pragma once
#include <mrpt/poses/CPose2D.h>

#include <random>

namespace slam::odometry {

/// The discrete differential-drive model of the source report:
///   x += tau v sinc(w tau/2) cos(theta + w tau/2)
///   y += tau v sinc(w tau/2) sin(theta + w tau/2)
///   theta += tau w,    with sinc(x) = sin(x)/x, sinc(0) = 1.
mrpt::poses::CPose2D integrate(const mrpt::poses::CPose2D& pose, double v, double w, double tau);

/// Odometry noise for particles: the motion between two poses, expressed in
/// the robot frame, perturbed by zero-mean Gaussians whose standard deviations
/// grow with the distance and the rotation travelled (Thrun's odometry model
/// in its Gaussian-on-increment form, as MRPT's CActionRobotMovement2D uses).
struct MotionNoise {
  double xy_per_m = 0.02;       ///< m of position noise per m travelled
  double xy_per_rad = 0.005;    ///< m of position noise per rad turned
  double theta_per_rad = 0.03;  ///< rad of heading noise per rad turned
  double theta_per_m = 0.01;    ///< rad of heading noise per m travelled
  double xy_min = 0.0;          ///< m, floor on position noise per step
  double theta_min = 0.0;       ///< rad, floor on heading noise per step

  /// One random draw of the noisy increment.
  mrpt::poses::CPose2D sample(const mrpt::poses::CPose2D& increment, std::mt19937_64& rng) const;
};

}  // namespace slam::odometry
