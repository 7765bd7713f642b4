#pragma once
#include <mrpt/poses/CPose3D.h>

#include <cstddef>
#include <string>
#include <vector>

#include "slam/texture/rgbd_cloud.hpp"

namespace slam::texture {

struct FloorOptions {
  /// ransac: fit the floor plane per frame in the body frame (stays right
  /// on ramps, where the robot and its camera tilt with the floor);
  /// height: keep points with |world z| < height_threshold (the report's method).
  std::string method = "ransac";
  double height_threshold = 0.05;  ///< m, height method
  double band = 0.15;              ///< m; ransac fits only points with |body z| < band
  double distance = 0.02;          ///< m; inlier distance to the fitted plane
  double max_tilt_deg = 15.0;      ///< plane normal within this angle of body z
  int iterations = 200;            ///< RANSAC iterations
  int fit_sample = 3000;           ///< at most this many band points feed the fit (inliers use all)
  int min_inliers = 200;           ///< fewer: no floor in this frame
};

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
