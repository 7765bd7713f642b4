#pragma once
#include <mrpt/math/TPoint3D.h>
#include <mrpt/poses/CPose3D.h>

namespace slam::kinect {

/// The course Kinect: published depth formula, RGB registration, pinhole
/// intrinsics of the depth camera and its mounting on the robot body.
/// Pixel coordinates: i is the column (0..639), j the row (0..479).
/// Optical frame: z forward, x right, y down.
struct KinectModel {
  int width = 640, height = 480;
  double fx = 585.05108211, fy = 585.05108211;
  double cx = 315.83800193;  ///< columns
  double cy = 242.94140713;  ///< rows
  /// Camera body frame (x forward, y left, z up) on the robot body; yaw,
  /// pitch, roll applied Z-Y-X. Positive pitch looks down.
  double x = 0.18, y = 0.005, z = 0.36, roll = 0.0, pitch = 0.36, yaw = 0.021;

  /// dd = -0.00304 d + 3.31 (the published intermediate, used by registration).
  static double dd_of_disparity(double d) { return -0.00304 * d + 3.31; }
  /// depth = 1.03 / dd, metres along the optical axis; <= 0 or non-finite means invalid.
  static double depth_of_disparity(double d) { return 1.03 / dd_of_disparity(d); }
  /// Exact inverse of depth_of_disparity.
  static double disparity_of_depth(double depth) { return (3.31 - 1.03 / depth) / 0.00304; }
  /// Registered RGB pixel of depth pixel (i, j) with disparity d (unrounded).
  static double rgb_col(double i, double dd) { return (i * 526.37 + dd * (-4.5 * 1750.46) + 19276.0) / 585.051; }
  static double rgb_row(double j) { return (j * 526.37 + 16662.0) / 585.051; }

  /// Back-projects depth pixel (i, j) at `depth` into the optical frame.
  mrpt::math::TPoint3D back_project(double i, double j, double depth) const {
    return {(i - cx) / fx * depth, (j - cy) / fy * depth, depth};
  }
  /// Projects an optical-frame point; false when behind the camera.
  bool project(const mrpt::math::TPoint3D& p, double& i, double& j) const {
    if (p.z <= 1e-9) return false;
    i = fx * p.x / p.z + cx;
    j = fy * p.y / p.z + cy;
    return true;
  }
  /// Pose of the optical frame in the robot body frame.
  mrpt::poses::CPose3D optical_in_body() const;
};

}  // namespace slam::kinect
