#include "slam/rbpf/map_update.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace slam::rbpf {

void insert_scan(GridMap& map, const ScanGeometry& scan, const mrpt::poses::CPose2D& pose, const MapOptions& o) {
  const double inv_res = 1.0 / map.resolution();
  const double c = std::cos(pose.phi()), s = std::sin(pose.phi());
  // Body point -> world, in cell units.
  auto to_cell = [&](const Point2f& p) {
    return std::pair<double, double>{(pose.x() + c * p.x - s * p.y) * inv_res, (pose.y() + s * p.x + c * p.y) * inv_res};
  };
  const int lo = static_cast<int>(std::lround(o.min_logodds * GridMap::kScale));
  const int hi = static_cast<int>(std::lround(o.max_logodds * GridMap::kScale));
  const int miss = static_cast<int>(std::lround(o.miss_logodds * GridMap::kScale));
  const int hit = static_cast<int>(std::lround(o.hit_logodds * GridMap::kScale));

  // Polygon vertices in cell units.
  thread_local std::vector<std::pair<double, double>> poly;
  poly.clear();
  poly.push_back(to_cell(scan.origin));
  for (const auto& p : scan.free_ends) poly.push_back(to_cell(p));
  double ux0 = poly[0].first, ux1 = ux0, uy0 = poly[0].second, uy1 = uy0;
  for (const auto& [u, w] : poly) {
    ux0 = std::min(ux0, u);
    ux1 = std::max(ux1, u);
    uy0 = std::min(uy0, w);
    uy1 = std::max(uy1, w);
  }
  for (const auto& p : scan.hits) {
    const auto [u, w] = to_cell(p);
    ux0 = std::min(ux0, u);
    ux1 = std::max(ux1, u);
    uy0 = std::min(uy0, w);
    uy1 = std::max(uy1, w);
  }
  map.reserve(static_cast<int>(std::floor(ux0)) - 1, static_cast<int>(std::floor(uy0)) - 1,
              static_cast<int>(std::floor(ux1)) + 1, static_cast<int>(std::floor(uy1)) + 1);

  // Scan-line fill (even-odd, cell centres): collect every edge's crossing of each row centre.
  thread_local std::vector<std::pair<int, double>> crossings;
  crossings.clear();
  const std::size_t n = poly.size();
  if (miss != 0 && n >= 3) {
    for (std::size_t i = 0; i < n; ++i) {
      const auto& a = poly[i];
      const auto& b = poly[(i + 1) % n];
      if (a.second == b.second) continue;
      const double w0 = std::min(a.second, b.second), w1 = std::max(a.second, b.second);
      const int r0 = static_cast<int>(std::ceil(w0 - 0.5)), r1 = static_cast<int>(std::ceil(w1 - 0.5));
      const double slope = (b.first - a.first) / (b.second - a.second);
      for (int r = r0; r < r1; ++r) crossings.emplace_back(r, a.first + (r + 0.5 - a.second) * slope);
    }
    std::sort(crossings.begin(), crossings.end());
    for (std::size_t i = 0; i + 1 < crossings.size(); i += 2) {
      // Rows always hold an even number of crossings; pair them up.
      if (crossings[i].first != crossings[i + 1].first) {
        --i;  // defensive: resynchronise on the next row
        continue;
      }
      const int x0 = static_cast<int>(std::ceil(crossings[i].second - 0.5));
      const int x1 = static_cast<int>(std::ceil(crossings[i + 1].second - 0.5));
      map.add_span(crossings[i].first, x0, x1, miss, lo, hi);
    }
  }

  // Hits, each cell once per scan.
  thread_local std::vector<std::int64_t> cells;
  cells.clear();
  for (const auto& p : scan.hits) {
    const auto [u, w] = to_cell(p);
    const std::int64_t cx = static_cast<std::int64_t>(std::floor(u)), cy = static_cast<std::int64_t>(std::floor(w));
    cells.push_back((cy << 32) | (cx & 0xffffffff));
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  for (const std::int64_t k : cells) {
    const int cy = static_cast<int>(k >> 32), cx = static_cast<int>(static_cast<std::int32_t>(k & 0xffffffff));
    map.add(cx, cy, hit, lo, hi);
  }
}

}  // namespace slam::rbpf
