#pragma once
#include "slam/rbpf_slam/grid_map.hpp"
#include "slam/scan_matching/grid.hpp"

namespace slam::rbpf_slam {

/// The filter's map as the refiner reads it: occupancy evidence max(0, L) / L_max
/// of the log-odds cells (L_max the map's upper clamp), optionally 3x3
/// binomial-blurred so near misses still count, bilinear between cell centres.
class MapEvidence final : public scan_matching::Grid2D {
 public:
  MapEvidence(const GridMap& map, bool blur, double max_logodds);
  double resolution() const override { return map_.resolution(); }
  void evidence(const scan_matching::Point2* points, std::size_t n, double* value, double* dx,
                double* dy) const override;

 private:
  /// The blurred (or plain) evidence of the four cell centres around (x0, y0)
  /// .. (x0 + 1, y0 + 1), in sixteenths of a log-odds unit.
  void corners(int x0, int y0, int b[4]) const;

  const GridMap& map_;
  bool blur_;
  double scale_;  // sixteenths -> evidence
};

/// The evidence of an end point from the cells' mean hit points (MapOptions::hit_means), as
/// GMapping measures it: the best over the 3x3 cells around it of occupancy x
/// exp(-d^2 / 2 sigma^2), occupancy = max(0, L) / L_max and d the distance to the cell's mean
/// hit point. Sub-cell: a wall is where its end points fell, not at the centres of the cells
/// they fell in.
class HitMeanEvidence final : public scan_matching::Grid2D {
 public:
  HitMeanEvidence(const GridMap& map, const GridMap& means, double max_logodds, double sigma);
  double resolution() const override { return map_.resolution(); }
  void evidence(const scan_matching::Point2* points, std::size_t n, double* value, double* dx,
                double* dy) const override;

 private:
  const GridMap& map_;
  const GridMap& means_;
  double inv_max_;  // 1 / (L_max in int16 units)
  double inv_s2_;   // 1 / sigma^2
};

}  // namespace slam::rbpf_slam
