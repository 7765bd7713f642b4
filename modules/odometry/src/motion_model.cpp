#include "slam/odometry/motion_model.hpp"

#include <cmath>

namespace slam::odometry {

mrpt::poses::CPose2D integrate(const mrpt::poses::CPose2D& pose, double v, double w, double tau) {
  const double half = w * tau / 2;
  const double sinc = std::abs(half) < 1e-9 ? 1.0 : std::sin(half) / half;
  const double heading = pose.phi() + half;
  return {pose.x() + tau * v * sinc * std::cos(heading), pose.y() + tau * v * sinc * std::sin(heading),
          pose.phi() + tau * w};
}

mrpt::poses::CPose2D MotionNoise::sample(const mrpt::poses::CPose2D& d, std::mt19937_64& rng) const {
  const double dist = std::hypot(d.x(), d.y());
  const double rot = std::abs(d.phi());
  const double s_xy = std::max(xy_min, xy_per_m * dist + xy_per_rad * rot);
  const double s_th = std::max(theta_min, theta_per_rad * rot + theta_per_m * dist);
  std::normal_distribution<double> n(0.0, 1.0);
  const double ex = n(rng) * s_xy, ey = n(rng) * s_xy, et = n(rng) * s_th;
  return {d.x() + ex, d.y() + ey, d.phi() + et};
}

}  // namespace slam::odometry
