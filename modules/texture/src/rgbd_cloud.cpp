#include "slam/texture/rgbd_cloud.hpp"

#include <mrpt/math/CMatrixFixed.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace slam::texture {

void CloudStats::add(const CloudStats& o) {
  pixels += o.pixels;
  invalid_disparity += o.invalid_disparity;
  out_of_range += o.out_of_range;
  outside_rgb += o.outside_rgb;
  points += o.points;
}

std::vector<ColorPoint> body_cloud(const io::DepthImage16& disparity, const io::ColorImage& rgb,
                                   const kinect::KinectModel& k, const CloudOptions& o, CloudStats* stats,
                                   const mrpt::poses::CPose3D* rgb_motion) {
  std::vector<ColorPoint> out;
  body_cloud(disparity, rgb, k, o, out, stats, rgb_motion);
  return out;
}

namespace {

/// dd and depth of one disparity, by the same expressions as kinect::KinectModel's.
struct DisparityEntry {
  double dd, depth;
};

/// The 11-bit disparities' entries, evaluated once; larger values (none in Kinect data) take the slow path.
const std::vector<DisparityEntry>& disparity_table() {
  static const std::vector<DisparityEntry> table = [] {
    std::vector<DisparityEntry> t(2048);
    for (std::size_t d = 0; d < t.size(); ++d) {
      t[d].dd = kinect::KinectModel::dd_of_disparity(static_cast<double>(d));
      t[d].depth = 1.03 / t[d].dd;
    }
    return t;
  }();
  return table;
}

inline DisparityEntry disparity_entry(const std::vector<DisparityEntry>& table, std::uint16_t d) {
  if (d < table.size()) return table[d];
  const double dd = kinect::KinectModel::dd_of_disparity(d);
  return {dd, 1.03 / dd};
}

/// The body <- optical rotation and translation (applied by hand in the loop: hot path) and,
/// with rgb_motion, the depth camera at the RGB stamp in the depth camera at the disparity
/// stamp (q' = R^T (q - t)).
struct CloudGeometry {
  mrpt::math::CMatrixDouble33 rot;
  double t[3] = {0, 0, 0};
  bool moved = false;
  mrpt::math::CMatrixDouble33 mr;
  double mt[3] = {0, 0, 0};
};

CloudGeometry cloud_geometry(const kinect::KinectModel& k, const mrpt::poses::CPose3D* rgb_motion) {
  CloudGeometry g;
  const auto pose = k.optical_in_body();
  g.rot = pose.getRotationMatrix();
  g.t[0] = pose.x(), g.t[1] = pose.y(), g.t[2] = pose.z();
  g.moved = rgb_motion != nullptr;
  if (g.moved) {
    const auto m = -pose + (*rgb_motion + pose);
    g.mr = m.getRotationMatrix();
    g.mt[0] = m.x(), g.mt[1] = m.y(), g.mt[2] = m.z();
  }
  return g;
}

/// The registered RGB pixel (ir, jc) of the depth-camera point q seen in column i (dd its
/// disparity term, jr the registered row of its image row); false when it falls behind the
/// moved camera or outside the colour image.
inline bool rgb_pixel(const CloudGeometry& g, const kinect::KinectModel& k, const io::ColorImage& rgb,
                      const mrpt::math::TPoint3D& q, int i, double dd, long jr, long& ir, long& jc) {
  jc = jr;
  if (g.moved) {
    const double ax = q.x - g.mt[0], ay = q.y - g.mt[1], az = q.z - g.mt[2];
    const double qx = g.mr(0, 0) * ax + g.mr(1, 0) * ay + g.mr(2, 0) * az;
    const double qy = g.mr(0, 1) * ax + g.mr(1, 1) * ay + g.mr(2, 1) * az;
    const double qz = g.mr(0, 2) * ax + g.mr(1, 2) * ay + g.mr(2, 2) * az;
    if (!(qz > 1e-6)) return false;
    ir = std::lround(kinect::KinectModel::rgb_col(k.fx * qx / qz + k.cx, 1.03 / qz));
    jc = std::lround(kinect::KinectModel::rgb_row(k.fy * qy / qz + k.cy));
  } else {
    ir = std::lround(kinect::KinectModel::rgb_col(i, dd));
  }
  return ir >= 0 && jc >= 0 && ir < rgb.width && jc < rgb.height;
}

/// The depth-camera point q in the body frame, with the colour of RGB pixel (ir, jc).
inline ColorPoint body_point(const CloudGeometry& g, const mrpt::math::TPoint3D& q, double depth,
                             const io::ColorImage& rgb, long ir, long jc) {
  ColorPoint p;
  p.x = static_cast<float>(g.rot(0, 0) * q.x + g.rot(0, 1) * q.y + g.rot(0, 2) * q.z + g.t[0]);
  p.y = static_cast<float>(g.rot(1, 0) * q.x + g.rot(1, 1) * q.y + g.rot(1, 2) * q.z + g.t[1]);
  p.z = static_cast<float>(g.rot(2, 0) * q.x + g.rot(2, 1) * q.y + g.rot(2, 2) * q.z + g.t[2]);
  const std::uint8_t* c = rgb.at(static_cast<int>(ir), static_cast<int>(jc));
  p.r = c[0];
  p.g = c[1];
  p.b = c[2];
  p.depth = static_cast<float>(depth);
  return p;
}

}  // namespace

void body_cloud(const io::DepthImage16& disparity, const io::ColorImage& rgb, const kinect::KinectModel& k,
                const CloudOptions& o, std::vector<ColorPoint>& out, CloudStats* stats,
                const mrpt::poses::CPose3D* rgb_motion) {
  if (disparity.width != k.width || disparity.height != k.height)
    throw std::invalid_argument("disparity image is " + std::to_string(disparity.width) + "x" +
                                std::to_string(disparity.height) + ", the Kinect model expects " +
                                std::to_string(k.width) + "x" + std::to_string(k.height));
  const int stride = std::max(1, o.stride);
  const CloudGeometry g = cloud_geometry(k, rgb_motion);
  const auto& table = disparity_table();
  thread_local std::vector<double> col_factor;
  col_factor.resize(static_cast<std::size_t>(k.width));
  for (int i = 0; i < k.width; i += stride) col_factor[static_cast<std::size_t>(i)] = (i - k.cx) / k.fx;

  CloudStats s;
  out.clear();
  out.reserve(static_cast<std::size_t>(k.width / stride + 1) * (k.height / stride + 1));
  for (int j = 0; j < k.height; j += stride) {
    const long jr = std::lround(kinect::KinectModel::rgb_row(j));
    const double row_factor = (j - k.cy) / k.fy;
    const std::uint16_t* drow = &disparity.pixels[static_cast<std::size_t>(j) * disparity.width];
    for (int i = 0; i < k.width; i += stride) {
      ++s.pixels;
      const DisparityEntry e = disparity_entry(table, drow[i]);
      if (!(e.dd > 0) || !std::isfinite(e.depth)) {
        ++s.invalid_disparity;
        continue;
      }
      if (e.depth < o.min_depth || e.depth > o.max_depth) {
        ++s.out_of_range;
        continue;
      }
      const mrpt::math::TPoint3D q(col_factor[static_cast<std::size_t>(i)] * e.depth, row_factor * e.depth, e.depth);
      long ir, jc;
      if (!rgb_pixel(g, k, rgb, q, i, e.dd, jr, ir, jc)) {
        ++s.outside_rgb;
        continue;
      }
      out.push_back(body_point(g, q, e.depth, rgb, ir, jc));
    }
  }
  s.points = out.size();
  if (stats) stats->add(s);
}

}  // namespace slam::texture
