#pragma once
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>

#include <vector>

#include "slam/sim/scenario.hpp"

namespace slam::sim {

/// Constant wheel commands from `t` until the next segment, with the state
/// at `t`. Between segment starts the pose follows
/// slam::odometry::integrate exactly, so poses at any time are exact.
struct ControlSegment {
  double t = 0;                 ///< s since the start of the run
  double v = 0, w = 0;          ///< body speed along the floor (m/s), yaw rate (rad/s)
  double x = 0, y = 0, yaw = 0; ///< planar pose at t
  double right = 0, left = 0;   ///< cumulative travel of the right and left wheels at t, m
  double cos_pitch = 1;         ///< ground-plane share of the travel (ramps)
};

/// A kidnapping as it happened: at `t` the robot stood at `from` and was put at `to`.
struct Jump {
  double t = 0;  ///< s since the start of the run
  mrpt::poses::CPose2D from, to;
};

/// The true motion of the robot over the run (times relative to its start).
class TrueMotion {
 public:
  TrueMotion(std::vector<ControlSegment> segments, double duration, const World& world, const RobotOptions& robot);

  double duration() const { return duration_; }
  const std::vector<ControlSegment>& segments() const { return segments_; }
  mrpt::poses::CPose2D pose2d(double t) const;
  /// Body pose in 3-D: the body origin on the floor, pitch and roll from the
  /// floor heights under the wheels (ramps tilt the lidar and the camera).
  mrpt::poses::CPose3D pose3d(double t) const;
  /// Cumulative true travel of the right and left wheels at t, m.
  void wheel_travel(double t, double& right, double& left) const;
  /// The teleports ([motion] teleport), in time order.
  const std::vector<Jump>& jumps() const { return jumps_; }
  void set_jumps(std::vector<Jump> jumps) { jumps_ = std::move(jumps); }

 private:
  const ControlSegment& segment_at(double t) const;
  std::vector<ControlSegment> segments_;
  double duration_ = 0;
  std::vector<Jump> jumps_;
  const World* world_;
  RobotOptions robot_;
};

/// Floor tilt of a robot at planar pose (x, y, yaw): contact-point heights.
void floor_attitude(const World& world, const RobotOptions& robot, double x, double y, double yaw, double& z,
                    double& pitch, double& roll);

/// The motion the scenario asks for: a differential-drive controller over its
/// waypoints, or the replayed motion of a real Encoders/Imu pair. Throws
/// io::InputError when waypoints cannot be reached or replay files are bad.
TrueMotion make_motion(const Scenario& scenario);

}  // namespace slam::sim
