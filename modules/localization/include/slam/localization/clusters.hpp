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
  double best_quality = 0;  ///< the best particle's
};

/// The particles' modes: particles in (x, y, theta) bins of the given size
/// that touch (26-neighbourhood, heading wrapping around) form one cluster;
/// bins with under 0.1 % of the heaviest bin's weight belong to none (so the
/// cluster weights may sum to less than one). `weights` sum to one;
/// `quality` (optional, one per particle) is averaged per cluster. Heaviest
/// first; ties keep the order of first appearance. `labels` (optional)
/// receives each particle's cluster index, or kNoCluster.
constexpr std::size_t kNoCluster = static_cast<std::size_t>(-1);

std::vector<Cluster> find_clusters(const std::vector<mrpt::poses::CPose2D>& poses, const std::vector<double>& weights,
                                   const std::vector<double>* quality, double bin_xy, double bin_theta,
                                   std::vector<std::size_t>* labels = nullptr);

}  // namespace slam::localization
