#pragma once
// Test helper: Kinect frames of a flat textured floor, rendered with the
// published formulas (the inverse of what the texture pipeline does).
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>

#include "slam/io/images.hpp"
#include "slam/kinect/kinect_model.hpp"

namespace slam::texture::test {

using Rgb = std::array<std::uint8_t, 3>;
using FloorColour = std::function<Rgb(double x, double y)>;

struct SyntheticFrame {
  io::DepthImage16 disparity;
  io::ColorImage rgb;
};

/// 0.4 m tiles in four colours: easy to check, hard to fake.
inline Rgb tile_colour(double x, double y) {
  static const Rgb colours[4] = {{200, 40, 40}, {40, 180, 60}, {50, 60, 210}, {230, 220, 90}};
  const long a = static_cast<long>(std::floor(x / 0.4)), b = static_cast<long>(std::floor(y / 0.4));
  return colours[((a % 2 + 2) % 2) + 2 * ((b % 2 + 2) % 2)];
}

/// The floor z = 0 (world) seen by `k` on a robot whose body is at `body_in_world`.
/// Pixels that miss the floor, or see it farther than `max_depth`, get the
/// Kinect's "no reading" disparity 2047. RGB pixels no depth pixel maps to stay magenta.
inline SyntheticFrame render_floor(const kinect::KinectModel& k, const mrpt::poses::CPose3D& body_in_world,
                                   const FloorColour& colour, double max_depth = 6.0) {
  SyntheticFrame f;
  f.disparity.width = f.rgb.width = k.width;
  f.disparity.height = f.rgb.height = k.height;
  f.disparity.pixels.assign(static_cast<std::size_t>(k.width) * k.height, 2047);
  f.rgb.rgb.resize(static_cast<std::size_t>(k.width) * k.height * 3);
  for (std::size_t p = 0; p < f.rgb.rgb.size(); p += 3) {
    f.rgb.rgb[p] = 255;
    f.rgb.rgb[p + 1] = 0;
    f.rgb.rgb[p + 2] = 255;
  }
  const auto cam = body_in_world + k.optical_in_body();
  const auto& rot = cam.getRotationMatrix();
  for (int j = 0; j < k.height; ++j)
    for (int i = 0; i < k.width; ++i) {
      const double ox = (i - k.cx) / k.fx, oy = (j - k.cy) / k.fy;  // optical ray with z = 1
      const double dz = rot(2, 0) * ox + rot(2, 1) * oy + rot(2, 2);
      if (dz >= -1e-9) continue;
      const double depth = -cam.z() / dz;
      if (depth > max_depth) continue;
      const double d = std::round(kinect::KinectModel::disparity_of_depth(depth));
      if (d < 0 || d > 2046) continue;
      f.disparity.pixels[static_cast<std::size_t>(j) * k.width + i] = static_cast<std::uint16_t>(d);
      const double x = cam.x() + depth * (rot(0, 0) * ox + rot(0, 1) * oy + rot(0, 2));
      const double y = cam.y() + depth * (rot(1, 0) * ox + rot(1, 1) * oy + rot(1, 2));
      const long ir = std::lround(kinect::KinectModel::rgb_col(i, kinect::KinectModel::dd_of_disparity(d)));
      const long jr = std::lround(kinect::KinectModel::rgb_row(j));
      if (ir < 0 || jr < 0 || ir >= k.width || jr >= k.height) continue;
      const Rgb c = colour(x, y);
      auto* px = &f.rgb.rgb[(static_cast<std::size_t>(jr) * k.width + ir) * 3];
      px[0] = c[0];
      px[1] = c[1];
      px[2] = c[2];
    }
  return f;
}

}  // namespace slam::texture::test
