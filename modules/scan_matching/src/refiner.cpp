#include "slam/scan_matching/refiner.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace slam::scan_matching {
namespace {

// Damping relative to the Hessian's diagonal: keeps the system positive
// definite where the scan says nothing (a corridor's axis without a prior)
// and leaves a well-posed step as it is. Steps are halved at most kHalvings times.
constexpr double kDamping = 1e-3;
constexpr int kHalvings = 4;

/// The cost, its Gauss-Newton Hessian and gradient at one pose.
struct Evaluation {
  double cost = 0, sum_r2 = 0, score = 0;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // scan term only
  Eigen::Vector3d g = Eigen::Vector3d::Zero();  // scan term only
};

class Problem {
 public:
  Problem(const Grid2D& grid, const std::vector<Point2>& points, const PosePrior& prior, const RefineSettings& s)
      : grid_(grid), points_(points), inv_s2_(1.0 / (s.residual_sigma * s.residual_sigma)),
        prior_(prior.pose.x(), prior.pose.y(), prior.pose.phi()),
        info_(prior.information_xy, prior.information_xy, prior.information_phi) {}

  Eigen::Vector3d deviation(const Eigen::Vector3d& x) const {
    return {x[0] - prior_[0], x[1] - prior_[1], std::remainder(x[2] - prior_[2], 2 * M_PI)};
  }
  const Eigen::Vector3d& prior_information() const { return info_; }

  Evaluation evaluate(const Eigen::Vector3d& x) {
    ++evaluations;
    const std::size_t n = points_.size();
    rotated_.resize(n), world_.resize(n), value_.resize(n), dx_.resize(n), dy_.resize(n);
    const double c = std::cos(x[2]), s = std::sin(x[2]);
    for (std::size_t k = 0; k < n; ++k) {
      const Point2& p = points_[k];
      rotated_[k] = {c * p.x - s * p.y, s * p.x + c * p.y};
      world_[k] = {x[0] + rotated_[k].x, x[1] + rotated_[k].y};
    }
    grid_.evidence(world_.data(), n, value_.data(), dx_.data(), dy_.data());
    Evaluation e;
    double sum = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double r = 1.0 - value_[k];
      // d(residual)/d(x, y, phi); the rotated point's derivative by phi is (-ry, rx).
      const Eigen::Vector3d J(-dx_[k], -dy_[k], -(dy_[k] * rotated_[k].x - dx_[k] * rotated_[k].y));
      e.H.noalias() += J * J.transpose();
      e.g += J * r;
      e.sum_r2 += r * r;
      sum += value_[k];
    }
    e.H *= inv_s2_, e.g *= inv_s2_;
    e.score = n ? sum / static_cast<double>(n) : 0.0;
    const Eigen::Vector3d d = deviation(x);
    e.cost = 0.5 * e.sum_r2 * inv_s2_ + 0.5 * d.dot(info_.asDiagonal() * d);
    return e;
  }

  int evaluations = 0;

 private:
  const Grid2D& grid_;
  const std::vector<Point2>& points_;
  double inv_s2_;
  Eigen::Vector3d prior_, info_;
  std::vector<Point2> rotated_, world_;
  std::vector<double> value_, dx_, dy_;
};

Refinement summarise(const Eigen::Vector3d& x, const Evaluation& e, const Eigen::Vector3d& prior_info,
                     int evaluations) {
  Refinement out;
  out.pose = mrpt::poses::CPose2D(x[0], x[1], x[2]);
  out.cost = e.cost;
  out.sum_squared_residual = e.sum_r2;
  out.score = e.score;
  const Eigen::Matrix3d H = e.H + Eigen::Matrix3d(prior_info.asDiagonal());
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.information[i * 3 + j] = H(i, j);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(e.H.topLeftCorner<2, 2>());
  const double emax = es.eigenvalues()[1];
  out.eigen_ratio = emax > 0 ? std::max(0.0, es.eigenvalues()[0]) / emax : 0.0;
  out.evaluations = evaluations;
  return out;
}

}  // namespace

Refinement refine_pose(const Grid2D& grid, const std::vector<Point2>& points, const mrpt::poses::CPose2D& start,
                       const PosePrior& prior, const RefineSettings& s) {
  Problem problem(grid, points, prior, s);
  const Eigen::Vector3d lo(s.lower[0], s.lower[1], s.lower[2]), hi(s.upper[0], s.upper[1], s.upper[2]);
  const Eigen::Vector3d& info = problem.prior_information();
  Eigen::Vector3d x(start.x(), start.y(), start.phi());
  Evaluation at = problem.evaluate(x);
  // Gauss-Newton overshoots the peaked evidence profile of a wall (J^T J
  // misses its curvature), so a step that does not lower the cost is halved,
  // and the scale that last lowered it is where the next iteration starts
  // (doubled after a first-try success).
  double scale = 1.0;
  for (int it = 0; it < s.iterations && !points.empty(); ++it) {
    Eigen::Matrix3d A = at.H + Eigen::Matrix3d(info.asDiagonal());
    const Eigen::Vector3d b = at.g + info.asDiagonal() * problem.deviation(x);
    A.diagonal() += kDamping * (A.diagonal().array() + 1e-9).matrix();
    const Eigen::LLT<Eigen::Matrix3d> llt(A);
    if (llt.info() != Eigen::Success) break;
    const Eigen::Vector3d step = -llt.solve(b);
    if (!step.allFinite()) break;
    // Converged: checked before evaluating, so it costs no pass over the points.
    if (step.head<2>().norm() < s.tolerance_xy && std::abs(step[2]) < s.tolerance_phi) break;
    bool accepted = false;
    for (int halving = 0; halving < kHalvings && !accepted; ++halving) {
      const Eigen::Vector3d xn = (x + step * scale).cwiseMax(lo).cwiseMin(hi);
      const Evaluation next = problem.evaluate(xn);
      if (next.cost < at.cost) {
        x = xn, at = next, accepted = true;
        if (halving == 0) scale = std::min(1.0, 2 * scale);
      } else {
        scale *= 0.5;
      }
    }
    if (!accepted) break;
  }
  return summarise(x, at, info, problem.evaluations);
}

}  // namespace slam::scan_matching
