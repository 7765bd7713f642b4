#include "slam/texture/floor_filter.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace slam::texture {
namespace {

void by_height(const std::vector<ColorPoint>& body, const mrpt::poses::CPose3D& pose, double threshold,
               std::vector<ColorPoint>& out) {
  for (const auto& p : body) {
    const auto w = pose.composePoint(mrpt::math::TPoint3D(p.x, p.y, p.z));
    if (std::abs(w.z) < threshold) out.push_back(p);
  }
}

FloorPlane fit_plane(const std::vector<ColorPoint>& body, const FloorOptions& o) {
  // One pass finds the band; its indices are kept per thread (no per-frame allocation).
  thread_local std::vector<std::uint32_t> in_band;
  in_band.clear();
  for (std::size_t i = 0; i < body.size(); ++i)
    if (std::abs(body[i].z) < o.band) in_band.push_back(static_cast<std::uint32_t>(i));
  FloorPlane plane;
  if (in_band.size() < static_cast<std::size_t>(std::max(3, o.min_inliers))) return plane;
  // An even subsample of the band bounds the fit's cost; inliers are counted on all points afterwards.
  const std::size_t step =
      std::max<std::size_t>(1, in_band.size() / static_cast<std::size_t>(std::max(3, o.fit_sample)));
  pcl::PointCloud<pcl::PointXYZ>::Ptr band(new pcl::PointCloud<pcl::PointXYZ>);
  band->reserve(in_band.size() / step + 1);
  for (std::size_t k = 0; k < in_band.size(); k += step) {
    const auto& p = body[in_band[k]];
    band->push_back(pcl::PointXYZ(p.x, p.y, p.z));
  }

  // RANSAC reports degenerate samples ("too similar or collinear") as errors on
  // stderr, hundreds per run; they are normal here, so PCL is told to be quiet.
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  pcl::SACSegmentation<pcl::PointXYZ> seg;  // fixed seed (random = false): deterministic
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(Eigen::Vector3f(0, 0, 1));
  seg.setEpsAngle(o.max_tilt_deg * M_PI / 180.0);
  seg.setDistanceThreshold(o.distance);
  seg.setMaxIterations(o.iterations);
  seg.setInputCloud(band);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients c;
  seg.segment(inliers, c);
  if (c.values.size() != 4 || inliers.indices.size() < 3) return plane;
  double nx = c.values[0], ny = c.values[1], nz = c.values[2], d = c.values[3];
  const double norm = std::sqrt(nx * nx + ny * ny + nz * nz);
  if (!(norm > 0)) return plane;
  const double sign = nz < 0 ? -1.0 : 1.0;  // normal up
  plane.nx = sign * nx / norm;
  plane.ny = sign * ny / norm;
  plane.nz = sign * nz / norm;
  plane.d = sign * d / norm;
  // The refined fit may leave the allowed tilt; then this is not the floor.
  plane.found = std::acos(std::min(1.0, plane.nz)) <= o.max_tilt_deg * M_PI / 180.0 + 1e-6;
  return plane;
}

}  // namespace

FloorPlane fit_floor_plane(const std::vector<ColorPoint>& body, const FloorOptions& o) { return fit_plane(body, o); }

std::vector<ColorPoint> select_floor(const std::vector<ColorPoint>& body, const mrpt::poses::CPose3D& body_in_world,
                                     const FloorOptions& o, FloorPlane* plane_out) {
  std::vector<ColorPoint> out;
  select_floor(body, body_in_world, o, out, plane_out);
  return out;
}

void select_floor(const std::vector<ColorPoint>& body, const mrpt::poses::CPose3D& body_in_world,
                  const FloorOptions& o, std::vector<ColorPoint>& out, FloorPlane* plane_out) {
  out.clear();
  if (o.method == "height") return by_height(body, body_in_world, o.height_threshold, out);
  if (o.method != "ransac") throw std::invalid_argument("floor method must be ransac or height, not " + o.method);
  const FloorPlane plane = fit_plane(body, o);
  if (plane_out) *plane_out = plane;
  if (!plane.found) return;
  out.reserve(body.size());
  for (const auto& p : body) {
    const double dist = plane.nx * p.x + plane.ny * p.y + plane.nz * p.z + plane.d;
    if (std::abs(dist) >= o.distance) continue;
    ColorPoint q = p;  // onto the plane: removes the depth noise across it
    q.x = static_cast<float>(p.x - dist * plane.nx);
    q.y = static_cast<float>(p.y - dist * plane.ny);
    q.z = static_cast<float>(p.z - dist * plane.nz);
    out.push_back(q);
  }
  if (out.size() < static_cast<std::size_t>(o.min_inliers)) out.clear();
}

}  // namespace slam::texture
