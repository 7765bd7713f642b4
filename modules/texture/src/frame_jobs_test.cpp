#include "slam/texture/frame_jobs.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace slam::texture {
namespace {

io::RgbdFrame frame(double t, double rgb_t, bool paired = true) {
  io::RgbdFrame f;
  f.t = t;
  f.disparity_path = "d" + std::to_string(t);
  if (paired) {
    f.rgb_t = rgb_t;
    f.rgb_path = "r" + std::to_string(rgb_t);
  }
  return f;
}

TEST(FrameJobs, PairingToleranceAndTrajectorySpanAreCounted) {
  const std::vector<io::TumPose> traj = {{10.0, mrpt::poses::CPose3D(0, 0, 0, 0, 0, 0)},
                                         {20.0, mrpt::poses::CPose3D(10, 0, 0, 1.0, 0, 0)}};
  const std::vector<io::RgbdFrame> frames = {
      frame(9.0, 9.0),            // before the trajectory
      frame(11.0, 11.01),         // paired
      frame(12.0, 12.2),          // RGB too far for 0.05 s
      frame(13.0, 0.0, false),    // loader found no partner
      frame(15.0, 14.96),         // paired
      frame(21.0, 21.0)};         // after the trajectory
  PairingStats s;
  const auto jobs = make_jobs(frames, traj, 0.05, &s);
  EXPECT_EQ(s.frames, 6u);
  EXPECT_EQ(s.unpaired, 2u);
  EXPECT_EQ(s.outside_trajectory, 2u);
  EXPECT_EQ(s.jobs, 2u);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].rgb_path, frames[1].rgb_path);
  EXPECT_NEAR(jobs[1].body_in_world.x(), 5.0, 1e-9);
  EXPECT_NEAR(jobs[1].body_in_world.yaw(), 0.5, 1e-9);
  // The RGB frame came 0.04 s earlier: 0.04 m back along world x and 0.004 rad less yaw, in the body frame.
  EXPECT_NEAR(jobs[1].rgb_motion.yaw(), -0.004, 1e-9);
  EXPECT_NEAR(jobs[1].rgb_motion.x(), -0.04 * std::cos(0.5), 1e-6);
  EXPECT_NEAR(jobs[1].rgb_motion.y(), 0.04 * std::sin(0.5), 1e-6);

  // A looser tolerance pairs the 0.2 s frame too.
  make_jobs(frames, traj, 0.25, &s);
  EXPECT_EQ(s.unpaired, 1u);
  EXPECT_EQ(s.jobs, 3u);
}

TEST(FrameJobs, InterpolationTakesTheShortArc) {
  const std::vector<io::TumPose> traj = {{0.0, mrpt::poses::CPose3D(0, 0, 0, 3.0, 0, 0)},
                                         {1.0, mrpt::poses::CPose3D(1, 2, 0, -3.0, 0, 0)}};
  mrpt::poses::CPose3D p;
  ASSERT_TRUE(pose_at(traj, 0.5, p));
  EXPECT_NEAR(p.x(), 0.5, 1e-9);
  EXPECT_NEAR(p.y(), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(p.yaw()), M_PI, 1e-6);  // through pi, not through 0
  EXPECT_FALSE(pose_at(traj, 1.5, p));
  EXPECT_FALSE(pose_at({}, 0.0, p));
}

}  // namespace
}  // namespace slam::texture
