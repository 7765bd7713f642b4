#include "slam/rbpf_slam/proposal.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

#include "map_evidence.hpp"
#include "slam/scan_matching/refiner.hpp"

namespace slam::rbpf_slam {

using scan_matching::Point2;

ProposalMatcher::ProposalMatcher(const MatchOptions& options, const MapOptions& map)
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

/// The grid stage's answer: the best node (theta step, row, column offsets) and its log-likelihood.
struct GridPeak {
  int i = 0, j = 0, t = 0;
  double log_likelihood = 0;
};

/// Log posterior (tempered correlation x Gaussian prior) over every node of
/// the window; returns its maximum.
GridPeak grid_peak(const GridMap& map, const std::vector<Point2>& points, const mrpt::poses::CPose2D& predicted,
                   const MatchOptions& o, int R, int theta_steps, double gain, double inv_2sxy, double inv_2sth) {
  const double resolution = map.resolution(), inv_res = 1.0 / resolution;
  const int W = o.blur ? R + 1 : R, side = 2 * W + 1, out_side = 2 * R + 1, nt = 2 * theta_steps + 1;
  thread_local std::vector<int> acc;
  GridPeak peak;
  double best = -std::numeric_limits<double>::infinity();
  for (int ti = 0; ti < nt; ++ti) {
    const double dth = (ti - theta_steps) * o.theta_step;
    const double th = predicted.phi() + dth, c = std::cos(th), s = std::sin(th);
    acc.assign(static_cast<std::size_t>(side) * side, 0);
    for (const auto& p : points) {
      const double wx = predicted.x() + c * p.x - s * p.y, wy = predicted.y() + s * p.x + c * p.y;
      accumulate_window(map, floor_int(wx * inv_res), floor_int(wy * inv_res), W, acc.data());
    }
    for (int j = 0; j < out_side; ++j) {
      for (int i = 0; i < out_side; ++i) {
        double v;
        if (o.blur) {
          const int* a = acc.data() + j * side + i;  // 3x3 block centred on (i+1, j+1)
          v = (a[0] + 2.0 * a[1] + a[2] + 2.0 * (a[side] + 2.0 * a[side + 1] + a[side + 2]) + a[2 * side] +
               2.0 * a[2 * side + 1] + a[2 * side + 2]) /
              16.0;
        } else {
          v = acc[static_cast<std::size_t>(j) * side + i];
        }
        const double dx = (i - R) * resolution, dy = (j - R) * resolution;
        const double loglik = v * gain;
        const double post = loglik - (dx * dx + dy * dy) * inv_2sxy - dth * dth * inv_2sth;
        if (post > best) best = post, peak = {i, j, ti, loglik};  // first maximum in (theta, j, i) order
      }
    }
  }
  return peak;
}

}  // namespace

Proposal ProposalMatcher::match(const GridMap& map, const std::vector<Point2>& points,
                                const mrpt::poses::CPose2D& predicted, double sigma_xy, double sigma_theta,
                                double temperature, const GridMap* hit_means) const {
  const int R = radius_;
  // A fully occupied cell (the clamp) scores beam_gain.
  const double gain = options_.beam_gain / (GridMap::kScale * max_logodds_) / std::max(1e-9, temperature);
  const GridPeak peak = grid_peak(map, points, predicted, options_, R, theta_steps_, gain,
                                          1.0 / (2 * sigma_xy * sigma_xy), 1.0 / (2 * sigma_theta * sigma_theta));
  Proposal r;
  r.best = mrpt::poses::CPose2D(predicted.x() + (peak.i - R) * resolution_, predicted.y() + (peak.j - R) * resolution_,
                                predicted.phi() + (peak.t - theta_steps_) * options_.theta_step);
  r.best_log_likelihood = peak.log_likelihood;

  // Refinement on the (blurred, bilinearly interpolated) evidence, with the
  // motion prior, from the best node. The grid finds the basin; this
  // resolves the pose far below one cell, which matters because the prior of
  // one update is often narrower than a cell. The curvature at the optimum
  // gives the Gaussian proposal (Laplace approximation).
  const scan_matching::PosePrior prior{predicted, 1 / (sigma_xy * sigma_xy), 1 / (sigma_theta * sigma_theta)};
  scan_matching::RefineSettings s;
  s.iterations = options_.refine_iterations;
  s.residual_sigma = options_.beam_sigma;
  s.tolerance_xy = 0.01 * resolution_;
  // Stay in the searched window.
  const double wxy = (R + 1) * resolution_, wth = (theta_steps_ + 1) * options_.theta_step + 1e-3;
  s.lower = {predicted.x() - wxy, predicted.y() - wxy, predicted.phi() - wth};
  s.upper = {predicted.x() + wxy, predicted.y() + wxy, predicted.phi() + wth};
  const MapEvidence blurred(map, options_.blur, max_logodds_);
  const HitMeanEvidence sharp(map, hit_means ? *hit_means : map, max_logodds_, options_.hit_sigma);
  const scan_matching::Grid2D& evidence = hit_means ? static_cast<const scan_matching::Grid2D&>(sharp) : blurred;
  const auto fit = scan_matching::refine_pose(evidence, points, r.best, prior, s);
  const Eigen::Matrix3d cov = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(fit.information.data()).inverse();
  const Eigen::Matrix3d spread = options_.proposal_scale * cov;
  r.mean = fit.pose;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.cov[i * 3 + j] = spread(i, j);
  // log of integral(likelihood x normalised prior), Laplace approximation.
  r.log_normalizer = -fit.cost + 0.5 * std::log(cov.determinant()) +
                     0.5 * std::log(prior.information_xy * prior.information_xy * prior.information_phi);
  r.evaluations = fit.evaluations;
  return r;
}

namespace {

/// -sum (1 - E)^2 / (2 sigma^2) of the points placed at `pose`.
double scan_log_likelihood(const scan_matching::Grid2D& evidence, const std::vector<Point2>& points,
                           const mrpt::poses::CPose2D& pose, double sigma) {
  thread_local std::vector<Point2> world;
  thread_local std::vector<double> value, dx, dy;
  const std::size_t n = points.size();
  world.resize(n), value.resize(n), dx.resize(n), dy.resize(n);
  const double c = std::cos(pose.phi()), s = std::sin(pose.phi());
  for (std::size_t k = 0; k < n; ++k)
    world[k] = {pose.x() + c * points[k].x - s * points[k].y, pose.y() + s * points[k].x + c * points[k].y};
  evidence.evidence(world.data(), n, value.data(), dx.data(), dy.data());
  double sum = 0;
  for (std::size_t k = 0; k < n; ++k) sum += (1 - value[k]) * (1 - value[k]);
  return -0.5 * sum / (sigma * sigma);
}

}  // namespace

double ProposalMatcher::log_likelihood(const GridMap& map, const std::vector<Point2>& points,
                                       const mrpt::poses::CPose2D& pose, const GridMap* hit_means) const {
  if (hit_means)
    return scan_log_likelihood(HitMeanEvidence(map, *hit_means, max_logodds_, options_.hit_sigma), points, pose,
                               options_.beam_sigma);
  return scan_log_likelihood(MapEvidence(map, options_.blur, max_logodds_), points, pose, options_.beam_sigma);
}

namespace {

/// Likelihood x motion prior at the 27 poses around `match` (offsets from it, so no heading
/// wraps): their weighted mean and covariance into r.mean / r.cov, log of their sum into r.log_normalizer.
void fit_sampled_gaussian(const scan_matching::Grid2D& evidence, const std::vector<Point2>& points,
                          const mrpt::poses::CPose2D& match, const mrpt::poses::CPose2D& predicted, double sigma_xy,
                          double sigma_theta, const MatchOptions& o, Proposal& r) {
  const double ixy = 1 / (sigma_xy * sigma_xy), ith = 1 / (sigma_theta * sigma_theta);
  std::array<Eigen::Vector3d, 27> offset;
  std::array<double, 27> l;
  double top = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 27; ++k) {
    offset[k] = {(k % 3 - 1) * o.sample_xy, (k / 3 % 3 - 1) * o.sample_xy,
                 (k / 9 - 1) * o.sample_theta};
    const mrpt::poses::CPose2D pose(match.x() + offset[k][0], match.y() + offset[k][1],
                                    match.phi() + offset[k][2]);
    const double ex = pose.x() - predicted.x(), ey = pose.y() - predicted.y();
    const double eth = std::remainder(pose.phi() - predicted.phi(), 2 * M_PI);
    l[k] = scan_log_likelihood(evidence, points, pose, o.beam_sigma) -
           0.5 * ((ex * ex + ey * ey) * ixy + eth * eth * ith);
    top = std::max(top, l[k]);
  }
  double sum = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < 27; ++k) sum += std::exp(l[k] - top), mean += std::exp(l[k] - top) * offset[k];
  mean /= sum;
  // Floor: a quarter of the spacing, so a likelihood sharper than the spacing still gives a proper Gaussian.
  Eigen::Matrix3d cov = Eigen::Vector3d(std::pow(o.sample_xy / 4, 2), std::pow(o.sample_xy / 4, 2),
                                        std::pow(o.sample_theta / 4, 2)).asDiagonal();
  for (int k = 0; k < 27; ++k) {
    const Eigen::Vector3d d = offset[k] - mean;
    cov += std::exp(l[k] - top) / sum * d * d.transpose();
  }
  cov *= o.proposal_scale;
  r.mean = mrpt::poses::CPose2D(match.x() + mean[0], match.y() + mean[1], match.phi() + mean[2]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.cov[i * 3 + j] = cov(i, j);
  r.log_normalizer = top + std::log(sum);
}

}  // namespace

Proposal ProposalMatcher::match_sampled(const GridMap& map, const std::vector<Point2>& points,
                                        const mrpt::poses::CPose2D& predicted, double sigma_xy,
                                        double sigma_theta, const GridMap* hit_means) const {
  const int R = radius_;
  const double gain = options_.beam_gain / (GridMap::kScale * max_logodds_);
  const double wxy = (R + 1) * resolution_, wth = (theta_steps_ + 1) * options_.theta_step + 1e-3;
  // The match sees no motion prior (it would drag the match back towards odometry); a prior as
  // wide as the window only breaks ties, e.g. along a corridor's axis, towards the prediction.
  const GridPeak peak = grid_peak(map, points, predicted, options_, R, theta_steps_, gain, 1.0 / (2 * wxy * wxy),
                                  1.0 / (2 * wth * wth));
  Proposal r;
  r.best = mrpt::poses::CPose2D(predicted.x() + (peak.i - R) * resolution_, predicted.y() + (peak.j - R) * resolution_,
                                predicted.phi() + (peak.t - theta_steps_) * options_.theta_step);
  r.best_log_likelihood = peak.log_likelihood;
  const MapEvidence blurred(map, options_.blur, max_logodds_);
  const HitMeanEvidence sharp(map, hit_means ? *hit_means : map, max_logodds_, options_.hit_sigma);
  const scan_matching::Grid2D& evidence = hit_means ? static_cast<const scan_matching::Grid2D&>(sharp) : blurred;
  scan_matching::RefineSettings s;
  s.iterations = options_.refine_iterations;
  s.residual_sigma = options_.beam_sigma;
  s.tolerance_xy = 0.01 * resolution_;
  s.lower = {predicted.x() - wxy, predicted.y() - wxy, predicted.phi() - wth};
  s.upper = {predicted.x() + wxy, predicted.y() + wxy, predicted.phi() + wth};
  const scan_matching::PosePrior weak{predicted, 1 / (wxy * wxy), 1 / (wth * wth)};
  const auto fit = scan_matching::refine_pose(evidence, points, r.best, weak, s);
  r.evaluations = fit.evaluations;
  r.mean = fit.pose;
  r.matched = !points.empty() && fit.score >= options_.min_score;
  if (!r.matched) return r;

  fit_sampled_gaussian(evidence, points, fit.pose, predicted, sigma_xy, sigma_theta, options_, r);
  r.evaluations += 27;
  return r;
}

mrpt::poses::CPose2D ProposalMatcher::sample(const Proposal& p, std::mt19937_64& rng) {
  const Eigen::Matrix3d C = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p.cov.data());
  const Eigen::LLT<Eigen::Matrix3d> llt(C);
  // The covariance is positive definite (the prior's information is); keep a fallback all the same.
  const Eigen::Matrix3d L = llt.info() == Eigen::Success
                                ? Eigen::Matrix3d(llt.matrixL())
                                : Eigen::Matrix3d(C.diagonal().cwiseMax(1e-12).cwiseSqrt().asDiagonal());
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Vector3d z;
  for (int i = 0; i < 3; ++i) z[i] = n01(rng);
  const Eigen::Vector3d d = L * z;
  return {p.mean.x() + d[0], p.mean.y() + d[1], p.mean.phi() + d[2]};
}

}  // namespace slam::rbpf_slam
