#pragma once
#include <cstddef>

#include "slam/scan_matching/point.hpp"

namespace slam::scan_matching {

/// What the refiner reads from a map, whatever holds it (the filter's
/// copy-on-write log-odds grid, the pose graph's likelihood grid): the
/// evidence in [0, 1] that an obstacle lies at a point, interpolated
/// bilinearly between cell centres.
class Grid2D {
 public:
  virtual ~Grid2D() = default;
  virtual double resolution() const = 0;
  /// Evidence at n world points, and its gradient per metre (one call per
  /// pass over a scan, so the virtual call costs nothing).
  virtual void evidence(const Point2* points, std::size_t n, double* value, double* dx, double* dy) const = 0;
};

/// Bilinear interpolation of the corner values v00 (at 0, 0), v10 (1, 0),
/// v01 (0, 1), v11 (1, 1) at fractions (fu, fv), with its gradient per cell.
struct Bilinear {
  double value, du, dv;
};
inline Bilinear bilinear(double v00, double v10, double v01, double v11, double fu, double fv) {
  return {(1 - fv) * ((1 - fu) * v00 + fu * v10) + fv * ((1 - fu) * v01 + fu * v11),
          (1 - fv) * (v10 - v00) + fv * (v11 - v01), (1 - fu) * (v01 - v00) + fu * (v11 - v10)};
}

}  // namespace slam::scan_matching
