#include "map_evidence.hpp"

#include <cmath>

#include "slam/rbpf_slam/map_update.hpp"

#include <algorithm>
#include <limits>

namespace slam::rbpf_slam {

MapEvidence::MapEvidence(const GridMap& map, bool blur, double max_logodds)
    : map_(map), blur_(blur), scale_(1.0 / (16.0 * GridMap::kScale * std::max(1e-3, max_logodds))) {}

void MapEvidence::corners(int x0, int y0, int b[4]) const {
  constexpr int T = GridMap::kTileSize, B = GridMap::kTileBits;
  if (!blur_) {
    b[0] = 16 * std::max<int>(0, map_.at(x0, y0));
    b[1] = 16 * std::max<int>(0, map_.at(x0 + 1, y0));
    b[2] = 16 * std::max<int>(0, map_.at(x0, y0 + 1));
    b[3] = 16 * std::max<int>(0, map_.at(x0 + 1, y0 + 1));
    return;
  }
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
      t = map_.tile((x0 - 1) >> B, ty);
    }
    if (t) {
      const std::int16_t* row = t->data() + ((cy & (T - 1)) << B) + ((x0 - 1) & (T - 1));
      for (int i = 0; i < 4; ++i) r[i] = std::max<int>(0, row[i]);
    } else if (one_tile_x) {
      r[0] = r[1] = r[2] = r[3] = 0;  // unknown tile
    } else {
      for (int i = 0; i < 4; ++i) r[i] = std::max<int>(0, map_.at(x0 - 1 + i, cy));
    }
    h[j][0] = r[0] + 2 * r[1] + r[2];
    h[j][1] = r[1] + 2 * r[2] + r[3];
  }
  b[0] = h[0][0] + 2 * h[1][0] + h[2][0];
  b[1] = h[0][1] + 2 * h[1][1] + h[2][1];
  b[2] = h[1][0] + 2 * h[2][0] + h[3][0];
  b[3] = h[1][1] + 2 * h[2][1] + h[3][1];
}

void MapEvidence::evidence(const scan_matching::Point2* points, std::size_t n, double* value, double* dx,
                           double* dy) const {
  const double inv_res = 1.0 / map_.resolution(), grad = scale_ * inv_res;
  for (std::size_t k = 0; k < n; ++k) {
    // Cell (i, j) is centred at ((i + 0.5) res, (j + 0.5) res).
    const double x = points[k].x * inv_res - 0.5, y = points[k].y * inv_res - 0.5;
    const int x0 = floor_int(x), y0 = floor_int(y);
    int b[4];
    corners(x0, y0, b);
    const auto v = scan_matching::bilinear(b[0], b[1], b[2], b[3], x - x0, y - y0);
    value[k] = v.value * scale_;
    dx[k] = v.du * grad;
    dy[k] = v.dv * grad;
  }
}

HitMeanEvidence::HitMeanEvidence(const GridMap& map, const GridMap& means, double max_logodds, double sigma)
    : map_(map), means_(means), inv_max_(1.0 / (GridMap::kScale * std::max(1e-3, max_logodds))),
      inv_s2_(1.0 / (sigma * sigma)) {}

void HitMeanEvidence::evidence(const scan_matching::Point2* points, std::size_t n, double* value, double* dx,
                               double* dy) const {
  const double res = map_.resolution(), inv_res = 1.0 / res;
  for (std::size_t k = 0; k < n; ++k) {
    const int ci = floor_int(points[k].x * inv_res), cj = floor_int(points[k].y * inv_res);
    double best = 0, gx = 0, gy = 0;
    for (int j = cj - 1; j <= cj + 1; ++j)
      for (int i = ci - 1; i <= ci + 1; ++i) {
        const int l = map_.at(i, j);
        if (l <= 0) continue;
        double fx, fy;
        unpack_hit_offset(means_.at(i, j), fx, fy);
        const double ex = points[k].x - (i + 0.5 + fx) * res, ey = points[k].y - (j + 0.5 + fy) * res;
        const double e = std::min(1.0, l * inv_max_) * std::exp(-0.5 * (ex * ex + ey * ey) * inv_s2_);
        if (e > best) best = e, gx = -e * ex * inv_s2_, gy = -e * ey * inv_s2_;
      }
    value[k] = best, dx[k] = gx, dy[k] = gy;
  }
}

}  // namespace slam::rbpf_slam
