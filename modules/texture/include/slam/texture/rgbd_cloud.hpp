#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "slam/io/images.hpp"
#include "slam/kinect/kinect_model.hpp"

namespace slam::texture {

/// A coloured 3-D point; plain so public headers need no PCL.
struct ColorPoint {
  float x = 0, y = 0, z = 0;
  std::uint8_t r = 0, g = 0, b = 0;
  float depth = 0;  ///< distance along the optical axis it was seen at, m
};

struct CloudOptions {
  int stride = 2;
  double min_depth = 0.4, max_depth = 5.0;
};

/// CloudOptions' ini keys ([texture]), each with its one line of doc.
template <class Keys>
void declare_options(Keys& k, CloudOptions& o) {
  k.add("stride", o.stride, "Use every n-th depth pixel in both directions (bounds the work).");
  k.add("min_depth", o.min_depth, "Depth readings nearer than this (m) are dropped.");
  k.add("max_depth", o.max_depth, "Depth readings farther than this (m; noisy, coarse) are dropped.");
}

/// Why pixels were dropped, for the run summary.
struct CloudStats {
  std::size_t pixels = 0;             ///< pixels looked at (after the stride)
  std::size_t invalid_disparity = 0;  ///< dd <= 0 or non-finite depth
  std::size_t out_of_range = 0;       ///< depth outside [min_depth, max_depth]
  std::size_t outside_rgb = 0;        ///< registered RGB pixel outside the colour image
  std::size_t points = 0;
  void add(const CloudStats& o);
};

/// Back-projects one disparity image with its registered colours into the
/// robot body frame (x forward, y left, z up; origin on the floor), using
/// the published depth and registration formulas of `kinect`.
/// `disparity` must be kinect.width x kinect.height.
///
/// The registration formulas hold for a camera at rest. The RGB frame is
/// taken at its own stamp (tens of ms apart; a turning robot moves its view
/// by degrees meanwhile), so with `rgb_motion` (the robot body at the RGB
/// stamp, in the body frame at the disparity stamp) each point is first moved
/// into the depth camera as it stood at the RGB stamp, then registered.
std::vector<ColorPoint> body_cloud(const io::DepthImage16& disparity, const io::ColorImage& rgb,
                                   const kinect::KinectModel& kinect, const CloudOptions& options,
                                   CloudStats* stats = nullptr, const mrpt::poses::CPose3D* rgb_motion = nullptr);
/// The same into `out` (cleared first), so that a caller can reuse its buffer.
void body_cloud(const io::DepthImage16& disparity, const io::ColorImage& rgb, const kinect::KinectModel& kinect,
                const CloudOptions& options, std::vector<ColorPoint>& out, CloudStats* stats = nullptr,
                const mrpt::poses::CPose3D* rgb_motion = nullptr);

}  // namespace slam::texture
