#include "slam/pose_graph/refine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "slam/parallel/parallel.hpp"

namespace {

using mrpt::poses::CPose2D;
using slam::pose_graph::refine_trajectory;
using slam::pose_graph::RefineOptions;
using slam::pose_graph::RefineStats;
using Scans = std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>;

struct Segment {
  double x0, y0, x1, y1;
};

/// Box outline as four segments.
void add_box(std::vector<Segment>& w, double x0, double y0, double x1, double y1) {
  w.push_back({x0, y0, x1, y0}), w.push_back({x1, y0, x1, y1});
  w.push_back({x1, y1, x0, y1}), w.push_back({x0, y1, x0, y0});
}

/// Analytic ray casting: 181 beams over the front 180 deg of a laser mounted
/// 0.1 m ahead of the robot centre.
mrpt::obs::CObservation2DRangeScan::Ptr cast(const std::vector<Segment>& world, const CPose2D& robot) {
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
    const bool ok = best < 29.0;
    scan->setScanRange(i, ok ? static_cast<float>(best) : 30.f);
    scan->setScanRangeValidity(i, ok);
  }
  return scan;
}

/// Poses along the waypoints: 0.1 m steps, turning on the spot at corners.
std::vector<CPose2D> drive(const std::vector<std::pair<double, double>>& wp) {
  std::vector<CPose2D> out;
  double heading = std::atan2(wp[1].second - wp[0].second, wp[1].first - wp[0].first);
  for (std::size_t k = 0; k + 1 < wp.size(); ++k) {
    const double dx = wp[k + 1].first - wp[k].first, dy = wp[k + 1].second - wp[k].second;
    const double target = std::atan2(dy, dx);
    for (double d = mrpt::math::wrapToPi(target - heading); std::abs(d) > 1e-9;) {
      const double step = std::clamp(d, -0.1, 0.1);
      heading += step, d -= step;
      out.emplace_back(wp[k].first, wp[k].second, heading);
    }
    heading = target;
    const int steps = static_cast<int>(std::round(std::hypot(dx, dy) / 0.1));
    for (int i = 0; i < steps; ++i)
      out.emplace_back(wp[k].first + dx * i / steps, wp[k].second + dy * i / steps, heading);
  }
  return out;
}

/// Odometry with a systematic error: 3 % too long, 0.1 deg of yaw per step.
std::vector<CPose2D> drifting_odometry(const std::vector<CPose2D>& truth) {
  std::vector<CPose2D> odo{truth[0]};
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const CPose2D d = truth[i] - truth[i - 1];
    odo.push_back(odo.back() + CPose2D(d.x() * 1.03, d.y() * 1.03, d.phi() + 0.00175));
  }
  return odo;
}

Scans scans_of(const std::vector<Segment>& world, const std::vector<CPose2D>& truth) {
  Scans s;
  for (const auto& p : truth) s.push_back(cast(world, p));
  return s;
}

/// Ring corridor (3 m wide) around a 6 x 6 m block, with a few pillars so
/// that no stretch is a featureless corridor.
std::vector<Segment> ring_world() {
  std::vector<Segment> w;
  add_box(w, 0, 0, 12, 12);
  add_box(w, 3, 3, 9, 9);
  add_box(w, 4.0, 0, 4.4, 0.5), add_box(w, 11.5, 5.0, 12, 5.6), add_box(w, 7.0, 11.6, 7.8, 12);
  add_box(w, 0, 8.0, 0.3, 8.3), add_box(w, 9, 6.0, 9.4, 6.5), add_box(w, 2.6, 4.5, 3, 5.2);
  add_box(w, 6.5, 2.7, 7, 3), add_box(w, 8.0, 0, 8.2, 0.8);
  return w;
}

std::vector<CPose2D> ring_path() {
  return drive({{1.5, 1.5}, {10.5, 1.5}, {10.5, 10.5}, {1.5, 10.5}, {1.5, 1.5}, {7.5, 1.5}});
}

double distance(const CPose2D& a, const CPose2D& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

TEST(RefineTrajectory, ClosesSquareLoopAndRemovesDrift) {
  const auto world = ring_world();
  const auto truth = ring_path();
  const auto odo = drifting_odometry(truth);
  const auto scans = scans_of(world, truth);
  RefineStats st;
  const auto out = refine_trajectory(odo, scans, RefineOptions{}, &st);
  ASSERT_EQ(out.size(), truth.size());
  const double before = distance(odo.back(), truth.back()), after = distance(out.back(), truth.back());
  EXPECT_GT(before, 1.0) << "the test drift should be substantial";
  EXPECT_LT(after * 5, before) << "before " << before << " m, after " << after << " m";
  EXPECT_LT(after, 0.10);
  EXPECT_GT(st.loop_closures_accepted, 0u);
  EXPECT_EQ(st.loop_closures_rejected, 0u);
  double worst = 0;
  for (std::size_t i = 0; i < out.size(); ++i) worst = std::max(worst, distance(out[i], truth[i]));
  EXPECT_LT(worst, 0.15);
}

TEST(RefineTrajectory, IdenticalCorridorsAreNotMerged) {
  // Two identical corridors 6 m apart, joined at their east end. The loop
  // search window could reach corridor A from corridor B, where every scan
  // matches perfectly 6 m off; the path between them is too short to have
  // drifted that far, so such closures must not be taken.
  // Pillars along the walls (the same in both) keep the matching well posed.
  std::vector<Segment> w;
  for (double y : {0.0, 6.0}) {
    w.push_back({0, y - 1, 20, y - 1}), w.push_back({0, y + 1, 20, y + 1}), w.push_back({0, y - 1, 0, y + 1});
    for (double x : {3.0, 8.0, 15.5}) add_box(w, x, y + 0.7, x + 0.4, y + 1);
    for (double x : {5.5, 11.0, 18.0}) add_box(w, x, y - 1, x + 0.3, y - 0.6);
  }
  w.push_back({20, 1, 20, 5}), w.push_back({20, -1, 23, -1}), w.push_back({23, -1, 23, 7}), w.push_back({20, 7, 23, 7});
  const auto truth = drive({{1, 0}, {21.5, 0}, {21.5, 6}, {1, 6}});
  const auto odo = drifting_odometry(truth);
  RefineOptions o;
  o.loop_search_radius = 9, o.loop_linear_window = 7, o.loop_branch_depth = 7, o.loop_min_gap = 30;
  RefineStats st;
  const auto out = refine_trajectory(odo, scans_of(w, truth), o, &st);
  EXPECT_GT(st.loop_closures_tested, 0u) << "corridor A must have been a candidate";
  double worst = 0;
  for (std::size_t i = 0; i < out.size(); ++i) worst = std::max(worst, distance(out[i], truth[i]));
  EXPECT_LT(worst, 0.5) << "accepted " << st.loop_closures_accepted << ", rejected " << st.loop_closures_rejected;
}

TEST(RefineTrajectory, DeterministicAndIndependentOfThreads) {
  const auto truth = ring_path();
  const auto odo = drifting_odometry(truth);
  const auto scans = scans_of(ring_world(), truth);
  std::vector<CPose2D> a, b, c;
  slam::parallel::Arena(2).run([&] { a = refine_trajectory(odo, scans); });
  slam::parallel::Arena(3).run([&] { b = refine_trajectory(odo, scans); });
  slam::parallel::Arena(1).run([&] { c = refine_trajectory(odo, scans); });
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (const auto* other : {&b[i], &c[i]}) {
      EXPECT_EQ(a[i].x(), other->x());
      EXPECT_EQ(a[i].y(), other->y());
      EXPECT_EQ(a[i].phi(), other->phi());
    }
  }
}

TEST(RefineTrajectory, RecoversAScanWhosePredictionIsWrong) {
  // Scan 31 (between keyframes 30 and 35) starts 0.3 m and 17 degrees off,
  // as with a wrong stamp: beyond the non-keyframe search window, so only
  // the guess interpolated between its keyframes can recover it.
  const auto truth = ring_path();
  auto poses = truth;
  poses[31] = truth[31] + CPose2D(0, 0.3, 0.3);
  RefineOptions o;
  o.keyframe_distance = 0.45, o.keyframe_angle = 0.5;
  RefineStats st;
  const auto out = refine_trajectory(poses, scans_of(ring_world(), truth), o, &st);
  EXPECT_LT(distance(out[31], truth[31]), 0.02);
  EXPECT_LT(std::abs(mrpt::math::wrapToPi(out[31].phi() - truth[31].phi())), 0.01);
  for (std::size_t i = 0; i < out.size(); ++i) ASSERT_LT(distance(out[i], truth[i]), 0.05) << "scan " << i;
}

TEST(RefineTrajectory, OdometryPullActsOnlyOnRegularStamps) {
  // The estimate is the truth; the odometry is 3 % long and agrees with it
  // closely enough to predict and to pull the matches along the ring's
  // corridors. Stamps that bunch up in pairs (a logger's buffering) must
  // switch the pull off: the weights then change nothing.
  auto truth = ring_path();
  if (truth.size() % 2 == 0) truth.pop_back();  // odd: the median gap is a long one
  const auto odo = drifting_odometry(truth);
  const auto scans = scans_of(ring_world(), truth);
  std::vector<double> regular, bunched;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    regular.push_back(0.1 * static_cast<double>(i));
    bunched.push_back(0.2 * static_cast<double>(i / 2) + 0.001 * static_cast<double>(i % 2));
  }
  RefineOptions pull;
  pull.local_translation_weight = 3, pull.local_rotation_weight = 3;
  const RefineOptions no_pull;
  auto worst = [&](const std::vector<CPose2D>& out) {
    double w = 0;
    for (std::size_t i = 0; i < out.size(); ++i) w = std::max(w, distance(out[i], truth[i]));
    return w;
  };
  const auto pulled = refine_trajectory(truth, scans, pull, nullptr, odo, regular);
  const auto off = refine_trajectory(truth, scans, pull, nullptr, odo, bunched);
  const auto reference = refine_trajectory(truth, scans, no_pull, nullptr, odo, bunched);
  EXPECT_GT(worst(pulled), worst(off) + 0.02) << "the odometry should have pulled the matches";
  ASSERT_EQ(off.size(), reference.size());
  for (std::size_t i = 0; i < off.size(); ++i) {
    ASSERT_EQ(off[i].x(), reference[i].x()) << "scan " << i;
    ASSERT_EQ(off[i].y(), reference[i].y()) << "scan " << i;
    ASSERT_EQ(off[i].phi(), reference[i].phi()) << "scan " << i;
  }
}

TEST(RefineTrajectory, RejectsMismatchedSizesAndToleratesNullScans) {
  EXPECT_THROW(refine_trajectory({CPose2D()}, {}), std::invalid_argument);
  const std::vector<CPose2D> two{CPose2D(), CPose2D(1, 0, 0)};
  EXPECT_THROW(refine_trajectory(two, Scans{nullptr, nullptr}, {}, nullptr, {CPose2D()}), std::invalid_argument);
  EXPECT_THROW(refine_trajectory(two, Scans{nullptr, nullptr}, {}, nullptr, two, {0.0}), std::invalid_argument);
  const std::vector<CPose2D> poses{CPose2D(), CPose2D(1, 0, 0)};
  const auto out = refine_trajectory(poses, Scans{nullptr, nullptr});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].x(), 1.0);
}

}  // namespace
