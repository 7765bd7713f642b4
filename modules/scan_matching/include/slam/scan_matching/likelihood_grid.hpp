#pragma once
#include <array>
#include <cstddef>
#include <vector>

#include "slam/scan_matching/grid.hpp"

namespace slam::scan_matching {

/// Scan-match target built from map points: each cell holds
/// exp(-d^2 / 2 sigma^2), d the distance from the cell centre to the nearest
/// map point (cut off at 3 sigma). Cell (i, j) is centred at (i * resolution,
/// j * resolution) of the grid's frame, so grids of one frame share their
/// cell lattice.
class LikelihoodGrid : public Grid2D {
 public:
  LikelihoodGrid() = default;
  /// Covers the points' bounding box plus the kernel radius, clipped to
  /// `clip` {xmin, ymin, xmax, ymax} when given (points outside are dropped).
  LikelihoodGrid(const std::vector<Point2>& points, double resolution, double sigma,
                 const std::array<double, 4>* clip = nullptr);

  double resolution() const override { return res_; }
  void evidence(const Point2* points, std::size_t n, double* value, double* dx, double* dy) const override;
  bool empty() const { return cells_.empty(); }
  /// Value of the cell with global index (i, j); 0 outside the grid.
  float at(int i, int j) const {
    const int u = i - i0_, v = j - j0_;
    if (u < 0 || v < 0 || u >= w_ || v >= h_) return 0.f;
    return cells_[static_cast<std::size_t>(v) * w_ + u];
  }
  /// Branch-and-bound helper: cell (i, j) of the result is the maximum of
  /// this grid over cells {i, i + s} x {j, j + s}. Applied to a grid that is
  /// itself a max over [i, i + s)^2 this gives the max over [i, i + 2s)^2.
  LikelihoodGrid shifted_max(int s) const;

 private:
  double res_ = 0.05;
  int i0_ = 0, j0_ = 0, w_ = 0, h_ = 0;
  std::vector<float> cells_;
};

/// levels[h] cell (i, j) = max of `fine` over [i, i + 2^h) x [j, j + 2^h);
/// levels[0] is `fine`. Upper bounds for branch and bound.
std::vector<LikelihoodGrid> build_pyramid(const LikelihoodGrid& fine, int depth);

}  // namespace slam::scan_matching
