#include "slam/scan_matching/branch_and_bound.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

namespace slam::scan_matching {
namespace {

struct Candidate {
  double score;
  int rot, tx, ty;
};

void sort_desc(std::vector<Candidate>& c) {
  std::stable_sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
}

/// The points rotated by each candidate heading, as cells of the grid.
std::vector<std::vector<std::pair<int, int>>> rotated_cells(const std::vector<Point2>& points,
                                                            const mrpt::poses::CPose2D& guess, int nr, double step,
                                                            double res) {
  std::vector<std::vector<std::pair<int, int>>> cells(2 * nr + 1);
  for (int r = -nr; r <= nr; ++r) {
    const double th = guess.phi() + r * step, c = std::cos(th), s = std::sin(th);
    auto& v = cells[r + nr];
    v.reserve(points.size());
    for (const auto& p : points)
      v.emplace_back(static_cast<int>(std::lround((c * p.x - s * p.y + guess.x()) / res)),
                     static_cast<int>(std::lround((s * p.x + c * p.y + guess.y()) / res)));
  }
  return cells;
}

/// The window's prior (<= 1) at a candidate's offset from the guess, `res` m per cell.
double prior_weight(const SearchWindow& o, double res, const Candidate& c) {
  double e = 0;
  if (o.prior_linear_sigma > 0)
    e += (c.tx * c.tx + c.ty * c.ty) * res * res / (2 * o.prior_linear_sigma * o.prior_linear_sigma);
  if (o.prior_angular_sigma > 0) {
    const double a = c.rot * o.angular_step;
    e += a * a / (2 * o.prior_angular_sigma * o.prior_angular_sigma);
  }
  return std::exp(-e);
}

/// Whether a candidate lies in the region the window leaves out (near o.exclude).
bool excluded(const SearchWindow& o, const mrpt::poses::CPose2D& guess, double res, const Candidate& c) {
  if (o.exclude_radius <= 0) return false;
  const double dx = guess.x() + c.tx * res - o.exclude.x(), dy = guess.y() + c.ty * res - o.exclude.y();
  const double da = std::remainder(guess.phi() + c.rot * o.angular_step - o.exclude.phi(), 2 * M_PI);
  return dx * dx + dy * dy <= o.exclude_radius * o.exclude_radius && std::abs(da) <= o.exclude_angle;
}

}  // namespace

SearchResult correlative_search(const std::vector<LikelihoodGrid>& pyramid, const std::vector<Point2>& points,
                                const mrpt::poses::CPose2D& guess, const SearchWindow& o) {
  SearchResult best;
  best.pose = guess;
  if (points.empty() || pyramid.empty() || pyramid[0].empty()) return best;
  const double res = pyramid[0].resolution();
  const int nt = std::max(0, static_cast<int>(std::ceil(o.linear / res)));
  const int nr = o.angular_step > 0 ? static_cast<int>(std::ceil(o.angular / o.angular_step)) : 0;
  const double inv_n = 1.0 / static_cast<double>(points.size());
  const auto cells = rotated_cells(points, guess, nr, o.angular_step, res);
  auto score = [&](const LikelihoodGrid& g, int r, int tx, int ty) {
    double sum = 0;
    for (const auto& [i, j] : cells[r + nr]) sum += g.at(i + tx, j + ty);
    return sum * inv_n;
  };
  // Level h bounds every translation in [tx, tx + 2^h) x [ty, ty + 2^h); the
  // prior is <= 1, so the bounds hold for the weighted score as well.
  const int top = static_cast<int>(pyramid.size()) - 1;
  double best_score = o.min_score > 0 ? o.min_score : -1;
  Candidate winner{0, 0, 0, 0};
  std::function<void(std::vector<Candidate>&, int)> branch = [&](std::vector<Candidate>& cand, int h) {
    sort_desc(cand);
    for (const auto& c : cand) {
      if (c.score <= best_score) return;
      if (h == 0) {
        if (excluded(o, guess, res, c)) continue;
        const double s = c.score * prior_weight(o, res, c);
        if (s > best_score) best_score = s, winner = c;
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
  best.pose = mrpt::poses::CPose2D(guess.x() + winner.tx * res, guess.y() + winner.ty * res,
                                   guess.phi() + winner.rot * o.angular_step);
  best.score = std::max(0.0, best_score);
  if (o.min_score > 0 && best_score <= o.min_score) best.score = 0;
  return best;
}

}  // namespace slam::scan_matching
