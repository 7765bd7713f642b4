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
    // Consecutive cells of a ray share a tile: skip the hash lookup then.
    const std::uint64_t k = key(i >> kShift, j >> kShift);
    if (last_ == nullptr || k != last_key_) {
      auto& t = tiles_[k];
      if (t.empty()) t.resize(kSide * kSide);
      last_ = &t, last_key_ = k;
    }
    return (*last_)[static_cast<std::size_t>((j & kMask) * kSide + (i & kMask))];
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
  std::unordered_map<std::uint64_t, std::vector<Cell>> tiles_;  // rehashing keeps the vectors in place
  std::vector<Cell>* last_ = nullptr;
  std::uint64_t last_key_ = 0;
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

namespace {

using ScanPtr = mrpt::obs::CObservation2DRangeScan::ConstPtr;

void add_rays(EvidenceGrid& grid, const ScanPtr& scan, const mrpt::poses::CPose2D& pose, const ConsistencyOptions& o) {
  const double res = o.resolution;
  for_each_beam(*scan, pose, o, [&](const Beam& b) {
    trace(b.x0, b.y0, b.x1, b.y1, res, [&](std::int64_t i, std::int64_t j) { ++grid.at(i, j).passes; });
    ++grid.at(static_cast<std::int64_t>(std::floor(b.x1 / res)), static_cast<std::int64_t>(std::floor(b.y1 / res))).hits;
  });
}

struct Tally {
  std::size_t beams = 0, on_free = 0, agree = 0;
};

/// Beams of one scan that end in free space of `grid` (whole 3 x 3
/// neighbourhood free: a beam grazing a wall ends in cells neighbouring
/// rays cross, yet the wall's other cells hold hits) and next to occupied cells.
Tally tally(const EvidenceGrid& grid, const ScanPtr& scan, const mrpt::poses::CPose2D& pose, const ConsistencyOptions& o) {
  const double res = o.resolution;
  auto is_free = [&](const EvidenceGrid::Cell* c) {
    return c && c->passes * o.miss_weight > c->hits * o.hit_weight + o.free_margin;
  };
  auto is_occupied = [&](const EvidenceGrid::Cell* c) { return c && c->hits * o.hit_weight > c->passes * o.miss_weight; };
  Tally t;
  for_each_beam(*scan, pose, o, [&](const Beam& b) {
    const auto i = static_cast<std::int64_t>(std::floor(b.x1 / res)), j = static_cast<std::int64_t>(std::floor(b.y1 / res));
    ++t.beams;
    bool free = true, occ = false;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        const auto* c = grid.find(i + di, j + dj);
        free = free && is_free(c);
        occ = occ || is_occupied(c);
      }
    t.on_free += free;
    t.agree += occ;
  });
  return t;
}

}  // namespace

ConsistencyReport score_consistency(const std::vector<ScanPtr>& scans, const std::vector<mrpt::poses::CPose2D>& poses,
                                    const ConsistencyOptions& o) {
  if (scans.size() != poses.size())
    throw std::invalid_argument("score_consistency: " + std::to_string(scans.size()) + " scans but " +
                                std::to_string(poses.size()) + " poses");
  if (!(o.resolution > 0)) throw std::invalid_argument("score_consistency: resolution must be positive");
  // The scans used: each one at least min_travel or min_turn from the last.
  std::vector<std::size_t> used;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    if (!scans[s]) continue;
    if (!used.empty()) {
      const mrpt::poses::CPose2D d = poses[used.back()] - poses[s];
      if (d.norm() < o.min_travel && std::abs(d.phi()) < o.min_turn) continue;
    }
    used.push_back(s);
  }
  EvidenceGrid grid;
  for (std::size_t s : used) add_rays(grid, scans[s], poses[s], o);
  ConsistencyReport r;
  r.scans_used = used.size();
  std::size_t on_free = 0, agree = 0;
  std::vector<ScanConsistency> per_scan;
  const std::size_t stride = static_cast<std::size_t>(std::max(1, o.scan_stride));
  for (std::size_t u = 0; u < used.size(); u += stride) {
    const std::size_t s = used[u];
    const Tally t = tally(grid, scans[s], poses[s], o);
    r.beams += t.beams, on_free += t.on_free, agree += t.agree;
    if (t.beams > 0) per_scan.push_back({s, static_cast<double>(t.on_free) / static_cast<double>(t.beams)});
  }
  if (r.beams > 0) {
    r.free_share = static_cast<double>(on_free) / static_cast<double>(r.beams);
    r.agreement = static_cast<double>(agree) / static_cast<double>(r.beams);
  }
  // Local stretches: each scored against its own map only.
  if (o.local_travel > 0 && r.beams > 0) {
    std::size_t local_free = 0, local_beams = 0;
    std::size_t a = 0;
    while (a < used.size()) {
      std::size_t b = a + 1;
      double travel = 0;
      while (b < used.size() && travel < o.local_travel) travel += poses[used[b]].distanceTo(poses[used[b - 1]]), ++b;
      EvidenceGrid local;
      for (std::size_t u = a; u < b; ++u) add_rays(local, scans[used[u]], poses[used[u]], o);
      for (std::size_t u = a; u < b; ++u) {
        if (u % stride != 0) continue;
        const Tally t = tally(local, scans[used[u]], poses[used[u]], o);
        local_free += t.on_free, local_beams += t.beams;
      }
      a = b;
    }
    if (local_beams > 0) r.local_free_share = static_cast<double>(local_free) / static_cast<double>(local_beams);
  }
  std::stable_sort(per_scan.begin(), per_scan.end(),
                   [](const ScanConsistency& x, const ScanConsistency& y) { return x.free_share > y.free_share; });
  per_scan.resize(std::min(per_scan.size(), o.worst_scans));
  r.worst = std::move(per_scan);
  return r;
}

}  // namespace slam::pose_graph
