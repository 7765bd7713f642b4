#pragma once
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <vector>

#include "slam/localization/options.hpp"

namespace slam::localization {

/// One mode of the particle cloud.
struct Cluster {
  double weight = 0;  ///< share of the total weight
  std::size_t particles = 0;
  mrpt::poses::CPose2D mean;  ///< weighted mean (circular in heading)
  double xy_std = 0;     ///< m; sqrt of the mean of the x and y variances
  double theta_std = 0;  ///< rad; circular standard deviation
  double quality = 0;    ///< weighted mean of the particles' scan quality
};

/// The particles' modes: particles in (x, y, theta) bins of the given size
/// that touch (26-neighbourhood, heading wrapping around) form one cluster.
/// `weights` sum to one; `quality` (optional, one per particle) is averaged
/// per cluster. Heaviest first; ties keep the order of first appearance.
std::vector<Cluster> find_clusters(const std::vector<mrpt::poses::CPose2D>& poses, const std::vector<double>& weights,
                                   const std::vector<double>* quality, double bin_xy, double bin_theta);

}  // namespace slam::localization
