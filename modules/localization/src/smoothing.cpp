#include "slam/localization/smoothing.hpp"

#include <algorithm>
#include <cmath>

namespace slam::localization {

SpreadPose fuse(const SpreadPose& f, const SpreadPose& b, double gate_xy, double gate_theta, double min_std_xy,
                double min_std_theta) {
  const double dth = std::remainder(b.pose.phi() - f.pose.phi(), 2 * M_PI);
  if (std::hypot(b.pose.x() - f.pose.x(), b.pose.y() - f.pose.y()) > gate_xy || std::abs(dth) > gate_theta) return f;
  auto weight = [](double s, double floor) {
    const double v = std::max(s, floor);
    return 1.0 / (v * v);
  };
  const double wf = weight(f.xy_std, min_std_xy), wb = weight(b.xy_std, min_std_xy);
  const double af = weight(f.theta_std, min_std_theta), ab = weight(b.theta_std, min_std_theta);
  const double u = wb / (wf + wb), v = ab / (af + ab);
  SpreadPose out;
  out.pose = mrpt::poses::CPose2D(f.pose.x() + u * (b.pose.x() - f.pose.x()), f.pose.y() + u * (b.pose.y() - f.pose.y()),
                                  f.pose.phi() + v * dth);
  out.pose.normalizePhi();
  out.xy_std = 1.0 / std::sqrt(wf + wb);
  out.theta_std = 1.0 / std::sqrt(af + ab);
  return out;
}

}  // namespace slam::localization
