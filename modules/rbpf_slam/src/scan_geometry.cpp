#include "slam/rbpf_slam/scan_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slam/scan_matching/scan_points.hpp"

namespace slam::rbpf_slam {

using scan_matching::BeamKind;

ScanGeometry make_scan_geometry(const mrpt::obs::CObservation2DRangeScan& scan, const MapOptions& map,
                                const MatchOptions& match) {
  const scan_matching::ScanRays rays(scan);
  const scan_matching::RangeLimits limits{map.min_range, map.max_range};
  ScanGeometry g;
  g.origin = rays.origin();
  const std::size_t n = rays.size();
  g.free_ends.reserve(n);
  g.hits.reserve(n);
  const double clear = map.max_clear_range > 0 ? map.max_clear_range : std::numeric_limits<double>::infinity();
  const double min_spacing2 = match.beam_min_spacing * match.beam_min_spacing;
  const int stride = std::max(1, match.beam_stride);
  int since_kept = stride;
  Point2 last_kept{1e30, 1e30};
  for (std::size_t i = 0; i < n; ++i) {
    ++since_kept;
    const BeamKind kind = rays.kind(i, limits);
    if (kind == BeamKind::NoReturn) {
      g.free_ends.push_back(rays.at(i, std::min(clear, map.invalid_clear_range)));
      continue;
    }
    if (kind == BeamKind::BeyondRange) {
      g.free_ends.push_back(rays.at(i, std::min(clear, map.max_range)));
      continue;
    }
    const double r = rays.range(i);
    // Free space stops one cell short of the hit so the wall cell is not cleared by the same beam.
    g.free_ends.push_back(rays.at(i, std::min(clear, std::max(0.0, r - map.resolution))));
    const Point2 end = rays.at(i, r);
    g.hits.push_back(end);
    if (r <= match.max_range && since_kept >= stride) {
      const double dx = end.x - last_kept.x, dy = end.y - last_kept.y;
      if (dx * dx + dy * dy >= min_spacing2) {
        g.match_points.push_back(end);
        last_kept = end;
        since_kept = 0;
      }
    }
  }
  return g;
}

}  // namespace slam::rbpf_slam
