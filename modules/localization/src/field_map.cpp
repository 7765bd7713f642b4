#include "slam/localization/field_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "slam/io/error.hpp"
#include "slam/scan_matching/refiner.hpp"
#include "slam/scan_matching/scan_points.hpp"

namespace slam::localization {

using scan_matching::Point2;

namespace {

void check(const FieldOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("[localize] " + what); };
  if (!(o.free_threshold > 0 && o.free_threshold < o.occupied_threshold && o.occupied_threshold < 1))
    bad("need 0 < free_threshold < occupied_threshold < 1");
  if (!(o.sigma > 0)) bad("sigma must be > 0");
  if (!(o.z_hit > 0) || !(o.z_rand > 0) || o.z_hit + o.z_rand > 1 + 1e-9) bad("need z_hit, z_rand > 0, z_hit + z_rand <= 1");
  if (!(o.beams > 0)) bad("beams must be > 0");
  if (o.max_points < 1) bad("max_points must be >= 1");
  if (!(o.point_spacing >= 0) || !(o.clearance >= 0)) bad("point_spacing and clearance must be >= 0");
  if (!(o.max_range > o.min_range)) bad("max_range must exceed min_range");
}

}  // namespace

FieldMap::FieldMap(const io::OccupancyGrid& grid, const FieldOptions& options)
    : grid_(grid), options_(options), res_(grid.resolution) {
  check(options_);
  // Obstacles: the centres of the occupied cells.
  std::vector<Point2> obstacles;
  const int W = grid_.width, H = grid_.height;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i)
      if (grid_.at(i, j) > options_.occupied_threshold)
        obstacles.push_back({grid_.origin_x + (i + 0.5) * res_, grid_.origin_y + (j + 0.5) * res_});
  obstacles_ = obstacles.size();
  if (obstacles.empty()) io::fail(grid_.source, "the map has no occupied cell to localize against");
  likelihood_ = scan_matching::LikelihoodGrid(obstacles, res_, options_.sigma);
  // The field's nodes over the map plus the kernel's reach, tabulated with
  // the point likelihood's log (the filter's inner loop reads just that).
  const int margin = static_cast<int>(std::ceil(3 * options_.sigma / res_)) + 2;
  i0_ = static_cast<int>(std::floor(grid_.origin_x / res_)) - margin;
  j0_ = static_cast<int>(std::floor(grid_.origin_y / res_)) - margin;
  w_ = W + 2 * margin + 1;
  h_ = H + 2 * margin + 1;
  value_.resize(static_cast<std::size_t>(w_) * h_);
  log_.resize(value_.size());
  log_floor_ = static_cast<float>(std::log(options_.z_rand));
  for (int v = 0; v < h_; ++v)
    for (int u = 0; u < w_; ++u) {
      const float f = likelihood_.at(i0_ + u, j0_ + v);
      const std::size_t k = static_cast<std::size_t>(v) * w_ + u;
      value_[k] = f;
      log_[k] = static_cast<float>(std::log(options_.z_hit * f + options_.z_rand));
    }
  // Distance to the nearest obstacle cell: two-pass chamfer (1, sqrt 2).
  constexpr float kFar = 1e9f;
  distance_.assign(static_cast<std::size_t>(W) * H, kFar);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i)
      if (grid_.at(i, j) > options_.occupied_threshold) distance_[static_cast<std::size_t>(j) * W + i] = 0;
  const float d1 = static_cast<float>(res_), d2 = static_cast<float>(res_ * std::sqrt(2.0));
  auto relax = [&](int i, int j, int di, int dj, float d) {
    const int a = i + di, b = j + dj;
    if (a < 0 || b < 0 || a >= W || b >= H) return;
    float& here = distance_[static_cast<std::size_t>(j) * W + i];
    here = std::min(here, distance_[static_cast<std::size_t>(b) * W + a] + d);
  };
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      relax(i, j, -1, 0, d1), relax(i, j, 0, -1, d1), relax(i, j, -1, -1, d2), relax(i, j, 1, -1, d2);
    }
  for (int j = H - 1; j >= 0; --j)
    for (int i = W - 1; i >= 0; --i) {
      relax(i, j, 1, 0, d1), relax(i, j, 0, 1, d1), relax(i, j, 1, 1, d2), relax(i, j, -1, 1, d2);
    }
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * W + i;
      if (grid_.at(i, j) < options_.free_threshold && distance_[k] >= options_.clearance)
        free_cells_.push_back(static_cast<std::uint32_t>(k));
    }
  if (free_cells_.empty())
    io::fail(grid_.source, "the map has no free cell at least " + std::to_string(options_.clearance) +
                               " m from an obstacle: nowhere to localize");
}

FieldMap::Place FieldMap::place(double x, double y) const {
  const double u = (x - grid_.origin_x) / res_, v = (y - grid_.origin_y) / res_;
  if (!(u >= 0 && v >= 0 && u < grid_.width && v < grid_.height)) return Place::Outside;
  const float p = grid_.at(static_cast<int>(u), static_cast<int>(v));
  if (p > options_.occupied_threshold) return Place::Occupied;
  if (p < options_.free_threshold) return Place::Free;
  return Place::Unknown;
}

double FieldMap::clearance(double x, double y) const {
  const double u = (x - grid_.origin_x) / res_, v = (y - grid_.origin_y) / res_;
  if (!(u >= 0 && v >= 0 && u < grid_.width && v < grid_.height)) return 0;
  return std::min(10.0, static_cast<double>(
                            distance_[static_cast<std::size_t>(static_cast<int>(v)) * grid_.width + static_cast<int>(u)]));
}

mrpt::poses::CPose2D FieldMap::sample(std::mt19937_64& rng) const {
  std::uniform_int_distribution<std::size_t> pick(0, free_cells_.size() - 1);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const std::uint32_t k = free_cells_[pick(rng)];
  const int i = static_cast<int>(k % static_cast<std::uint32_t>(grid_.width));
  const int j = static_cast<int>(k / static_cast<std::uint32_t>(grid_.width));
  const double x = grid_.origin_x + (i + u01(rng)) * res_, y = grid_.origin_y + (j + u01(rng)) * res_;
  return {x, y, (2 * u01(rng) - 1) * M_PI};
}

std::size_t FieldMap::node(double x, double y, bool& inside) const {
  const int u = static_cast<int>(std::floor(x / res_ + 0.5)) - i0_, v = static_cast<int>(std::floor(y / res_ + 0.5)) - j0_;
  inside = u >= 0 && v >= 0 && u < w_ && v < h_;
  return inside ? static_cast<std::size_t>(v) * w_ + u : 0;
}

double FieldMap::field(double x, double y) const {
  bool inside = false;
  const std::size_t k = node(x, y, inside);
  return inside ? value_[k] : 0.0;
}

std::vector<Point2> FieldMap::points(const mrpt::obs::CObservation2DRangeScan& scan) const {
  const auto all = scan_matching::voxel_filter(scan_matching::scan_points(scan, {options_.min_range, options_.max_range}),
                                               std::max(1e-3, options_.point_spacing));
  const std::size_t cap = static_cast<std::size_t>(options_.max_points);
  if (all.size() <= cap) return all;
  std::vector<Point2> out;
  out.reserve(cap);
  for (std::size_t k = 0; k < cap; ++k) out.push_back(all[k * all.size() / cap]);
  return out;
}

/// One scan's end points against the field.
class FieldScan : public ScanModel {
 public:
  FieldScan(const FieldMap& map, std::vector<Point2> points) : map_(map), points_(std::move(points)) {}

  void score(const std::vector<mrpt::poses::CPose2D>& poses, std::vector<Score>& out) const override {
    out.resize(poses.size());
    const double n = static_cast<double>(points_.size());
    const double beams = map_.options_.beams;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (points_.empty()) {
        out[i] = {0.0, 0.0};
        continue;
      }
      const auto& p = poses[i];
      const double c = std::cos(p.phi()), s = std::sin(p.phi());
      double sum_log = 0, sum_v = 0;
      for (const auto& q : points_) {
        bool inside = false;
        const std::size_t k = map_.node(p.x() + c * q.x - s * q.y, p.y() + s * q.x + c * q.y, inside);
        if (inside) {
          sum_log += map_.log_[k];
          sum_v += map_.value_[k];
        } else {
          sum_log += map_.log_floor_;
        }
      }
      out[i] = {beams * sum_log / n, sum_v / n};
    }
  }

  mrpt::poses::CPose2D refine(const mrpt::poses::CPose2D& guess) const override {
    const auto& o = map_.options_;
    if (!o.refine || points_.size() < 3) return guess;
    scan_matching::RefineSettings settings;
    settings.iterations = o.refine_iterations;
    settings.residual_sigma = o.refine_sigma;
    // Stay near the particles' answer: the refinement only resolves below their spread.
    const double box = 2 * o.sigma;
    settings.lower = {guess.x() - box, guess.y() - box, guess.phi() - 0.1};
    settings.upper = {guess.x() + box, guess.y() + box, guess.phi() + 0.1};
    const auto r = scan_matching::refine_pose(map_.likelihood_, points_, guess, {}, settings);
    return r.pose;
  }

 private:
  const FieldMap& map_;
  std::vector<Point2> points_;
};

std::unique_ptr<ScanModel> FieldMap::scan_model(std::vector<Point2> points) const {
  return std::make_unique<FieldScan>(*this, std::move(points));
}

}  // namespace slam::localization
