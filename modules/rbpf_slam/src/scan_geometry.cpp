#include "slam/rbpf/scan_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slam::rbpf {

ScanGeometry make_scan_geometry(const mrpt::obs::CObservation2DRangeScan& scan, const MapOptions& map,
                                const MatchOptions& match) {
  ScanGeometry g;
  const auto& sp = scan.sensorPose;
  const double sx = sp.x(), sy = sp.y(), syaw = sp.yaw();
  g.origin = {static_cast<float>(sx), static_cast<float>(sy)};
  const std::size_t n = scan.getScanSize();
  if (n == 0) return g;
  g.free_ends.reserve(n);
  g.hits.reserve(n);
  const double step = n > 1 ? scan.aperture / static_cast<double>(n - 1) : 0.0;
  auto body = [&](double angle, double r) {
    return Point2f{static_cast<float>(sx + r * std::cos(angle)), static_cast<float>(sy + r * std::sin(angle))};
  };
  const double clear = map.max_clear_range > 0 ? map.max_clear_range : std::numeric_limits<double>::infinity();
  const double min_spacing2 = match.beam_min_spacing * match.beam_min_spacing;
  const int stride = std::max(1, match.beam_stride);
  int since_kept = stride;
  Point2f last_kept{1e30f, 1e30f};
  for (std::size_t i = 0; i < n; ++i) {
    const double local = -scan.aperture / 2 + static_cast<double>(i) * step;
    const double angle = syaw + (scan.rightToLeft ? local : -local);
    const double r = scan.getScanRange(i);
    const bool valid = scan.getScanRangeValidity(i) && std::isfinite(r) && r >= map.min_range;
    ++since_kept;
    if (!valid) {
      g.free_ends.push_back(body(angle, std::min(clear, map.invalid_clear_range)));
      continue;
    }
    if (r > map.max_range) {
      g.free_ends.push_back(body(angle, std::min(clear, map.max_range)));
      continue;
    }
    // Free space stops one cell short of the hit so the wall cell is not cleared by the same beam.
    g.free_ends.push_back(body(angle, std::min(clear, std::max(0.0, r - map.resolution))));
    const Point2f end = body(angle, r);
    g.hits.push_back(end);
    if (r <= match.max_range && since_kept >= stride) {
      const float dx = end.x - last_kept.x, dy = end.y - last_kept.y;
      if (dx * dx + dy * dy >= min_spacing2) {
        g.match_points.push_back(end);
        last_kept = end;
        since_kept = 0;
      }
    }
  }
  return g;
}

}  // namespace slam::rbpf
