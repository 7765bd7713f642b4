#include "slam/rbpf/scan_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace slam::rbpf {

ScanMatcher::ScanMatcher(const MatchOptions& options, const MapOptions& map)
    : options_(options),
      resolution_(map.resolution),
      max_logodds_(std::max(1e-3, map.max_logodds)),
      radius_(std::max(0, static_cast<int>(std::ceil(options.search_xy / map.resolution - 1e-9)))),
      theta_steps_(options.theta_step > 0
                       ? std::max(0, static_cast<int>(std::round(options.search_theta / options.theta_step)))
                       : 0) {}

namespace {

// Adds the occupancy evidence max(0, L) of cells [cx - w, cx + w] x [cy - w, cy + w]
// into acc (row-major, side 2w+1), reading each row straight from its tile(s).
void accumulate_window(const GridMap& map, int cx, int cy, int w, int* acc) {
  constexpr int T = GridMap::kTileSize, B = GridMap::kTileBits;
  const int side = 2 * w + 1;
  const int x0 = cx - w;
  const int tx0 = x0 >> B;
  const int split = std::min(side, ((tx0 + 1) << B) - x0);  // columns [0, split) lie in tile tx0
  const int ix0 = x0 & (T - 1);
  int ty = std::numeric_limits<int>::min();
  const GridMap::Tile* left = nullptr;
  const GridMap::Tile* right = nullptr;
  for (int r = 0; r < side; ++r) {
    const int y = cy - w + r;
    if ((y >> B) != ty) {
      ty = y >> B;
      left = map.tile(tx0, ty);
      right = split < side ? map.tile(tx0 + 1, ty) : nullptr;
    }
    int* out = acc + r * side;
    const int row = (y & (T - 1)) << B;
    if (left) {
      const std::int16_t* cell = left->data() + row + ix0;
      for (int k = 0; k < split; ++k) out[k] += std::max<int>(0, cell[k]);
    }
    if (right) {
      const std::int16_t* cell = right->data() + row;
      for (int k = split; k < side; ++k) out[k] += std::max<int>(0, cell[k - split]);
    }
  }
}

// Evidence max(0, L) at cell centres, optionally 3x3 binomial-blurred, bilinearly
// interpolated at (u, w) in cell units, with its gradient per cell.
inline void interpolate(const GridMap& map, double u, double w, bool blur, double* value, double* du, double* dw) {
  constexpr int T = GridMap::kTileSize, B = GridMap::kTileBits;
  const double x = u - 0.5, y = w - 0.5;
  const int x0 = floor_int(x), y0 = floor_int(y);
  const double fx = x - x0, fy = y - y0;
  int b00, b10, b01, b11;  // blurred values are sixteenths, kept exact as integers
  if (blur) {
    // One 4x4 read gives the four blurred corners; the binomial blur is separable.
    int h[4][2];
    const bool one_tile_x = ((x0 - 1) >> B) == ((x0 + 2) >> B);
    int ty = std::numeric_limits<int>::min();
    const GridMap::Tile* t = nullptr;
    for (int j = 0; j < 4; ++j) {
      const int cy = y0 - 1 + j;
      int r[4];
      if (one_tile_x && (cy >> B) != ty) {
        ty = cy >> B;
        t = map.tile((x0 - 1) >> B, ty);
      }
      if (t) {
        const std::int16_t* row = t->data() + ((cy & (T - 1)) << B) + ((x0 - 1) & (T - 1));
        for (int i = 0; i < 4; ++i) r[i] = std::max<int>(0, row[i]);
      } else if (one_tile_x) {
        r[0] = r[1] = r[2] = r[3] = 0;  // unknown tile
      } else {
        for (int i = 0; i < 4; ++i) r[i] = std::max<int>(0, map.at(x0 - 1 + i, cy));
      }
      h[j][0] = r[0] + 2 * r[1] + r[2];
      h[j][1] = r[1] + 2 * r[2] + r[3];
    }
    b00 = h[0][0] + 2 * h[1][0] + h[2][0];
    b10 = h[0][1] + 2 * h[1][1] + h[2][1];
    b01 = h[1][0] + 2 * h[2][0] + h[3][0];
    b11 = h[1][1] + 2 * h[2][1] + h[3][1];
  } else {
    b00 = 16 * std::max<int>(0, map.at(x0, y0));
    b10 = 16 * std::max<int>(0, map.at(x0 + 1, y0));
    b01 = 16 * std::max<int>(0, map.at(x0, y0 + 1));
    b11 = 16 * std::max<int>(0, map.at(x0 + 1, y0 + 1));
  }
  constexpr double k = 1.0 / 16.0;
  *value = k * ((1 - fy) * ((1 - fx) * b00 + fx * b10) + fy * ((1 - fx) * b01 + fx * b11));
  *du = k * ((1 - fy) * (b10 - b00) + fy * (b11 - b01));
  *dw = k * ((1 - fx) * (b01 - b00) + fx * (b11 - b10));
}

}  // namespace

MatchResult ScanMatcher::match(const GridMap& map, const std::vector<Point2f>& points,
                               const mrpt::poses::CPose2D& predicted, double sigma_xy, double sigma_theta,
                               double temperature) const {
  const int R = radius_, W = options_.blur ? R + 1 : R;
  const int side = 2 * W + 1, out_side = 2 * R + 1;
  const int nt = 2 * theta_steps_ + 1;
  const double inv_res = 1.0 / resolution_;
  // A fully occupied cell (the clamp) scores beam_gain.
  const double gain = options_.beam_gain / (GridMap::kScale * max_logodds_) / std::max(1e-9, temperature);
  const double inv_2sxy = 1.0 / (2 * sigma_xy * sigma_xy), inv_2sth = 1.0 / (2 * sigma_theta * sigma_theta);

  thread_local std::vector<int> acc;
  thread_local std::vector<double> post;  // log posterior per candidate (theta, j, i)
  post.assign(static_cast<std::size_t>(nt) * out_side * out_side, 0.0);
  thread_local std::vector<double> loglik;
  loglik.assign(post.size(), 0.0);

  for (int ti = 0; ti < nt; ++ti) {
    const double dth = (ti - theta_steps_) * options_.theta_step;
    const double th = predicted.phi() + dth, c = std::cos(th), s = std::sin(th);
    acc.assign(static_cast<std::size_t>(side) * side, 0);
    for (const auto& p : points) {
      const double wx = predicted.x() + c * p.x - s * p.y, wy = predicted.y() + s * p.x + c * p.y;
      accumulate_window(map, floor_int(wx * inv_res), floor_int(wy * inv_res),
                        W, acc.data());
    }
    for (int j = 0; j < out_side; ++j) {
      for (int i = 0; i < out_side; ++i) {
        double v;
        if (options_.blur) {
          const int* a = acc.data() + j * side + i;  // 3x3 block centred on (i+1, j+1)
          v = (a[0] + 2.0 * a[1] + a[2] + 2.0 * (a[side] + 2.0 * a[side + 1] + a[side + 2]) + a[2 * side] +
               2.0 * a[2 * side + 1] + a[2 * side + 2]) /
              16.0;
        } else {
          v = acc[static_cast<std::size_t>(j) * side + i];
        }
        const double dx = (i - R) * resolution_, dy = (j - R) * resolution_;
        const std::size_t k = (static_cast<std::size_t>(ti) * out_side + j) * out_side + i;
        loglik[k] = v * gain;
        post[k] = loglik[k] - (dx * dx + dy * dy) * inv_2sxy - dth * dth * inv_2sth;
      }
    }
  }

  // Best node of the grid posterior (likelihood x prior).
  const std::size_t best = static_cast<std::size_t>(std::max_element(post.begin(), post.end()) - post.begin());
  const int bi = static_cast<int>(best % out_side), bj = static_cast<int>((best / out_side) % out_side);
  const int bt = static_cast<int>(best / (static_cast<std::size_t>(out_side) * out_side));
  MatchResult r;
  const double step[3] = {resolution_, resolution_, options_.theta_step};
  r.best = mrpt::poses::CPose2D(predicted.x() + (bi - R) * step[0], predicted.y() + (bj - R) * step[1],
                                predicted.phi() + (bt - theta_steps_) * step[2]);
  r.best_log_likelihood = loglik[best];

  // Refinement: Gauss-Newton on the (blurred, bilinearly interpolated)
  // evidence, with the motion prior, from the best node. The grid finds the
  // basin; this resolves the pose far below one cell, which matters because
  // the prior of one update is often narrower than a cell. The curvature at
  // the optimum gives the Gaussian proposal (Laplace approximation).
  const double inv_s2 = 1.0 / (options_.beam_sigma * options_.beam_sigma);
  const Eigen::Vector3d prior_info(1 / (sigma_xy * sigma_xy), 1 / (sigma_xy * sigma_xy),
                                   1 / (sigma_theta * sigma_theta));
  const Eigen::Vector3d start(predicted.x(), predicted.y(), predicted.phi());
  const double vmax = GridMap::kScale * max_logodds_;
  // Cost = -log posterior (up to a constant); fills the Gauss-Newton system at x.
  int evaluations = 0;
  auto evaluate = [&](const Eigen::Vector3d& x, Eigen::Matrix3d& H, Eigen::Vector3d& grad, double& sum_r2) {
    ++evaluations;
    const Eigen::Vector3d d = x - start;
    const double c = std::cos(x[2]), s = std::sin(x[2]);
    // Scalar sums of J J^T (upper triangle) and J r over the end points.
    double h00 = 0, h01 = 0, h02 = 0, h11 = 0, h12 = 0, h22 = 0, g0 = 0, g1 = 0, g2 = 0, r2 = 0;
    const double kg = inv_res / vmax;  // evidence gradient per metre, normalised
    for (const auto& p : points) {
      const double rx = c * p.x - s * p.y, ry = s * p.x + c * p.y;
      double m, mu, mw;
      interpolate(map, (x[0] + rx) * inv_res, (x[1] + ry) * inv_res, options_.blur, &m, &mu, &mw);
      const double gx = mu * kg, gy = mw * kg;
      const double res_k = 1.0 - m / vmax;
      // J = d(residual)/d(x, y, theta) = -(gx, gy, gx * d(qx)/d(theta) + gy * d(qy)/d(theta)).
      const double j0 = -gx, j1 = -gy, j2 = -(gy * rx - gx * ry);
      h00 += j0 * j0;
      h01 += j0 * j1;
      h02 += j0 * j2;
      h11 += j1 * j1;
      h12 += j1 * j2;
      h22 += j2 * j2;
      g0 += j0 * res_k;
      g1 += j1 * res_k;
      g2 += j2 * res_k;
      r2 += res_k * res_k;
    }
    H << h00, h01, h02, h01, h11, h12, h02, h12, h22;
    H *= inv_s2;
    H += prior_info.asDiagonal();
    grad = -(prior_info.asDiagonal() * d) - Eigen::Vector3d(g0, g1, g2) * inv_s2;
    sum_r2 = r2;
    return 0.5 * sum_r2 * inv_s2 + 0.5 * d.dot(prior_info.asDiagonal() * d);
  };
  const Eigen::Vector3d lo(start[0] - (R + 1) * resolution_, start[1] - (R + 1) * resolution_,
                           start[2] - (theta_steps_ + 1) * options_.theta_step - 1e-3);
  const Eigen::Vector3d hi(start[0] + (R + 1) * resolution_, start[1] + (R + 1) * resolution_,
                           start[2] + (theta_steps_ + 1) * options_.theta_step + 1e-3);
  Eigen::Vector3d x(r.best.x(), r.best.y(), r.best.phi());
  Eigen::Matrix3d H;
  Eigen::Vector3d grad;
  double sum_r2 = 0;
  double cost = evaluate(x, H, grad, sum_r2);
  // Converged once the Gauss-Newton step would move less than 1 % of a cell
  // and 1e-4 rad: checked before evaluating it, so a converged match costs no
  // further pass over the points. Gauss-Newton overshoots on the peaked
  // evidence profile of a wall (J^T J misses its curvature), so the step scale
  // that last lowered the cost is where the next iteration starts (doubled
  // after a first-try success); a step that does not lower the cost is halved.
  const double tol_xy = 0.01 * resolution_, tol_theta = 1e-4;
  double scale = 1.0;
  for (int it = 0; it < options_.refine_iterations; ++it) {
    const Eigen::Vector3d gn_step = H.ldlt().solve(grad);
    if (std::abs(gn_step[0]) + std::abs(gn_step[1]) < tol_xy && std::abs(gn_step[2]) < tol_theta) break;
    bool accepted = false;
    for (int halving = 0; halving < 4 && !accepted; ++halving) {
      const Eigen::Vector3d xn = (x + gn_step * scale).cwiseMax(lo).cwiseMin(hi);  // stay in the searched window
      Eigen::Matrix3d Hn;
      Eigen::Vector3d gn;
      double rn = 0;
      const double cn = evaluate(xn, Hn, gn, rn);
      if (cn < cost) {
        x = xn;
        H = Hn;
        grad = gn;
        sum_r2 = rn;
        cost = cn;
        accepted = true;
        if (halving == 0) scale = std::min(1.0, 2 * scale);
      } else {
        scale *= 0.5;
      }
    }
    if (!accepted) break;
  }
  const Eigen::Matrix3d cov = H.inverse();
  const Eigen::Vector3d d = x - start;
  r.mean = mrpt::poses::CPose2D(x[0], x[1], x[2]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.cov[i * 3 + j] = cov(i, j);
  // log of integral(likelihood x normalised prior), Laplace approximation.
  r.log_normalizer = -0.5 * sum_r2 * inv_s2 - 0.5 * d.dot(prior_info.asDiagonal() * d) +
                     0.5 * std::log(cov.determinant()) + 0.5 * std::log(prior_info.prod());
  r.evaluations = evaluations;
  return r;
}

mrpt::poses::CPose2D ScanMatcher::sample(const MatchResult& m, std::mt19937_64& rng) {
  // Cholesky of the 3x3 covariance (positive definite thanks to the floors).
  const auto& C = m.cov;
  double L[3][3] = {};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j <= i; ++j) {
      double sum = C[i * 3 + j];
      for (int k = 0; k < j; ++k) sum -= L[i][k] * L[j][k];
      L[i][j] = i == j ? std::sqrt(std::max(sum, 1e-12)) : sum / L[j][j];
    }
  }
  std::normal_distribution<double> n01(0.0, 1.0);
  const double z[3] = {n01(rng), n01(rng), n01(rng)};
  double d[3];
  for (int i = 0; i < 3; ++i) d[i] = L[i][0] * z[0] + L[i][1] * z[1] + L[i][2] * z[2];
  return {m.mean.x() + d[0], m.mean.y() + d[1], m.mean.phi() + d[2]};
}

}  // namespace slam::rbpf
