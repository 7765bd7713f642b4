#pragma once
#include "slam/rbpf/grid_map.hpp"
#include "slam/scan_matching/grid.hpp"

namespace slam::rbpf {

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

}  // namespace slam::rbpf
