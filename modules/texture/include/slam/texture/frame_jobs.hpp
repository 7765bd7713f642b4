#pragma once
#include <mrpt/poses/CPose3D.h>

#include <cstddef>
#include <string>
#include <vector>

#include "slam/io/sensor_log.hpp"
#include "slam/io/tum.hpp"

namespace slam::texture {

/// One frame to texture: its images, the robot pose at the disparity stamp and
/// how the robot moved until the RGB stamp.
struct FrameJob {
  double t = 0;
  std::string disparity_path, rgb_path;
  mrpt::poses::CPose3D body_in_world;
  /// The body at the RGB stamp in the body at the disparity stamp (identity when
  /// the RGB stamp lies outside the trajectory).
  mrpt::poses::CPose3D rgb_motion;
};

struct PairingStats {
  std::size_t frames = 0;              ///< RGB-D frames in the log
  std::size_t unpaired = 0;            ///< no RGB frame within the tolerance
  std::size_t outside_trajectory = 0;  ///< stamp before the first or after the last pose
  std::size_t jobs = 0;                ///< frames left to texture
};

/// The pose at stamp t: linear in position, slerp in rotation between the two
/// poses around t (for planar poses this is odometry::interpolate). False
/// when t lies outside the trajectory's span (no extrapolation).
/// `trajectory` must be sorted by stamp.
bool pose_at(const std::vector<io::TumPose>& trajectory, double t, mrpt::poses::CPose3D& pose);

/// Frames with an RGB partner within `rgb_tolerance` seconds and a pose,
/// in stamp order; the rest are counted in `stats`.
std::vector<FrameJob> make_jobs(const std::vector<io::RgbdFrame>& frames, const std::vector<io::TumPose>& trajectory,
                                double rgb_tolerance, PairingStats* stats = nullptr);

}  // namespace slam::texture
