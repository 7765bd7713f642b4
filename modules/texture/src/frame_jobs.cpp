#include "slam/texture/frame_jobs.hpp"

#include <mrpt/math/slerp.h>

#include <algorithm>
#include <cmath>

namespace slam::texture {

bool pose_at(const std::vector<io::TumPose>& trajectory, double t, mrpt::poses::CPose3D& pose) {
  if (trajectory.empty() || !(t >= trajectory.front().t) || !(t <= trajectory.back().t)) return false;
  const auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                                   [](const io::TumPose& p, double s) { return p.t < s; });
  if (it == trajectory.begin() || it->t == t) {
    pose = it->pose;
    return true;
  }
  const auto& a = *(it - 1);
  const auto& b = *it;
  const double u = (t - a.t) / (b.t - a.t);
  mrpt::math::TPose3D out;
  mrpt::math::slerp(a.pose.asTPose(), b.pose.asTPose(), u, out);
  pose = mrpt::poses::CPose3D(out);
  return true;
}

std::vector<FrameJob> make_jobs(const std::vector<io::RgbdFrame>& frames, const std::vector<io::TumPose>& trajectory,
                                double rgb_tolerance, PairingStats* stats) {
  PairingStats s;
  s.frames = frames.size();
  std::vector<FrameJob> jobs;
  for (const auto& f : frames) {
    if (f.rgb_path.empty() || !(std::abs(f.rgb_t - f.t) <= rgb_tolerance)) {
      ++s.unpaired;
      continue;
    }
    FrameJob j;
    if (!pose_at(trajectory, f.t, j.body_in_world)) {
      ++s.outside_trajectory;
      continue;
    }
    mrpt::poses::CPose3D at_rgb;
    if (pose_at(trajectory, f.rgb_t, at_rgb)) j.rgb_motion = -j.body_in_world + at_rgb;
    j.t = f.t;
    j.disparity_path = f.disparity_path;
    j.rgb_path = f.rgb_path;
    jobs.push_back(std::move(j));
  }
  std::stable_sort(jobs.begin(), jobs.end(), [](const FrameJob& a, const FrameJob& b) { return a.t < b.t; });
  s.jobs = jobs.size();
  if (stats) *stats = s;
  return jobs;
}

}  // namespace slam::texture
