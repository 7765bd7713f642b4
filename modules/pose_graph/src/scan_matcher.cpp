#include "scan_matcher.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

namespace slam::pose_graph {
namespace {

struct Candidate {
  double score;
  int rot, tx, ty;
};

void sort_desc(std::vector<Candidate>& c) {
  std::stable_sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
}

}  // namespace

std::vector<MatchResult> correlative_search_top(const std::vector<LikelihoodGrid>& pyramid,
                                                const std::vector<Point2>& points, const mrpt::poses::CPose2D& guess,
                                                const SearchOptions& o, int n, double min_separation) {
  std::vector<MatchResult> out;
  if (points.empty() || pyramid.empty() || pyramid[0].empty() || n < 1) {
    MatchResult r;
    r.pose = guess;
    out.push_back(r);
    return out;
  }
  const double res = pyramid[0].resolution();
  const int nt = std::max(0, static_cast<int>(std::ceil(o.linear_window / res)));
  const int nr = o.angular_step > 0 ? static_cast<int>(std::ceil(o.angular_window / o.angular_step)) : 0;
  const double inv_n = 1.0 / static_cast<double>(points.size());

  // Points rotated by each candidate heading, as cells of the grid.
  std::vector<std::vector<std::pair<int, int>>> cells(2 * nr + 1);
  for (int r = -nr; r <= nr; ++r) {
    const double th = guess.phi() + r * o.angular_step, c = std::cos(th), s = std::sin(th);
    auto& v = cells[r + nr];
    v.reserve(points.size());
    for (const auto& p : points)
      v.emplace_back(static_cast<int>(std::lround((c * p.x - s * p.y + guess.x()) / res)),
                     static_cast<int>(std::lround((s * p.x + c * p.y + guess.y()) / res)));
  }
  auto prior = [&](int r, int tx, int ty) {
    double e = 0;
    if (o.prior_linear_sigma > 0) e += (tx * tx + ty * ty) * res * res / (2 * o.prior_linear_sigma * o.prior_linear_sigma);
    if (o.prior_angular_sigma > 0) {
      const double a = r * o.angular_step;
      e += a * a / (2 * o.prior_angular_sigma * o.prior_angular_sigma);
    }
    return std::exp(-e);
  };
  auto score = [&](const LikelihoodGrid& g, int r, int tx, int ty) {
    double sum = 0;
    for (const auto& [i, j] : cells[r + nr]) sum += g.at(i + tx, j + ty);
    return sum * inv_n;
  };

  // The n best leaves at least min_separation apart (translation), best first.
  std::vector<Candidate> best;
  const double sep2 = (min_separation / res) * (min_separation / res);
  auto offer = [&](const Candidate& c) {
    for (auto& b : best) {
      const double dx = b.tx - c.tx, dy = b.ty - c.ty;
      if (dx * dx + dy * dy < sep2) {
        if (c.score > b.score) b = c;
        sort_desc(best);
        return;
      }
    }
    best.push_back(c);
    sort_desc(best);
    if (static_cast<int>(best.size()) > n) best.pop_back();
  };
  auto threshold = [&] { return static_cast<int>(best.size()) < n ? -1.0 : best.back().score; };
  // Level h bounds every translation in [tx, tx + 2^h) x [ty, ty + 2^h); the
  // prior is <= 1, so the bounds hold for the weighted score as well.
  const int top = static_cast<int>(pyramid.size()) - 1;
  std::function<void(std::vector<Candidate>&, int)> branch = [&](std::vector<Candidate>& cand, int h) {
    sort_desc(cand);
    for (const auto& c : cand) {
      if (c.score <= threshold()) return;
      if (h == 0) {
        offer({c.score * prior(c.rot, c.tx, c.ty), c.rot, c.tx, c.ty});
        continue;
      }
      const int half = 1 << (h - 1);
      std::vector<Candidate> children;
      for (int dy = 0; dy <= half; dy += half)
        for (int dx = 0; dx <= half; dx += half) {
          const int tx = c.tx + dx, ty = c.ty + dy;
          if (tx > nt || ty > nt) continue;
          children.push_back({score(pyramid[h - 1], c.rot, tx, ty), c.rot, tx, ty});
        }
      branch(children, h - 1);
    }
  };
  std::vector<Candidate> cand;
  const int step = 1 << top;
  for (int r = -nr; r <= nr; ++r)
    for (int ty = -nt; ty <= nt; ty += step)
      for (int tx = -nt; tx <= nt; tx += step) cand.push_back({score(pyramid[top], r, tx, ty), r, tx, ty});
  branch(cand, top);
  for (const auto& w : best) {
    MatchResult m;
    m.pose = mrpt::poses::CPose2D(guess.x() + w.tx * res, guess.y() + w.ty * res, guess.phi() + w.rot * o.angular_step);
    m.score = w.score;
    out.push_back(m);
  }
  if (out.empty()) {
    MatchResult r;
    r.pose = guess;
    r.score = -1;
    out.push_back(r);
  }
  return out;
}

MatchResult correlative_search(const std::vector<LikelihoodGrid>& pyramid, const std::vector<Point2>& points,
                               const mrpt::poses::CPose2D& guess, const SearchOptions& o) {
  return correlative_search_top(pyramid, points, guess, o, 1, 0.0).front();
}

MatchResult refine_match(const LikelihoodGrid& grid, const std::vector<Point2>& points,
                         const mrpt::poses::CPose2D& start, const MatchPrior* prior, int iterations) {
  Eigen::Vector3d x(start.x(), start.y(), start.phi());
  const double inv_n = points.empty() ? 0.0 : 1.0 / static_cast<double>(points.size());
  const double wt = prior ? prior->translation_weight : 0.0, wr = prior ? prior->rotation_weight : 0.0;
  const Eigen::Vector3d px = prior ? Eigen::Vector3d(prior->pose.x(), prior->pose.y(), prior->pose.phi()) : x;
  // Cost (mean squared residual + prior), normal equations of the scan term and mean score at pose p.
  auto evaluate = [&](const Eigen::Vector3d& p, Eigen::Matrix3d* H, Eigen::Vector3d* g, double* mean) {
    const double c = std::cos(p[2]), s = std::sin(p[2]);
    double cost = 0, sum = 0;
    if (H) H->setZero(), g->setZero();
    for (const auto& q : points) {
      double dx = 0, dy = 0;
      const double v = grid.interpolate(c * q.x - s * q.y + p[0], s * q.x + c * q.y + p[1], &dx, &dy);
      const double r = 1.0 - v;
      cost += r * r, sum += v;
      if (H) {
        const Eigen::Vector3d J(-dx, -dy, -(dx * (-s * q.x - c * q.y) + dy * (c * q.x - s * q.y)));
        *H += J * J.transpose();
        *g += J * r;
      }
    }
    if (H) *H *= inv_n, *g *= inv_n;
    if (mean) *mean = sum * inv_n;
    return cost * inv_n;
  };
  // The prior: (w d)^2 per component; its normal equations add W and W d to the scan term's.
  const Eigen::Matrix3d W = Eigen::Vector3d(wt * wt, wt * wt, wr * wr).asDiagonal();
  auto deviation = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(p[0] - px[0], p[1] - px[1], std::remainder(p[2] - px[2], 2 * M_PI));
  };
  auto prior_cost = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = deviation(p);
    return d.dot(W * d);
  };
  Eigen::Matrix3d H;
  Eigen::Vector3d g;
  double mean = 0;
  double cost = evaluate(x, &H, &g, &mean);
  cost += prior_cost(x);
  double lambda = 1e-3;
  for (int it = 0; it < iterations && !points.empty(); ++it) {
    Eigen::Matrix3d A = H + W;
    const Eigen::Vector3d b = g + W * deviation(x);
    A.diagonal() += lambda * (A.diagonal().array() + 1e-9).matrix();
    const Eigen::Vector3d step = -A.ldlt().solve(b);
    if (!step.allFinite()) break;
    const Eigen::Vector3d xn = x + step;
    double mean_n = 0;
    const double cn = evaluate(xn, nullptr, nullptr, &mean_n) + prior_cost(xn);
    if (cn < cost) {
      x = xn, cost = evaluate(x, &H, &g, &mean) + prior_cost(x), lambda = std::max(1e-7, lambda * 0.3);
      if (step.head<2>().norm() < 1e-6 && std::abs(step[2]) < 1e-6) break;
    } else {
      lambda *= 10;
      if (lambda > 1e4) break;
    }
  }
  MatchResult out;
  out.pose = mrpt::poses::CPose2D(x[0], x[1], x[2]);
  out.score = mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(H.topLeftCorner<2, 2>());
  const double emax = es.eigenvalues()[1];
  out.eigen_ratio = emax > 0 ? std::max(0.0, es.eigenvalues()[0]) / emax : 0.0;
  return out;
}

}  // namespace slam::pose_graph
