#pragma once
#include <mrpt/poses/CPose2D.h>

#include <array>
#include <limits>
#include <vector>

#include "slam/scan_matching/grid.hpp"
#include "slam/scan_matching/point.hpp"

namespace slam::scan_matching {

/// A quadratic pull towards a pose: cost 1/2 d^T diag(information) d, with
/// d = pose - prior pose (heading wrapped). Zero information: no pull.
struct PosePrior {
  mrpt::poses::CPose2D pose;
  double information_xy = 0;   ///< 1 / m^2, per axis
  double information_phi = 0;  ///< 1 / rad^2
};

struct RefineSettings {
  int iterations = 10;          ///< Gauss-Newton steps at most (0: evaluate at the start only)
  double residual_sigma = 1.0;  ///< std-dev of (1 - evidence) per point
  double tolerance_xy = 1e-4;   ///< m; converged once a step would move less than this...
  double tolerance_phi = 1e-4;  ///< rad; ... and turn less than this
  /// A box (x, y, phi) the pose stays in, e.g. the window a search covered.
  std::array<double, 3> lower{-kInf, -kInf, -kInf}, upper{kInf, kInf, kInf};
  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

struct Refinement {
  mrpt::poses::CPose2D pose;
  double cost = 0;                  ///< at pose: sum (1 - E)^2 / (2 sigma^2) + the prior's term
  double sum_squared_residual = 0;  ///< sum (1 - E)^2
  std::array<double, 9> information{};  ///< Gauss-Newton Hessian of the cost at pose (row-major, x y phi)
  double score = 0;        ///< mean evidence of the points at pose (0..1)
  double eigen_ratio = 0;  ///< min / max eigenvalue of the scan term's translation information; ~0 = degenerate
  int evaluations = 0;     ///< passes over the points
};

/// Sub-cell pose refinement: damped Gauss-Newton (Eigen's LLT) on
/// sum_k (1 - E(T p_k))^2 / (2 sigma^2) plus the prior, E the grid's
/// bilinear evidence and p_k the points (robot frame), from `start`. A step
/// that does not lower the cost is halved (up to four times); the run ends
/// after `iterations` steps, at convergence, or when no halving helps. The
/// result's information is the inverse covariance of the Laplace approximation.
Refinement refine_pose(const Grid2D& grid, const std::vector<Point2>& points, const mrpt::poses::CPose2D& start,
                       const PosePrior& prior, const RefineSettings& settings);

}  // namespace slam::scan_matching
