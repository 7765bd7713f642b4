#pragma once
// Synthetic worlds for the pose-graph tests: wall segments, analytic ray
// casting, paths through them and drifting odometry.
#include <mrpt/math/wrap2pi.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace slam::pose_graph::test {

using mrpt::poses::CPose2D;
using Scans = std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>;

struct Segment {
  double x0, y0, x1, y1;
};

/// Box outline as four segments.
inline void add_box(std::vector<Segment>& w, double x0, double y0, double x1, double y1) {
  w.push_back({x0, y0, x1, y0}), w.push_back({x1, y0, x1, y1});
  w.push_back({x1, y1, x0, y1}), w.push_back({x0, y1, x0, y0});
}

/// Analytic ray casting: 181 beams over the front 180 deg of a laser mounted
/// 0.1 m ahead of the robot centre, returns up to `range` m.
inline mrpt::obs::CObservation2DRangeScan::Ptr cast(const std::vector<Segment>& world, const CPose2D& robot,
                                                    double range = 29.0) {
  auto scan = mrpt::obs::CObservation2DRangeScan::Create();
  scan->aperture = static_cast<float>(M_PI);
  scan->rightToLeft = true;
  scan->maxRange = 30.f;
  scan->sensorPose = mrpt::poses::CPose3D(0.1, 0, 0, 0, 0, 0);
  const int n = 181;
  scan->resizeScan(n);
  const CPose2D laser = robot + CPose2D(0.1, 0, 0);
  for (int i = 0; i < n; ++i) {
    const double a = laser.phi() - M_PI / 2 + M_PI * i / (n - 1), dx = std::cos(a), dy = std::sin(a);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : world) {
      const double ex = s.x1 - s.x0, ey = s.y1 - s.y0, den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12) continue;
      const double qx = s.x0 - laser.x(), qy = s.y0 - laser.y();
      const double t = (qx * ey - qy * ex) / den, u = (qx * dy - qy * dx) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    const bool ok = best < range;
    scan->setScanRange(i, ok ? static_cast<float>(best) : 30.f);
    scan->setScanRangeValidity(i, ok);
  }
  return scan;
}

/// Poses along the waypoints: `step` m steps, turning on the spot at corners.
inline std::vector<CPose2D> drive(const std::vector<std::pair<double, double>>& wp, double step = 0.1) {
  std::vector<CPose2D> out;
  double heading = std::atan2(wp[1].second - wp[0].second, wp[1].first - wp[0].first);
  for (std::size_t k = 0; k + 1 < wp.size(); ++k) {
    const double dx = wp[k + 1].first - wp[k].first, dy = wp[k + 1].second - wp[k].second;
    const double target = std::atan2(dy, dx);
    for (double d = mrpt::math::wrapToPi(target - heading); std::abs(d) > 1e-9;) {
      const double turn = std::clamp(d, -0.1, 0.1);
      heading += turn, d -= turn;
      out.emplace_back(wp[k].first, wp[k].second, heading);
    }
    heading = target;
    const int steps = static_cast<int>(std::round(std::hypot(dx, dy) / step));
    for (int i = 0; i < steps; ++i) out.emplace_back(wp[k].first + dx * i / steps, wp[k].second + dy * i / steps, heading);
  }
  return out;
}

/// Odometry with a systematic error: `scale` too long, `yaw_per_step` rad of yaw per step.
inline std::vector<CPose2D> drifting_odometry(const std::vector<CPose2D>& truth, double scale = 1.03,
                                              double yaw_per_step = 0.00175) {
  std::vector<CPose2D> odo{truth[0]};
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const CPose2D d = truth[i] - truth[i - 1];
    odo.push_back(odo.back() + CPose2D(d.x() * scale, d.y() * scale, d.phi() + yaw_per_step));
  }
  return odo;
}

inline Scans scans_of(const std::vector<Segment>& world, const std::vector<CPose2D>& truth, double range = 29.0) {
  Scans s;
  for (const auto& p : truth) s.push_back(cast(world, p, range));
  return s;
}

/// Ring corridor (3 m wide) around a 6 x 6 m block, with a few pillars so
/// that no stretch is a featureless corridor.
inline std::vector<Segment> ring_world() {
  std::vector<Segment> w;
  add_box(w, 0, 0, 12, 12);
  add_box(w, 3, 3, 9, 9);
  add_box(w, 4.0, 0, 4.4, 0.5), add_box(w, 11.5, 5.0, 12, 5.6), add_box(w, 7.0, 11.6, 7.8, 12);
  add_box(w, 0, 8.0, 0.3, 8.3), add_box(w, 9, 6.0, 9.4, 6.5), add_box(w, 2.6, 4.5, 3, 5.2);
  add_box(w, 6.5, 2.7, 7, 3), add_box(w, 8.0, 0, 8.2, 0.8);
  return w;
}

inline std::vector<CPose2D> ring_path() {
  return drive({{1.5, 1.5}, {10.5, 1.5}, {10.5, 10.5}, {1.5, 10.5}, {1.5, 1.5}, {7.5, 1.5}});
}

// Two identical corridors 6 m apart, joined at their east end, with the same
// pillars along the walls (they keep the matching well posed): every scan of
// corridor B also fits corridor A perfectly, 6 m off.
inline std::vector<Segment> twin_corridors() {
  std::vector<Segment> w;
  for (double y : {0.0, 6.0}) {
    w.push_back({0, y - 1, 20, y - 1}), w.push_back({0, y + 1, 20, y + 1}), w.push_back({0, y - 1, 0, y + 1});
    for (double x : {3.0, 8.0, 15.5}) add_box(w, x, y + 0.7, x + 0.4, y + 1);
    for (double x : {5.5, 11.0, 18.0}) add_box(w, x, y - 1, x + 0.3, y - 0.6);
  }
  w.push_back({20, 1, 20, 5}), w.push_back({20, -1, 23, -1}), w.push_back({23, -1, 23, 7}), w.push_back({20, 7, 23, 7});
  return w;
}

// Along corridor A, across the join, back along corridor B.
inline std::vector<CPose2D> twin_corridors_path() { return drive({{1, 0}, {21.5, 0}, {21.5, 6}, {1, 6}}); }

// A ring corridor (2 m wide) around a 36 x 10 m block whose south side is a
// row of identical rooms (3 m pitch, a 1 m door each). Seen with a short
// range, one scan of the row fits every room alike; only the corners tell
// where in the row it is.
inline std::vector<Segment> room_row_world() {
  std::vector<Segment> w;
  add_box(w, 2, 2, 38, 12);
  w.push_back({0, 0, 0, 14}), w.push_back({0, 14, 40, 14}), w.push_back({40, 14, 40, 0});
  w.push_back({0, 0, 2, 0}), w.push_back({38, 0, 40, 0}), w.push_back({2, -4, 38, -4});
  for (double x = 2; x < 38; x += 3) {
    w.push_back({x, -4, x, 0}), w.push_back({x, 0, x + 1, 0}), w.push_back({x + 2, 0, x + 3, 0});
  }
  w.push_back({38, -4, 38, 0});
  add_box(w, 0, 6, 0.4, 6.6), add_box(w, 39.6, 8, 40, 8.5);  // the north corridor is bare
  return w;
}

// From the south-west corner along the room row, once round the ring, and
// along the room row again.
inline std::vector<CPose2D> room_row_path() { return drive({{1, 1}, {39, 1}, {39, 13}, {1, 13}, {1, 1}, {14, 1}}); }

}  // namespace slam::pose_graph::test
