#include "slam/scan_matching/likelihood_grid.hpp"

#include <algorithm>
#include <cmath>

namespace slam::scan_matching {

LikelihoodGrid::LikelihoodGrid(const std::vector<Point2>& all_points, double resolution, double sigma,
                               const std::array<double, 4>* clip)
    : res_(resolution) {
  std::vector<Point2> clipped;
  if (clip) {
    for (const auto& p : all_points)
      if (p.x >= (*clip)[0] && p.y >= (*clip)[1] && p.x <= (*clip)[2] && p.y <= (*clip)[3]) clipped.push_back(p);
  }
  const std::vector<Point2>& points = clip ? clipped : all_points;
  if (points.empty()) return;
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma / res_)));
  double xmin = points[0].x, xmax = xmin, ymin = points[0].y, ymax = ymin;
  for (const auto& p : points) {
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  }
  i0_ = static_cast<int>(std::floor(xmin / res_)) - radius - 1;
  j0_ = static_cast<int>(std::floor(ymin / res_)) - radius - 1;
  w_ = static_cast<int>(std::ceil(xmax / res_)) + radius + 2 - i0_;
  h_ = static_cast<int>(std::ceil(ymax / res_)) + radius + 2 - j0_;
  cells_.assign(static_cast<std::size_t>(w_) * h_, 0.f);
  // Kernel tabulated for points quantised to 1/kSub of a cell (exp is the cost otherwise).
  constexpr int kSub = 4;
  const int side = 2 * radius + 1;
  std::vector<float> kernel(static_cast<std::size_t>(kSub * kSub * side * side));
  const double inv2s2 = 1.0 / (2.0 * sigma * sigma);
  for (int sy = 0; sy < kSub; ++sy)
    for (int sx = 0; sx < kSub; ++sx)
      for (int dj = -radius; dj <= radius; ++dj)
        for (int di = -radius; di <= radius; ++di) {
          const double dx = (di - (sx - kSub / 2) / double(kSub)) * res_, dy = (dj - (sy - kSub / 2) / double(kSub)) * res_;
          kernel[((static_cast<std::size_t>(sy) * kSub + sx) * side + (dj + radius)) * side + (di + radius)] =
              static_cast<float>(std::exp(-(dx * dx + dy * dy) * inv2s2));
        }
  for (const auto& p : points) {
    const long qx = std::lround(p.x / res_ * kSub), qy = std::lround(p.y / res_ * kSub);
    // Nearest cell and sub-cell offset in [-kSub/2, kSub/2).
    const long ci = (qx + kSub / 2) >= 0 ? (qx + kSub / 2) / kSub : -((-(qx + kSub / 2) + kSub - 1) / kSub);
    const long cj = (qy + kSub / 2) >= 0 ? (qy + kSub / 2) / kSub : -((-(qy + kSub / 2) + kSub - 1) / kSub);
    const int sx = static_cast<int>(qx - ci * kSub) + kSub / 2, sy = static_cast<int>(qy - cj * kSub) + kSub / 2;
    const float* k = &kernel[(static_cast<std::size_t>(sy) * kSub + sx) * side * side];
    for (int dj = -radius; dj <= radius; ++dj) {
      float* row = &cells_[static_cast<std::size_t>(cj + dj - j0_) * w_ + (ci - radius - i0_)];
      const float* krow = k + (dj + radius) * side;
      for (int a = 0; a < side; ++a) row[a] = std::max(row[a], krow[a]);
    }
  }
}

void LikelihoodGrid::evidence(const Point2* points, std::size_t n, double* value, double* dx, double* dy) const {
  const double inv_res = 1.0 / res_;
  for (std::size_t k = 0; k < n; ++k) {
    const double u = points[k].x * inv_res, v = points[k].y * inv_res;
    const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
    const Bilinear b = bilinear(at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1), u - i, v - j);
    value[k] = b.value;
    dx[k] = b.du * inv_res;
    dy[k] = b.dv * inv_res;
  }
}

LikelihoodGrid LikelihoodGrid::shifted_max(int s) const {
  LikelihoodGrid out;
  out.res_ = res_;
  if (empty()) return out;
  out.i0_ = i0_ - s, out.j0_ = j0_ - s, out.w_ = w_ + s, out.h_ = h_ + s;
  std::vector<float> rows(static_cast<std::size_t>(out.w_) * h_);  // max along x, rows of this grid
  for (int v = 0; v < h_; ++v)
    for (int u = 0; u < out.w_; ++u) {
      const int gi = u + out.i0_, gj = v + j0_;
      rows[static_cast<std::size_t>(v) * out.w_ + u] = std::max(at(gi, gj), at(gi + s, gj));
    }
  auto row = [&](int gj, int u) {
    const int v = gj - j0_;
    return (v < 0 || v >= h_) ? 0.f : rows[static_cast<std::size_t>(v) * out.w_ + u];
  };
  out.cells_.resize(static_cast<std::size_t>(out.w_) * out.h_);
  for (int v = 0; v < out.h_; ++v) {
    const int gj = v + out.j0_;
    for (int u = 0; u < out.w_; ++u) out.cells_[static_cast<std::size_t>(v) * out.w_ + u] = std::max(row(gj, u), row(gj + s, u));
  }
  return out;
}

std::vector<LikelihoodGrid> build_pyramid(const LikelihoodGrid& fine, int depth) {
  std::vector<LikelihoodGrid> levels{fine};
  for (int h = 1; h <= depth; ++h) levels.push_back(levels.back().shifted_max(1 << (h - 1)));
  return levels;
}

}  // namespace slam::scan_matching
