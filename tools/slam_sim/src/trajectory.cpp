#include "slam/sim/trajectory.hpp"

#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <cmath>

#include "slam/io/ece276a.hpp"
#include "slam/io/error.hpp"
#include "slam/io/npz.hpp"
#include "slam/odometry/motion_model.hpp"
#include "slam/odometry/wheel_odometry.hpp"

namespace slam::sim {

void floor_attitude(const World& world, const RobotOptions& robot, double x, double y, double yaw, double& z,
                    double& pitch, double& roll) {
  if (world.ramps.empty()) {
    z = pitch = roll = 0;
    return;
  }
  const double c = std::cos(yaw), s = std::sin(yaw), hl = robot.wheelbase / 2, hw = robot.track_width / 2;
  const double front = world.floor_height({x + hl * c, y + hl * s});
  const double rear = world.floor_height({x - hl * c, y - hl * s});
  const double left = world.floor_height({x - hw * s, y + hw * c});
  const double right = world.floor_height({x + hw * s, y - hw * c});
  z = 0.25 * (front + rear + left + right);
  pitch = std::atan2(rear - front, robot.wheelbase);  // positive pitch = nose down (MRPT, Z-Y-X)
  roll = std::atan2(left - right, robot.track_width);
}

TrueMotion::TrueMotion(std::vector<ControlSegment> segments, double duration, const World& world,
                       const RobotOptions& robot)
    : segments_(std::move(segments)), duration_(duration), world_(&world), robot_(robot) {}

const ControlSegment& TrueMotion::segment_at(double t) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double v, const ControlSegment& s) { return v < s.t; });
  return it == segments_.begin() ? *it : *(it - 1);
}

mrpt::poses::CPose2D TrueMotion::pose2d(double t) const {
  const ControlSegment& s = segment_at(t);
  const double dt = std::max(0.0, std::min(t, duration_) - s.t);
  return odometry::integrate({s.x, s.y, s.yaw}, s.v * s.cos_pitch, s.w, dt);
}

mrpt::poses::CPose3D TrueMotion::pose3d(double t) const {
  const auto p = pose2d(t);
  double z, pitch, roll;
  floor_attitude(*world_, robot_, p.x(), p.y(), p.phi(), z, pitch, roll);
  return mrpt::poses::CPose3D(p.x(), p.y(), z, p.phi(), pitch, roll);
}

void TrueMotion::wheel_travel(double t, double& right, double& left) const {
  const ControlSegment& s = segment_at(t);
  const double dt = std::max(0.0, std::min(t, duration_) - s.t);
  right = s.right + (s.v + s.w * robot_.track_width / 2) * dt;
  left = s.left + (s.v - s.w * robot_.track_width / 2) * dt;
}

namespace {

/// Appends a segment that starts where the previous one ends.
void push(std::vector<ControlSegment>& segs, const World& world, const RobotOptions& robot, double t, double v,
          double w) {
  ControlSegment s;
  s.t = t;
  s.v = v;
  s.w = w;
  if (!segs.empty()) {
    const ControlSegment& p = segs.back();
    const double dt = t - p.t;
    const auto pose = odometry::integrate({p.x, p.y, p.yaw}, p.v * p.cos_pitch, p.w, dt);
    s.x = pose.x();
    s.y = pose.y();
    s.yaw = mrpt::math::wrapToPi(pose.phi());
    s.right = p.right + (p.v + p.w * robot.track_width / 2) * dt;
    s.left = p.left + (p.v - p.w * robot.track_width / 2) * dt;
  }
  double z, pitch, roll;
  floor_attitude(world, robot, s.x, s.y, s.yaw, z, pitch, roll);
  s.cos_pitch = std::cos(pitch);
  segs.push_back(s);
}

/// The waypoints in driving order over all laps (the start excluded).
std::vector<V2> route_targets(const MotionOptions& m) {
  const auto& wp = m.waypoints;
  std::vector<V2> targets;
  for (int lap = 0; lap < m.laps; ++lap) {
    for (std::size_t i = 1; i < wp.size(); ++i) targets.push_back(wp[i]);
    if (m.closed) targets.push_back(wp[0]);
  }
  return targets;
}

/// Stops the robot at time t and lifts it to the teleport's pose (a new
/// segment, on the floor there); records the jump. Returns the new segment.
const ControlSegment& teleport(const Scenario& sc, double t, const Teleport& jump, std::vector<ControlSegment>& segs,
                               std::vector<Jump>& jumps) {
  push(segs, sc.world, sc.robot, t, 0, 0);
  ControlSegment& s = segs.back();
  jumps.push_back({t, mrpt::poses::CPose2D(s.x, s.y, s.yaw), mrpt::poses::CPose2D(jump.to.x, jump.to.y, jump.yaw)});
  s.x = jump.to.x;
  s.y = jump.to.y;
  s.yaw = mrpt::math::wrapToPi(jump.yaw);
  double z, pitch, roll;
  floor_attitude(sc.world, sc.robot, s.x, s.y, s.yaw, z, pitch, roll);
  s.cos_pitch = std::cos(pitch);
  return s;
}

/// Moves `i` past the targets reached at (x, y); `jump` is set when a
/// teleport is due at one of them.
void advance_targets(const MotionOptions& m, const std::vector<V2>& targets, double x, double y, std::size_t& i,
                     const Teleport*& jump) {
  while (i < targets.size()) {
    const double dist = std::hypot(targets[i].x - x, targets[i].y - y);
    const bool last = i + 1 == targets.size();
    if (dist >= (last ? 0.05 : m.waypoint_tolerance)) return;
    ++i;
    for (const auto& tp : m.teleports)
      if (static_cast<std::size_t>(tp.waypoint) == i) jump = &tp;
  }
}

/// The controller's wish towards target i from (x, y, yaw): speed and yaw rate.
void steer(const MotionOptions& m, const std::vector<V2>& targets, std::size_t i, double x, double y, double yaw,
           double& v_des, double& w_des) {
  const V2 tg = targets[i];
  const double dist = std::hypot(tg.x - x, tg.y - y);
  const double err = mrpt::math::wrapToPi(std::atan2(tg.y - y, tg.x - x) - yaw);
  // Speed through the waypoint: slow for sharp turns, zero at the end.
  double v_corner = 0;
  if (i + 1 < targets.size()) {
    const V2 prev = i == 0 ? m.waypoints[0] : targets[i - 1], next = targets[i + 1];
    const double turn = std::abs(mrpt::math::wrapToPi(std::atan2(next.y - tg.y, next.x - tg.x) -
                                                      std::atan2(tg.y - prev.y, tg.x - prev.x)));
    v_corner = turn > M_PI / 6 ? std::min(m.corner_speed, m.max_speed) : m.max_speed;
  }
  const double c = std::max(0.0, std::cos(err));
  // Brake so the speed at the waypoint's tolerance circle is v_corner (at the last one: stop on it).
  const double room = i + 1 == targets.size() ? dist : std::max(0.0, dist - m.waypoint_tolerance);
  v_des = std::min(m.max_speed * c * c * c, std::sqrt(v_corner * v_corner + 2 * 0.8 * m.max_accel * room));
  w_des = std::clamp(3.0 * err, -m.max_yaw_rate, m.max_yaw_rate);
}

/// The first waypoint, facing the second (or start_yaw).
ControlSegment start_segment(const MotionOptions& m) {
  const auto& wp = m.waypoints;
  ControlSegment first;
  first.x = wp[0].x;
  first.y = wp[0].y;
  first.yaw = std::isnan(m.start_yaw) ? std::atan2(wp[1].y - wp[0].y, wp[1].x - wp[0].x) : m.start_yaw;
  return first;
}

/// Simulated driving before giving up: an hour, plus ten times the time the waypoint path
/// takes at full speed (long runs through large buildings).
double driving_limit(const MotionOptions& m, const std::vector<V2>& targets) {
  const auto& wp = m.waypoints;
  double route = 0;
  for (std::size_t k = 0; k < targets.size(); ++k) route += norm(targets[k] - (k ? targets[k - 1] : wp[0]));
  return 3600 + 10 * route / m.max_speed;
}

TrueMotion waypoint_motion(const Scenario& sc) {
  const MotionOptions& m = sc.motion;
  const std::vector<V2> targets = route_targets(m);
  std::vector<ControlSegment> segs;
  const ControlSegment first = start_segment(m);
  segs.push_back(first);  // standing still until start_pause

  double t = m.start_pause, v = 0, w = 0;
  double x = first.x, y = first.y, yaw = first.yaw;
  std::size_t i = 0;
  const double dt = m.step;
  const double limit = driving_limit(m, targets);
  bool stopping = false;
  std::vector<Jump> jumps;
  const Teleport* jump = nullptr;  // due at this control step
  while (true) {
    double v_des = 0, w_des = 0;
    if (!stopping) {
      advance_targets(m, targets, x, y, i, jump);
      if (i == targets.size()) stopping = true;
    }
    if (jump) {
      // Picked up: the robot stops, so the wheels and the gyro see nothing.
      v = w = 0;
      const ControlSegment& s = teleport(sc, t, *jump, segs, jumps);
      x = s.x;
      y = s.y;
      yaw = s.yaw;
      jump = nullptr;
      t += dt;
      continue;
    }
    if (!stopping) {
      steer(m, targets, i, x, y, yaw, v_des, w_des);
    } else if (std::abs(v) < 1e-9 && std::abs(w) < 1e-9) {
      break;
    }
    v += std::clamp(v_des - v, -m.max_accel * dt, m.max_accel * dt);
    w += std::clamp(w_des - w, -m.max_yaw_accel * dt, m.max_yaw_accel * dt);
    if (stopping && std::abs(v) < 1e-9) v = 0;
    if (stopping && std::abs(w) < 1e-9) w = 0;
    push(segs, sc.world, sc.robot, t, v, w);
    t += dt;
    const auto p = odometry::integrate({segs.back().x, segs.back().y, segs.back().yaw}, v * segs.back().cos_pitch, w, dt);
    x = p.x();
    y = p.y();
    yaw = p.phi();
    if (t > limit)
      io::fail(sc.ini_path, "[motion] waypoints: the controller did not reach waypoint " + std::to_string(i + 1) +
                                " within " + std::to_string(static_cast<int>(limit)) + " s");
  }
  push(segs, sc.world, sc.robot, t, 0, 0);
  TrueMotion motion(std::move(segs), t + m.end_pause, sc.world, sc.robot);
  motion.set_jumps(std::move(jumps));
  return motion;
}

TrueMotion replay_motion(const Scenario& sc) {
  const MotionOptions& m = sc.motion;
  io::SensorLog log;
  {
    const io::NpzFile f = io::NpzFile::read(m.replay_encoders);
    const auto t = f.vector("time_stamps");
    std::size_t n = 0;
    const auto c = f.matrix("counts", 4, &n);
    if (n != t.size() || n < 2) io::fail(m.replay_encoders, "key 'counts' does not match 'time_stamps'");
    for (std::size_t i = 0; i < n; ++i) {
      io::EncoderSample e;
      e.t = t[i];
      e.fr = static_cast<std::int32_t>(c[i]);
      e.fl = static_cast<std::int32_t>(c[n + i]);
      e.rr = static_cast<std::int32_t>(c[2 * n + i]);
      e.rl = static_cast<std::int32_t>(c[3 * n + i]);
      log.encoders.push_back(e);
    }
  }
  if (!m.replay_imu.empty()) {
    const io::NpzFile f = io::NpzFile::read(m.replay_imu);
    const auto t = f.vector("time_stamps");
    std::size_t n = 0;
    const auto w = f.matrix("angular_velocity", 3, &n);
    if (n != t.size()) io::fail(m.replay_imu, "key 'angular_velocity' does not match 'time_stamps'");
    for (std::size_t i = 0; i < n; ++i) {
      auto obs = mrpt::obs::CObservationIMU::Create();
      obs->timestamp = io::from_seconds(t[i]);
      obs->set(mrpt::obs::IMU_WZ, w[2 * n + i]);
      log.imu.push_back(obs);
    }
  }
  odometry::OdometryOptions oo;
  oo.meters_per_tick = sc.robot.meters_per_tick;
  oo.track_width = sc.robot.track_width;
  oo.use_imu = !log.imu.empty();
  const auto steps = odometry::motion_steps(log, oo);
  const double t0 = steps.front().t - steps.front().dt;
  std::vector<ControlSegment> segs;
  ControlSegment first;
  first.x = m.replay_start.x;
  first.y = m.replay_start.y;
  first.yaw = m.start_yaw;
  first.v = steps.front().v;
  first.w = steps.front().w;
  segs.push_back(first);
  for (std::size_t k = 1; k < steps.size(); ++k) push(segs, sc.world, sc.robot, steps[k].t - steps[k].dt - t0, steps[k].v, steps[k].w);
  const double end = steps.back().t - t0;
  push(segs, sc.world, sc.robot, end, 0, 0);
  return TrueMotion(std::move(segs), end, sc.world, sc.robot);
}

}  // namespace

TrueMotion make_motion(const Scenario& sc) {
  return sc.motion.mode == MotionOptions::Mode::Replay ? replay_motion(sc) : waypoint_motion(sc);
}

}  // namespace slam::sim
