#pragma once
#include <mrpt/poses/CPose3D.h>

#include <cstddef>
#include <string>
#include <vector>

#include "slam/texture/rgbd_cloud.hpp"

namespace slam::texture {

struct FloorOptions {
  std::string method = "ransac";
  double height_threshold = 0.05;
  double band = 0.15, distance = 0.02, max_tilt_deg = 15.0;
  int iterations = 200;    ///< RANSAC iterations
  int fit_sample = 3000;   ///< at most this many band points feed the fit (inliers use all)
  int min_inliers = 200;   ///< fewer: no floor in this frame
};

/// FloorOptions' ini keys ([texture]), each with its one line of doc.
template <class Keys>
void declare_options(Keys& k, FloorOptions& o) {
  k.choice("floor_method", o.method, {"ransac", "height"}, "ransac: fit the floor plane per frame in the body frame (right on ramps, where the camera tilts with the floor); height: |world z| < height_threshold (the report's method).");
  k.add("height_threshold", o.height_threshold, "Height method: floor points have |z| below this (m).");
  k.add("ransac_band", o.band, "RANSAC fits points with |body z| below this (m).");
  k.add("ransac_distance", o.distance, "RANSAC inlier distance to the plane (m).");
  k.add("ransac_max_tilt_deg", o.max_tilt_deg, "Floor plane normal within this of body z.");
}

/// The plane n . p + d = 0 (|n| = 1, n_z > 0), in the body frame.
struct FloorPlane {
  bool found = false;
  double nx = 0, ny = 0, nz = 1, d = 0;
};

/// The RANSAC floor plane of one frame (body frame), as select_floor's ransac
/// method fits it; its inliers are the points with |n . p + d| < distance.
FloorPlane fit_floor_plane(const std::vector<ColorPoint>& body, const FloorOptions& options);

/// Picks the floor points of one frame. `body` is in the body frame,
/// `body_in_world` the robot pose (for the height method). With ransac the
/// returned points are projected onto the fitted plane (still body frame);
/// with height they are returned unchanged. Deterministic.
std::vector<ColorPoint> select_floor(const std::vector<ColorPoint>& body, const mrpt::poses::CPose3D& body_in_world,
                                     const FloorOptions& options, FloorPlane* plane = nullptr);
/// The same into `out` (cleared first), so that a caller can reuse its buffer.
void select_floor(const std::vector<ColorPoint>& body, const mrpt::poses::CPose3D& body_in_world,
                  const FloorOptions& options, std::vector<ColorPoint>& out, FloorPlane* plane = nullptr);

}  // namespace slam::texture
