#pragma once
#include <cstddef>
#include <cstdint>
#include <unordered_set>

#include "slam/localization/options.hpp"

namespace slam::localization {

/// Upper 1 - delta quantile of the standard normal distribution.
double normal_quantile(double p);

/// Fox's bound: the particles needed so that, with probability 1 - delta,
/// the KL distance between the sample-based and the true posterior stays
/// below epsilon, when the posterior covers k bins (Wilson-Hilferty
/// approximation of the chi-square quantile). 1 for k <= 1.
double kld_bound(std::size_t k, double epsilon, double delta);

/// Counts the distinct (x, y, theta) bins of the poses added to it.
class KldBins {
 public:
  explicit KldBins(const KldOptions& o) : inv_xy_(1.0 / o.bin_xy), inv_theta_(1.0 / o.bin_theta) {}
  /// Returns true when the pose falls into a new bin.
  bool add(double x, double y, double theta);
  std::size_t count() const { return bins_.size(); }

 private:
  double inv_xy_, inv_theta_;
  std::unordered_set<std::uint64_t> bins_;
};

}  // namespace slam::localization
