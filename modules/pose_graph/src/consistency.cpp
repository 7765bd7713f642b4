#include "slam/pose_graph/consistency.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

namespace slam::pose_graph {
namespace {

/// Hit and pass counts per cell, in 64 x 64 tiles allocated where rays go
/// (a drifted trajectory can span kilometres).
class EvidenceGrid {
 public:
  struct Cell {
    std::uint32_t hits = 0, passes = 0;
  };
  Cell& at(std::int64_t i, std::int64_t j) {
    auto& t = tiles_[key(i >> kShift, j >> kShift)];
    if (t.empty()) t.resize(kSide * kSide);
    return t[static_cast<std::size_t>((j & kMask) * kSide + (i & kMask))];
  }
  const Cell* find(std::int64_t i, std::int64_t j) const {
    const auto it = tiles_.find(key(i >> kShift, j >> kShift));
    return it == tiles_.end() ? nullptr : &it->second[static_cast<std::size_t>((j & kMask) * kSide + (i & kMask))];
  }

 private:
  static constexpr int kShift = 6, kSide = 1 << kShift, kMask = kSide - 1;
  static std::uint64_t key(std::int64_t ti, std::int64_t tj) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ti)) << 32) | static_cast<std::uint32_t>(tj);
  }
  std::unordered_map<std::uint64_t, std::vector<Cell>> tiles_;
};

struct Beam {
  double x0, y0, x1, y1;  // sensor and end point, world frame
};

template <class F>
void for_each_beam(const mrpt::obs::CObservation2DRangeScan& scan, const mrpt::poses::CPose2D& pose,
                   const ConsistencyOptions& o, F fn) {
  const mrpt::poses::CPose2D laser = pose + mrpt::poses::CPose2D(scan.sensorPose.x(), scan.sensorPose.y(), scan.sensorPose.yaw());
  const double max_r = std::min(o.max_range, static_cast<double>(scan.maxRange) - 1e-3);
  for (std::size_t k = 0; k < scan.getScanSize(); ++k) {
    if (!scan.getScanRangeValidity(k)) continue;
    const double r = scan.getScanRange(k);
    if (!(r >= o.min_range && r <= max_r)) continue;
    const double a = laser.phi() + scan.getScanAngle(k);
    fn(Beam{laser.x(), laser.y(), laser.x() + r * std::cos(a), laser.y() + r * std::sin(a)});
  }
}

/// Cells a ray crosses from (x0, y0) up to, not including, the cell of (x1, y1) (Amanatides-Woo).
template <class F>
void trace(double x0, double y0, double x1, double y1, double res, F fn) {
  auto cell = [res](double v) { return static_cast<std::int64_t>(std::floor(v / res)); };
  std::int64_t i = cell(x0), j = cell(y0);
  const std::int64_t ie = cell(x1), je = cell(y1);
  const double dx = x1 - x0, dy = y1 - y0;
  const int si = dx > 0 ? 1 : -1, sj = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double tdx = dx != 0 ? res / std::abs(dx) : inf, tdy = dy != 0 ? res / std::abs(dy) : inf;
  double tx = dx != 0 ? ((si > 0 ? (i + 1) * res - x0 : x0 - i * res) / std::abs(dx)) : inf;
  double ty = dy != 0 ? ((sj > 0 ? (j + 1) * res - y0 : y0 - j * res) / std::abs(dy)) : inf;
  for (int guard = 0; (i != ie || j != je) && guard < 1000000; ++guard) {
    fn(i, j);
    if (tx < ty) i += si, tx += tdx;
    else j += sj, ty += tdy;
  }
}

}  // namespace

ConsistencyReport score_consistency(const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>& scans,
                                    const std::vector<mrpt::poses::CPose2D>& poses, const ConsistencyOptions& o) {
  if (scans.size() != poses.size())
    throw std::invalid_argument("score_consistency: " + std::to_string(scans.size()) + " scans but " +
                                std::to_string(poses.size()) + " poses");
  if (!(o.resolution > 0)) throw std::invalid_argument("score_consistency: resolution must be positive");
  const double res = o.resolution;
  auto cell = [res](double v) { return static_cast<std::int64_t>(std::floor(v / res)); };
  EvidenceGrid grid;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    if (!scans[s]) continue;
    for_each_beam(*scans[s], poses[s], o, [&](const Beam& b) {
      trace(b.x0, b.y0, b.x1, b.y1, res, [&](std::int64_t i, std::int64_t j) { ++grid.at(i, j).passes; });
      ++grid.at(cell(b.x1), cell(b.y1)).hits;
    });
  }
  auto is_free = [&](const EvidenceGrid::Cell* c) {
    return c && c->passes * o.miss_weight > c->hits * o.hit_weight + o.free_margin;
  };
  auto is_occupied = [&](const EvidenceGrid::Cell* c) { return c && c->hits * o.hit_weight > c->passes * o.miss_weight; };
  ConsistencyReport r;
  std::size_t on_free = 0, agree = 0;
  std::vector<ScanConsistency> per_scan;
  const std::size_t stride = static_cast<std::size_t>(std::max(1, o.scan_stride));
  for (std::size_t s = 0; s < scans.size(); s += stride) {
    if (!scans[s]) continue;
    std::size_t n = 0, f = 0;
    for_each_beam(*scans[s], poses[s], o, [&](const Beam& b) {
      const std::int64_t i = cell(b.x1), j = cell(b.y1);
      ++n;
      // Free means the whole 3 x 3 neighbourhood: a beam grazing a wall ends in
      // cells that neighbouring rays cross, yet the wall's other cells hold hits.
      bool free = true;
      for (int dj = -1; dj <= 1 && free; ++dj)
        for (int di = -1; di <= 1 && free; ++di) free = is_free(grid.find(i + di, j + dj));
      f += free;
      bool occ = false;
      for (int dj = -1; dj <= 1 && !occ; ++dj)
        for (int di = -1; di <= 1 && !occ; ++di) occ = is_occupied(grid.find(i + di, j + dj));
      agree += occ;
    });
    r.beams += n;
    on_free += f;
    if (n > 0) per_scan.push_back({s, static_cast<double>(f) / static_cast<double>(n)});
  }
  if (r.beams > 0) {
    r.free_share = static_cast<double>(on_free) / static_cast<double>(r.beams);
    r.agreement = static_cast<double>(agree) / static_cast<double>(r.beams);
  }
  std::stable_sort(per_scan.begin(), per_scan.end(),
                   [](const ScanConsistency& a, const ScanConsistency& b) { return a.free_share > b.free_share; });
  per_scan.resize(std::min(per_scan.size(), o.worst_scans));
  r.worst = std::move(per_scan);
  return r;
}

}  // namespace slam::pose_graph
