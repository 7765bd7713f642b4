#include "keyframes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

namespace slam::pose_graph {

using mrpt::poses::CPose2D;

std::vector<Point2> scan_points(const mrpt::obs::CObservation2DRangeScan& scan, const RefineOptions& o) {
  std::vector<Point2> out;
  const CPose2D mount(scan.sensorPose.x(), scan.sensorPose.y(), scan.sensorPose.yaw());
  const double max_r = std::min(o.max_range, static_cast<double>(scan.maxRange) - 1e-3);
  for (std::size_t i = 0; i < scan.getScanSize(); ++i) {
    if (!scan.getScanRangeValidity(i)) continue;
    const double r = scan.getScanRange(i);
    if (!(r >= o.min_range && r <= max_r)) continue;
    const double a = scan.getScanAngle(i);
    const auto p = mount + mrpt::math::TPoint2D(r * std::cos(a), r * std::sin(a));
    out.push_back({p.x, p.y});
  }
  return out;
}

std::vector<Point2> voxel_filter(const std::vector<Point2>& pts, double voxel) {
  std::unordered_set<std::uint64_t> seen;
  std::vector<Point2> out;
  for (const auto& p : pts) {
    const auto ix = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(p.x / voxel)));
    const auto iy = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(p.y / voxel)));
    if (seen.insert((std::uint64_t{ix} << 32) | iy).second) out.push_back(p);
  }
  return out;
}

std::array<double, 4> reach(const std::vector<Point2>& pts, const CPose2D& pose, double margin) {
  std::array<double, 4> box{1e300, 1e300, -1e300, -1e300};
  const double c = std::cos(pose.phi()), s = std::sin(pose.phi());
  for (const auto& p : pts) {
    const double x = c * p.x - s * p.y + pose.x(), y = s * p.x + c * p.y + pose.y();
    box[0] = std::min(box[0], x), box[1] = std::min(box[1], y);
    box[2] = std::max(box[2], x), box[3] = std::max(box[3], y);
  }
  box[0] -= margin, box[1] -= margin, box[2] += margin, box[3] += margin;
  return box;
}

void append_transformed(const std::vector<Point2>& pts, const CPose2D& T, std::vector<Point2>& out) {
  const double c = std::cos(T.phi()), s = std::sin(T.phi());
  for (const auto& p : pts) out.push_back({c * p.x - s * p.y + T.x(), s * p.x + c * p.y + T.y()});
}

std::vector<Keyframe> select_keyframes(const std::vector<CPose2D>& poses, const ScanList& scans,
                                       const RefineOptions& o) {
  std::vector<Keyframe> kf;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!scans[i]) continue;
    if (!kf.empty()) {
      const CPose2D d = poses[i] - kf.back().init;
      if (d.norm() < o.keyframe_distance && std::abs(d.phi()) < o.keyframe_angle) continue;
    }
    auto pts = scan_points(*scans[i], o);
    if (pts.size() < 10) continue;
    Keyframe f;
    f.scan = i, f.init = poses[i];
    f.map_points = voxel_filter(pts, o.grid_resolution);
    f.match_points = voxel_filter(pts, o.match_voxel);
    kf.push_back(std::move(f));
  }
  return kf;
}

}  // namespace slam::pose_graph
