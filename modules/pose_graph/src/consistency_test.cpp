#include "slam/pose_graph/consistency.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include "test_world.hpp"

using namespace slam::pose_graph;
using namespace slam::pose_graph::test;

TEST(Consistency, TrueTrajectoryIsConsistent) {
  const auto truth = ring_path();
  const auto scans = scans_of(ring_world(), truth);
  const auto r = score_consistency(scans, truth);
  EXPECT_GT(r.beams, 10000u);
  EXPECT_LT(r.free_share, 0.01);
  EXPECT_GT(r.agreement, 0.97);
}

TEST(Consistency, AMisplacedRevisitPutsWallsOnFreeSpace) {
  const auto truth = ring_path();
  const auto scans = scans_of(ring_world(), truth);
  // The lap closes wrongly: from the return to the start on, everything sits 0.4 m off.
  auto broken = truth;
  const std::size_t from = broken.size() - 60;
  for (std::size_t i = from; i < broken.size(); ++i) broken[i] = CPose2D(0, 0.4, 0) + broken[i];
  const auto good = score_consistency(scans, truth), bad = score_consistency(scans, broken);
  EXPECT_GT(bad.free_share, good.free_share + 0.01);
  ASSERT_FALSE(bad.worst.empty());
  EXPECT_GE(bad.worst.front().scan, from - 10) << "the worst scans are the misplaced ones";
  // Odometry drift (3 %, 0.1 deg per step) breaks the map more.
  const auto drift = score_consistency(scans, drifting_odometry(truth));
  std::cout << "[ figures  ] free share: true " << good.free_share << ", misplaced revisit " << bad.free_share
            << ", drifting odometry " << drift.free_share << "; agreement " << good.agreement << ", " << bad.agreement
            << ", " << drift.agreement << "; excess over local " << good.excess() << ", " << bad.excess() << ", "
            << drift.excess() << "\n";
  EXPECT_LT(good.excess(), 0.005);
  EXPECT_GT(bad.excess(), 0.05) << "the misplaced revisit contradicts an earlier stretch, not its own";
  EXPECT_GT(drift.free_share, 0.03);
  EXPECT_LT(drift.agreement, good.agreement);
}

TEST(Consistency, StrideAndSizes) {
  const auto truth = ring_path();
  const auto scans = scans_of(ring_world(), truth);
  ConsistencyOptions o;
  o.scan_stride = 4;
  const auto r = score_consistency(scans, truth, o);
  EXPECT_NEAR(static_cast<double>(r.beams), static_cast<double>(score_consistency(scans, truth).beams) / 4, 2000);
  EXPECT_THROW(score_consistency(scans, std::vector<CPose2D>(3)), std::invalid_argument);
}
