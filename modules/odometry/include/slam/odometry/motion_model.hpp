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
  double xy_per_m = 0.02, xy_per_rad = 0.005;
  double theta_per_rad = 0.03, theta_per_m = 0.01;
  double xy_min = 0.0, theta_min = 0.0;

  /// One random draw of the noisy increment.
  mrpt::poses::CPose2D sample(const mrpt::poses::CPose2D& increment, std::mt19937_64& rng) const;
};

/// MotionNoise's ini keys ([motion_noise]), each with its one line of doc.
template <class Keys>
void declare_options(Keys& k, MotionNoise& o) {
  k.add("xy_per_m", o.xy_per_m, "Position noise (m) per metre travelled.");
  k.add("xy_per_rad", o.xy_per_rad, "Position noise (m) per radian turned.");
  k.add("theta_per_rad", o.theta_per_rad, "Heading noise (rad) per radian turned.");
  k.add("theta_per_m", o.theta_per_m, "Heading noise (rad) per metre travelled.");
  k.add("xy_min", o.xy_min, "Floor on position noise per update (m).");
  k.add("theta_min", o.theta_min, "Floor on heading noise per update (rad).");
}

}  // namespace slam::odometry
