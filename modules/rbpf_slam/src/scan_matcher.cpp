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
// into acc (row-major, side 2w+1). Rows inside one tile are read directly.
void accumulate_window(const GridMap& map, int cx, int cy, int w, int* acc) {
  constexpr int T = GridMap::kTileSize, B = GridMap::kTileBits;
  const int side = 2 * w + 1;
  const int x0 = cx - w, x1 = cx + w;
  const bool one_tile_x = (x0 >> B) == (x1 >> B);
  for (int r = 0; r < side; ++r) {
    const int y = cy - w + r;
    int* out = acc + r * side;
    if (one_tile_x) {
      const GridMap::Tile* t = map.tile(x0 >> B, y >> B);
      if (!t) continue;
      const std::int16_t* row = t->data() + ((y & (T - 1)) << B) + (x0 & (T - 1));
      for (int k = 0; k < side; ++k) out[k] += std::max<int>(0, row[k]);
    } else {
      for (int k = 0; k < side; ++k) out[k] += std::max<int>(0, map.at(x0 + k, y));
    }
  }
}

// Evidence max(0, L) at cell centres, optionally 3x3 binomial-blurred, bilinearly
// interpolated at (u, w) in cell units, with its gradient per cell.
void interpolate(const GridMap& map, double u, double w, bool blur, double* value, double* du, double* dw) {
  const double x = u - 0.5, y = w - 0.5;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  double b00, b10, b01, b11;
  if (blur) {
    // One 4x4 read gives the four blurred corners.
    int raw[4][4];
    for (int j = 0; j < 4; ++j) {
      const int cy = y0 - 1 + j;
      const GridMap::Tile* t = map.tile((x0 - 1) >> GridMap::kTileBits, cy >> GridMap::kTileBits);
      if (t && ((x0 - 1) >> GridMap::kTileBits) == ((x0 + 2) >> GridMap::kTileBits)) {
        const std::int16_t* row = t->data() + ((cy & (GridMap::kTileSize - 1)) << GridMap::kTileBits) +
                                  ((x0 - 1) & (GridMap::kTileSize - 1));
        for (int i = 0; i < 4; ++i) raw[j][i] = std::max<int>(0, row[i]);
      } else {
        for (int i = 0; i < 4; ++i) raw[j][i] = std::max<int>(0, map.at(x0 - 1 + i, cy));
      }
    }
    auto blurred = [&](int i, int j) {  // centre raw[j][i], 1 <= i, j <= 2
      return (raw[j - 1][i - 1] + 2.0 * raw[j - 1][i] + raw[j - 1][i + 1] + 2.0 * raw[j][i - 1] + 4.0 * raw[j][i] +
              2.0 * raw[j][i + 1] + raw[j + 1][i - 1] + 2.0 * raw[j + 1][i] + raw[j + 1][i + 1]) /
             16.0;
    };
    b00 = blurred(1, 1);
    b10 = blurred(2, 1);
    b01 = blurred(1, 2);
    b11 = blurred(2, 2);
  } else {
    b00 = std::max<int>(0, map.at(x0, y0));
    b10 = std::max<int>(0, map.at(x0 + 1, y0));
    b01 = std::max<int>(0, map.at(x0, y0 + 1));
    b11 = std::max<int>(0, map.at(x0 + 1, y0 + 1));
  }
  *value = (1 - fy) * ((1 - fx) * b00 + fx * b10) + fy * ((1 - fx) * b01 + fx * b11);
  *du = (1 - fy) * (b10 - b00) + fy * (b11 - b01);
  *dw = (1 - fx) * (b01 - b00) + fx * (b11 - b10);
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
      accumulate_window(map, static_cast<int>(std::floor(wx * inv_res)), static_cast<int>(std::floor(wy * inv_res)),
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
  auto evaluate = [&](const Eigen::Vector3d& x, Eigen::Matrix3d& H, Eigen::Vector3d& grad, double& sum_r2) {
    const Eigen::Vector3d d = x - start;
    H = prior_info.asDiagonal();
    grad = -(prior_info.asDiagonal() * d);
    sum_r2 = 0;
    const double c = std::cos(x[2]), s = std::sin(x[2]);
    for (const auto& p : points) {
      const double qx = x[0] + c * p.x - s * p.y, qy = x[1] + s * p.x + c * p.y;
      double m, mu, mw;
      interpolate(map, qx * inv_res, qy * inv_res, options_.blur, &m, &mu, &mw);
      const double gx = mu * inv_res / vmax, gy = mw * inv_res / vmax;
      const double res_k = 1.0 - m / vmax;
      const Eigen::Vector3d J(-gx, -gy, -(gx * (-s * p.x - c * p.y) + gy * (c * p.x - s * p.y)));
      H += J * J.transpose() * inv_s2;
      grad -= J * (res_k * inv_s2);
      sum_r2 += res_k * res_k;
    }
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
  for (int it = 0; it < options_.refine_iterations; ++it) {
    Eigen::Vector3d delta = H.ldlt().solve(grad);
    bool accepted = false;
    for (int halving = 0; halving < 4 && !accepted; ++halving, delta *= 0.5) {
      const Eigen::Vector3d xn = (x + delta).cwiseMax(lo).cwiseMin(hi);  // stay in the searched window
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
      }
    }
    if (!accepted || (std::abs(delta[0]) + std::abs(delta[1]) < 1e-4 && std::abs(delta[2]) < 1e-4)) break;
  }
  const Eigen::Matrix3d cov = H.inverse();
  const Eigen::Vector3d d = x - start;
  r.mean = mrpt::poses::CPose2D(x[0], x[1], x[2]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.cov[i * 3 + j] = cov(i, j);
  // log of integral(likelihood x normalised prior), Laplace approximation.
  r.log_normalizer = -0.5 * sum_r2 * inv_s2 - 0.5 * d.dot(prior_info.asDiagonal() * d) +
                     0.5 * std::log(cov.determinant()) + 0.5 * std::log(prior_info.prod());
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
