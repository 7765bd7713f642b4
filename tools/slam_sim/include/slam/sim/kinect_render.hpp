#pragma once
#include <cstdint>
#include <random>

#include "slam/io/images.hpp"
#include "slam/kinect/kinect_model.hpp"
#include "slam/sim/raycast.hpp"
#include "slam/sim/sensor_options.hpp"

namespace slam::sim {

/// Disparity written where the Kinect has no valid return: dd = 3.31 -
/// 0.00304 * 2047 < 0, so kinect::KinectModel::depth_of_disparity is negative (invalid).
constexpr std::uint16_t kInvalidDisparity = 2047;
/// Colour of rays that leave the world (there is no ceiling): a light grey.
constexpr Rgb kBackground{235, 235, 240};

/// Pose of the Kinect optical frame in the world, for a body pose.
mrpt::poses::CPose3D optical_pose(const mrpt::poses::CPose3D& body, const kinect::KinectModel& k);

/// Disparity image seen from `body`: pixel (i, j) casts the ray through
/// ((i - cx)/fx, (j - cy)/fy, 1) in the optical frame, so the ray parameter
/// is the depth along the optical z; disparity = disparity_of_depth(depth)
/// (+ Gaussian noise if set), rounded; no hit in [min_depth, max_depth]
/// gives kInvalidDisparity.
io::DepthImage16 render_disparity(const Scene& scene, const kinect::KinectModel& k,
                                  const mrpt::poses::CPose3D& body, const KinectOptions& o, std::mt19937_64& rng);

/// RGB image seen from `body` (the pose at the RGB stamp), built so the
/// published registration finds true colours: every depth ray's colour is
/// splatted to its registered pixel (round(rgb_col(i, dd)), round(rgb_row(j)))
/// with dd from the rounded disparity, nearest depth winning; pixels no ray
/// lands on (the border the depth camera does not see, disocclusions) are
/// filled by inverting the registration for that pixel and casting that ray.
io::ColorImage render_rgb(const Scene& scene, const kinect::KinectModel& k, const mrpt::poses::CPose3D& body,
                          const KinectOptions& o);

}  // namespace slam::sim
