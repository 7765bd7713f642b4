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

void body_cloud(const io::DepthImage16& disparity, const io::ColorImage& rgb, const kinect::KinectModel& k,
                const CloudOptions& o, std::vector<ColorPoint>& out, CloudStats* stats,
                const mrpt::poses::CPose3D* rgb_motion) {
  if (disparity.width != k.width || disparity.height != k.height)
    throw std::invalid_argument("disparity image is " + std::to_string(disparity.width) + "x" +
                                std::to_string(disparity.height) + ", the Kinect model expects " +
                                std::to_string(k.width) + "x" + std::to_string(k.height));
  const int stride = std::max(1, o.stride);
  // The body <- optical rotation and translation, applied by hand in the loop (hot path).
  const auto pose = k.optical_in_body();
  const auto& rot = pose.getRotationMatrix();
  const double tx = pose.x(), ty = pose.y(), tz = pose.z();
  // The depth camera at the RGB stamp, in the depth camera at the disparity stamp: q' = R^T (q - t).
  const bool moved = rgb_motion != nullptr;
  mrpt::math::CMatrixDouble33 mr;
  double mt[3] = {0, 0, 0};
  if (moved) {
    const auto m = -pose + (*rgb_motion + pose);
    mr = m.getRotationMatrix();
    mt[0] = m.x(), mt[1] = m.y(), mt[2] = m.z();
  }

  // Per-pixel constants: the same expressions as kinect::KinectModel's, evaluated once.
  // Disparities are 11-bit; larger values (none in Kinect data) take the slow path.
  struct DisparityEntry {
    double dd, depth;
  };
  static const std::vector<DisparityEntry> by_disparity = [] {
    std::vector<DisparityEntry> t(2048);
    for (std::size_t d = 0; d < t.size(); ++d) {
      t[d].dd = kinect::KinectModel::dd_of_disparity(static_cast<double>(d));
      t[d].depth = 1.03 / t[d].dd;
    }
    return t;
  }();
  thread_local std::vector<double> col_factor;
  col_factor.resize(static_cast<std::size_t>(k.width));
  for (int i = 0; i < k.width; i += stride) col_factor[static_cast<std::size_t>(i)] = (i - k.cx) / k.fx;

  CloudStats s;
  out.clear();
  out.reserve(static_cast<std::size_t>(k.width / stride + 1) * (k.height / stride + 1));
  for (int j = 0; j < k.height; j += stride) {
    const double row_rgb = kinect::KinectModel::rgb_row(j);
    const long jr = std::lround(row_rgb);
    const double row_factor = (j - k.cy) / k.fy;
    const std::uint16_t* drow = &disparity.pixels[static_cast<std::size_t>(j) * disparity.width];
    for (int i = 0; i < k.width; i += stride) {
      ++s.pixels;
      const std::uint16_t d = drow[i];
      double dd, depth;
      if (d < by_disparity.size()) {
        dd = by_disparity[d].dd;
        depth = by_disparity[d].depth;
      } else {
        dd = kinect::KinectModel::dd_of_disparity(d);
        depth = 1.03 / dd;
      }
      if (!(dd > 0) || !std::isfinite(depth)) {
        ++s.invalid_disparity;
        continue;
      }
      if (depth < o.min_depth || depth > o.max_depth) {
        ++s.out_of_range;
        continue;
      }
      const mrpt::math::TPoint3D q(col_factor[static_cast<std::size_t>(i)] * depth, row_factor * depth, depth);
      long ir, jc = jr;
      if (moved) {
        const double ax = q.x - mt[0], ay = q.y - mt[1], az = q.z - mt[2];
        const double qx = mr(0, 0) * ax + mr(1, 0) * ay + mr(2, 0) * az;
        const double qy = mr(0, 1) * ax + mr(1, 1) * ay + mr(2, 1) * az;
        const double qz = mr(0, 2) * ax + mr(1, 2) * ay + mr(2, 2) * az;
        if (!(qz > 1e-6)) {
          ++s.outside_rgb;
          continue;
        }
        ir = std::lround(kinect::KinectModel::rgb_col(k.fx * qx / qz + k.cx, 1.03 / qz));
        jc = std::lround(kinect::KinectModel::rgb_row(k.fy * qy / qz + k.cy));
      } else {
        ir = std::lround(kinect::KinectModel::rgb_col(i, dd));
      }
      if (ir < 0 || jc < 0 || ir >= rgb.width || jc >= rgb.height) {
        ++s.outside_rgb;
        continue;
      }
      ColorPoint p;
      p.x = static_cast<float>(rot(0, 0) * q.x + rot(0, 1) * q.y + rot(0, 2) * q.z + tx);
      p.y = static_cast<float>(rot(1, 0) * q.x + rot(1, 1) * q.y + rot(1, 2) * q.z + ty);
      p.z = static_cast<float>(rot(2, 0) * q.x + rot(2, 1) * q.y + rot(2, 2) * q.z + tz);
      const std::uint8_t* c = rgb.at(static_cast<int>(ir), static_cast<int>(jc));
      p.r = c[0];
      p.g = c[1];
      p.b = c[2];
      p.depth = static_cast<float>(depth);
      out.push_back(p);
    }
  }
  s.points = out.size();
  if (stats) stats->add(s);
}

}  // namespace slam::texture
