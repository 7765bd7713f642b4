#include "keyframes.hpp"

#include <algorithm>
#include <cmath>

#include "slam/scan_matching/scan_points.hpp"

namespace slam::pose_graph {

using mrpt::poses::CPose2D;

std::vector<Point2> thinned_points(const mrpt::obs::CObservation2DRangeScan& scan, const RefineOptions& o,
                                   double voxel) {
  return scan_matching::voxel_filter(scan_matching::scan_points(scan, {o.min_range, o.max_range}), voxel);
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
    const auto pts = scan_matching::scan_points(*scans[i], {o.min_range, o.max_range});
    if (pts.size() < 10) continue;
    Keyframe f;
    f.scan = i, f.init = poses[i];
    f.map_points = scan_matching::voxel_filter(pts, o.grid_resolution);
    f.match_points = scan_matching::voxel_filter(pts, o.match_voxel);
    kf.push_back(std::move(f));
  }
  return kf;
}

}  // namespace slam::pose_graph
