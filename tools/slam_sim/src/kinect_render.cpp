#include "slam/sim/kinect_render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "slam/sim/sensors.hpp"

namespace slam::sim {
namespace {

using kinect::KinectModel;

/// Disparity of a depth as written to the PNG (without noise).
double rounded_disparity(double depth) { return std::round(kinect::KinectModel::disparity_of_depth(depth)); }

V3 pixel_ray(const kinect::KinectModel& k, const Rigid& cam, double i, double j) {
  return cam.rotate({(i - k.cx) / k.fx, (j - k.cy) / k.fy, 1.0});
}

}  // namespace

mrpt::poses::CPose3D optical_pose(const mrpt::poses::CPose3D& body, const kinect::KinectModel& k) {
  return body + k.optical_in_body();
}

io::DepthImage16 render_disparity(const Scene& scene, const kinect::KinectModel& k, const mrpt::poses::CPose3D& body,
                                  const KinectOptions& o, std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  const Rigid cam = to_rigid(optical_pose(body, k));
  io::DepthImage16 img;
  img.width = k.width;
  img.height = k.height;
  img.pixels.assign(static_cast<std::size_t>(k.width) * k.height, kInvalidDisparity);
  for (int j = 0; j < k.height; ++j) {
    for (int i = 0; i < k.width; ++i) {
      const double noise = o.disparity_noise > 0 ? N(rng) : 0.0;  // drawn for every pixel whatever it hits
      const Hit hit = scene.cast(cam.t, pixel_ray(k, cam, i, j), o.max_depth);
      if (!hit || hit.t < o.min_depth) continue;
      const double d = std::round(kinect::KinectModel::disparity_of_depth(hit.t) + o.disparity_noise * noise);
      if (d < 0 || d >= kInvalidDisparity) continue;
      img.pixels[static_cast<std::size_t>(j) * k.width + i] = static_cast<std::uint16_t>(d);
    }
  }
  return img;
}

namespace {

/// An RGB image being rendered: colours, the depth seen at each pixel and whether it has one yet.
struct RgbCanvas {
  io::ColorImage img;
  std::vector<double> zbuf;
  std::vector<std::uint8_t> filled;
  RgbCanvas(int w, int h)
      : zbuf(static_cast<std::size_t>(w) * h, std::numeric_limits<double>::infinity()),
        filled(static_cast<std::size_t>(w) * h, 0) {
    img.width = w;
    img.height = h;
    img.rgb.assign(static_cast<std::size_t>(w) * h * 3, 0);
  }
  void put(int c, int r, Rgb col) {
    std::uint8_t* p = &img.rgb[(static_cast<std::size_t>(r) * img.width + c) * 3];
    p[0] = col.r;
    p[1] = col.g;
    p[2] = col.b;
  }
};

constexpr double kFar = 1000.0;

/// 1. Splat each depth ray to its registered pixel, nearest wins. Valid depths use the dd of
///    the rounded disparity, exactly what a consumer computes from the PNG.
void splat_depth_rays(const Scene& scene, const kinect::KinectModel& k, const Rigid& cam, const KinectOptions& o,
                      RgbCanvas& out) {
  const int w = k.width, h = k.height;
  for (int j = 0; j < h; ++j) {
    const int r = static_cast<int>(std::lround(kinect::KinectModel::rgb_row(j)));
    if (r < 0 || r >= h) continue;
    for (int i = 0; i < w; ++i) {
      const Hit hit = scene.cast(cam.t, pixel_ray(k, cam, i, j), kFar);
      const double depth = hit ? hit.t : std::numeric_limits<double>::infinity();
      double dd = 0;  // infinitely far
      if (hit && hit.t >= o.min_depth && hit.t <= o.max_depth)
        dd = kinect::KinectModel::dd_of_disparity(rounded_disparity(hit.t));
      else if (hit)
        dd = 1.03 / hit.t;
      const int c = static_cast<int>(std::lround(kinect::KinectModel::rgb_col(i, dd)));
      if (c < 0 || c >= w) continue;
      const std::size_t px = static_cast<std::size_t>(r) * w + c;
      if (depth < out.zbuf[px] || !out.filled[px]) {
        out.zbuf[px] = depth;
        out.filled[px] = 1;
        out.put(c, r, hit ? hit.color : kBackground);
      }
    }
  }
}

/// 2. Fill the rest: invert the registration for the pixel (the column depends on dd, so
///    iterate from a neighbour's dd) and cast that ray.
void fill_unsplatted(const Scene& scene, const kinect::KinectModel& k, const Rigid& cam, RgbCanvas& out) {
  const int w = k.width, h = k.height;
  const double s = 585.051 / 526.37;
  for (int r = 0; r < h; ++r) {
    const double j = (r * 585.051 - 16662.0) / 526.37;
    double dd = 1.03 / 2.0;
    for (int c = 0; c < w; ++c) {
      const std::size_t px = static_cast<std::size_t>(r) * w + c;
      if (out.filled[px]) {
        if (std::isfinite(out.zbuf[px])) dd = 1.03 / out.zbuf[px];
        continue;
      }
      Hit hit;
      for (int it = 0; it < 3; ++it) {
        const double i = c * s - (19276.0 - 4.5 * 1750.46 * dd) / 526.37;
        hit = scene.cast(cam.t, pixel_ray(k, cam, i, j), kFar);
        const double next = hit ? 1.03 / hit.t : 0.0;
        if (std::abs(next - dd) < 1e-4) break;
        dd = next;
      }
      out.put(c, r, hit ? hit.color : kBackground);
    }
  }
}

}  // namespace

io::ColorImage render_rgb(const Scene& scene, const kinect::KinectModel& k, const mrpt::poses::CPose3D& body,
                          const KinectOptions& o) {
  const Rigid cam = to_rigid(optical_pose(body, k));
  RgbCanvas canvas(k.width, k.height);
  splat_depth_rays(scene, k, cam, o, canvas);
  fill_unsplatted(scene, k, cam, canvas);
  return std::move(canvas.img);
}

}  // namespace slam::sim
