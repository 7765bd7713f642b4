#include "slam/rbpf_slam/map_update.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

namespace slam::rbpf_slam {

namespace {

using Vertex = std::pair<double, double>;  // cell units

/// Scan-line fill (even-odd, cell centres) of the polygon rows [row0, row1):
/// every edge's crossings of the row centres, bucketed by row (a counting
/// pass, then a filling pass), so only the few crossings of one row need sorting.
void fill_polygon(GridMap& map, const std::vector<Vertex>& poly, int row0, int row1, int delta, int lo, int hi) {
  thread_local std::vector<int> start, fill;
  thread_local std::vector<double> xs;
  const std::size_t n = poly.size(), rows = static_cast<std::size_t>(row1 - row0);
  start.assign(rows + 1, 0);
  auto edge_rows = [&](const Vertex& a, const Vertex& b, int& r0, int& r1) {
    r0 = ceil_int(std::min(a.second, b.second) - 0.5);
    r1 = ceil_int(std::max(a.second, b.second) - 0.5);
  };
  for (std::size_t i = 0; i < n; ++i) {
    int r0, r1;
    edge_rows(poly[i], poly[i + 1 == n ? 0 : i + 1], r0, r1);
    for (int r = r0; r < r1; ++r) ++start[static_cast<std::size_t>(r - row0) + 1];
  }
  for (std::size_t r = 0; r < rows; ++r) start[r + 1] += start[r];
  xs.resize(static_cast<std::size_t>(start[rows]));
  fill.assign(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = poly[i];
    const auto& b = poly[i + 1 == n ? 0 : i + 1];
    int r0, r1;
    edge_rows(a, b, r0, r1);
    if (r1 <= r0) continue;
    const double slope = (b.first - a.first) / (b.second - a.second);
    for (int r = r0; r < r1; ++r)
      xs[static_cast<std::size_t>(fill[static_cast<std::size_t>(r - row0)]++)] = a.first + (r + 0.5 - a.second) * slope;
  }
  for (std::size_t r = 0; r < rows; ++r) {
    double* b = xs.data() + start[r];
    double* e = xs.data() + start[r + 1];
    std::sort(b, e);
    // Rows always hold an even number of crossings; pair them up.
    for (double* q = b; q + 1 < e; q += 2)
      map.add_span(row0 + static_cast<int>(r), ceil_int(q[0] - 0.5), ceil_int(q[1] - 0.5), delta, lo, hi);
  }
}

/// One hit per cell per scan: an open-addressing set of the cells hit so far
/// (a sort would cost more than the writes). The order of the writes does
/// not matter: every cell is independent.
void add_hits(GridMap& map, const std::vector<Vertex>& cells, int delta, int lo, int hi) {
  thread_local std::vector<std::uint64_t> seen;
  std::size_t size = 1024;
  while (size < 2 * cells.size()) size *= 2;
  constexpr std::uint64_t kEmpty = ~0ULL;
  seen.assign(size, kEmpty);
  for (const auto& [u, w] : cells) {
    const int cx = floor_int(u), cy = floor_int(w);
    // Key: both coordinates with the sign bit flipped; kEmpty would be cx = cy = INT_MAX.
    const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cy) ^ 0x80000000u) << 32) |
                              (static_cast<std::uint32_t>(cx) ^ 0x80000000u);
    std::size_t h = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> 40) & (size - 1);
    while (seen[h] != kEmpty && seen[h] != key) h = (h + 1) & (size - 1);
    if (seen[h] == key) continue;
    seen[h] = key;
    map.add(cx, cy, delta, lo, hi);
  }
}

}  // namespace

std::int16_t pack_hit_offset(double fx, double fy) {
  const int qx = static_cast<int>(std::lround(std::clamp(fx, -0.5, 0.5) * 254));
  const int qy = static_cast<int>(std::lround(std::clamp(fy, -0.5, 0.5) * 254));
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((qx & 0xff) | ((qy & 0xff) << 8)));
}

void unpack_hit_offset(std::int16_t v, double& fx, double& fy) {
  const auto u = static_cast<std::uint16_t>(v);
  fx = static_cast<std::int8_t>(u & 0xff) / 254.0;
  fy = static_cast<std::int8_t>(u >> 8) / 254.0;
}

namespace {

/// Running mean of the end points in each hit cell; `map` is read before the hits are added.
void record_hit_means(const GridMap& map, GridMap& means, const std::vector<Vertex>& cells) {
  constexpr double kWeight = 0.25;
  for (const auto& [u, w] : cells) {
    const int cx = floor_int(u), cy = floor_int(w);
    double fx = u - cx - 0.5, fy = w - cy - 0.5;
    if (map.at(cx, cy) > 0) {
      double mx, my;
      unpack_hit_offset(means.at(cx, cy), mx, my);
      fx = mx + kWeight * (fx - mx), fy = my + kWeight * (fy - my);
    }
    means.set(cx, cy, pack_hit_offset(fx, fy));
  }
}

}  // namespace

void insert_scan(GridMap& map, const ScanGeometry& scan, const mrpt::poses::CPose2D& pose, const MapOptions& o) {
  insert_scan(map, nullptr, scan, pose, o);
}

void insert_scan(GridMap& map, GridMap* hit_means, const ScanGeometry& scan, const mrpt::poses::CPose2D& pose,
                 const MapOptions& o) {
  const double inv_res = 1.0 / map.resolution();
  const double c = std::cos(pose.phi()), s = std::sin(pose.phi());
  // Body point -> world, in cell units.
  auto to_cell = [&](const Point2& p) {
    return Vertex{(pose.x() + c * p.x - s * p.y) * inv_res, (pose.y() + s * p.x + c * p.y) * inv_res};
  };
  const int lo = static_cast<int>(std::lround(o.min_logodds * GridMap::kScale));
  const int hi = static_cast<int>(std::lround(o.max_logodds * GridMap::kScale));
  const int miss = static_cast<int>(std::lround(o.miss_logodds * GridMap::kScale));
  const int hit = static_cast<int>(std::lround(o.hit_logodds * GridMap::kScale));

  // The visible polygon (lidar, free ends) and the hits, in cell units.
  thread_local std::vector<Vertex> poly, hits;
  poly.clear();
  poly.push_back(to_cell(scan.origin));
  for (const auto& p : scan.free_ends) poly.push_back(to_cell(p));
  hits.clear();
  for (const auto& p : scan.hits) hits.push_back(to_cell(p));
  double ux0 = poly[0].first, ux1 = ux0, uy0 = poly[0].second, uy1 = uy0;
  for (const auto* v : {&poly, &hits})
    for (const auto& [u, w] : *v) {
      ux0 = std::min(ux0, u), ux1 = std::max(ux1, u);
      uy0 = std::min(uy0, w), uy1 = std::max(uy1, w);
    }
  map.reserve(floor_int(ux0) - 1, floor_int(uy0) - 1, floor_int(ux1) + 1, floor_int(uy1) + 1);
  const int row0 = ceil_int(uy0 - 0.5), row1 = ceil_int(uy1 - 0.5);
  if (miss != 0 && poly.size() >= 3 && row1 > row0) fill_polygon(map, poly, row0, row1, miss, lo, hi);
  if (hit_means) record_hit_means(map, *hit_means, hits);
  add_hits(map, hits, hit, lo, hi);
}

GridMap map_from_trajectory(const std::vector<mrpt::obs::CObservation2DRangeScan::Ptr>& scans,
                            const std::vector<mrpt::poses::CPose2D>& poses, const MapOptions& map,
                            const MatchOptions& match, double min_distance, double min_angle,
                            const GridMap* base) {
  if (scans.size() != poses.size()) throw std::invalid_argument("map_from_trajectory: one pose per scan is needed");
  GridMap grid = base ? *base : GridMap(map.resolution);
  const mrpt::poses::CPose2D* last = nullptr;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    if (last) {
      const mrpt::poses::CPose2D d = poses[i] - *last;
      if (std::hypot(d.x(), d.y()) < min_distance && std::abs(d.phi()) < min_angle) continue;
    }
    insert_scan(grid, make_scan_geometry(*scans[i], map, match), poses[i], map);
    last = &poses[i];
  }
  return grid;
}

}  // namespace slam::rbpf_slam
