#include "slam/scan_matching/scan_points.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_set>

namespace slam::scan_matching {

ScanRays::ScanRays(const mrpt::obs::CObservation2DRangeScan& scan) : scan_(scan) {
  const auto& sp = scan.sensorPose;
  origin_ = {sp.x(), sp.y()};
  const std::size_t n = scan.getScanSize();
  cos_.resize(n);
  sin_.resize(n);
  const double step = n > 1 ? scan.aperture / static_cast<double>(n - 1) : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double local = -scan.aperture / 2 + static_cast<double>(i) * step;
    const double angle = sp.yaw() + (scan.rightToLeft ? local : -local);
    cos_[i] = std::cos(angle);
    sin_[i] = std::sin(angle);
  }
}

BeamKind ScanRays::kind(std::size_t i, const RangeLimits& limits) const {
  const double r = scan_.getScanRange(i);
  if (!scan_.getScanRangeValidity(i) || !std::isfinite(r) || r < limits.min_range ||
      r >= static_cast<double>(scan_.maxRange))
    return BeamKind::NoReturn;
  return r > limits.max_range ? BeamKind::BeyondRange : BeamKind::Hit;
}

std::vector<Point2> scan_points(const mrpt::obs::CObservation2DRangeScan& scan, const RangeLimits& limits) {
  const ScanRays rays(scan);
  std::vector<Point2> out;
  out.reserve(rays.size());
  for (std::size_t i = 0; i < rays.size(); ++i)
    if (rays.kind(i, limits) == BeamKind::Hit) out.push_back(rays.at(i, rays.range(i)));
  return out;
}

std::vector<Point2> voxel_filter(const std::vector<Point2>& points, double voxel) {
  std::unordered_set<std::uint64_t> seen;
  std::vector<Point2> out;
  for (const auto& p : points) {
    const auto ix = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(p.x / voxel)));
    const auto iy = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(p.y / voxel)));
    if (seen.insert((std::uint64_t{ix} << 32) | iy).second) out.push_back(p);
  }
  return out;
}

}  // namespace slam::scan_matching
