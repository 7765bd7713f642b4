#include "slam/pose_graph/refine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "slam/parallel/parallel.hpp"
#include "test_world.hpp"

namespace {

using mrpt::poses::CPose2D;
using slam::pose_graph::refine_trajectory;
using slam::pose_graph::RefineOptions;
using slam::pose_graph::RefineStats;
using namespace slam::pose_graph::test;  // the synthetic ring world (test_world.hpp)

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
  const auto w = twin_corridors();
  const auto truth = twin_corridors_path();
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
