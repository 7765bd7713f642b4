#include "motion_prediction.hpp"

#include <algorithm>
#include <cmath>

namespace slam::pose_graph {

using mrpt::poses::CPose2D;

MotionPrediction::MotionPrediction(const std::vector<CPose2D>& estimate, const std::vector<CPose2D>& odometry,
                                   const std::vector<double>& stamps, const RefineOptions& o)
    : estimate_(estimate), odometry_(odometry), stamps_(stamps), o_(o) {
  if (stamps.size() >= 2) {
    std::vector<double> gaps;
    for (std::size_t i = 1; i < stamps.size(); ++i) gaps.push_back(stamps[i] - stamps[i - 1]);
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
    median_gap_ = gaps[gaps.size() / 2];
  }
}

CPose2D MotionPrediction::motion(std::size_t a, std::size_t b, bool* from_odometry) const {
  const CPose2D est = estimate_[b] - estimate_[a];
  if (from_odometry) *from_odometry = false;
  if (odometry_.empty()) return est;
  const CPose2D odo = odometry_[b] - odometry_[a];
  const CPose2D d = (-est) + odo;
  if (d.norm() > o_.odometry_agreement_xy || std::abs(d.phi()) > o_.odometry_agreement_phi) return est;
  if (from_odometry) *from_odometry = regular_stamp(a) && regular_stamp(b);
  return odo;
}

bool MotionPrediction::regular_stamp(std::size_t i) const {
  if (stamps_.empty()) return true;
  const double min_gap = o_.irregular_stamp_fraction * median_gap_;
  const auto& t = stamps_;
  return (i == 0 || t[i] - t[i - 1] >= min_gap) && (i + 1 == t.size() || t[i + 1] - t[i] >= min_gap);
}

scan_matching::PosePrior MotionPrediction::prior(const CPose2D& guess, bool from_odometry, std::size_t n) const {
  scan_matching::PosePrior p;
  p.pose = guess;
  if (!from_odometry) return p;
  // (w d)^2 against the mean of n squared residuals is n w^2 d^2 against their sum.
  const double wt = o_.local_translation_weight, wr = o_.local_rotation_weight, k = static_cast<double>(n);
  p.information_xy = k * wt * wt, p.information_phi = k * wr * wr;
  return p;
}

}  // namespace slam::pose_graph
