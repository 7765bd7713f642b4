#include "slam_stage.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "../../rbpf_slam/src/synthetic_world.hpp"
#include "slam/io/tum.hpp"
#include "test_support.hpp"

namespace slam::pipeline {
namespace {

namespace fs = std::filesystem;
using mrpt::poses::CPose2D;

// The rbpf tests' synthetic room, driven along a straight line: scan i at x = 2 + 0.02 i.
struct Input {
  io::SensorLog log;
  std::vector<odometry::TimedPose> odometry;
};
Input straight_run(int n) {
  const auto world = rbpf_slam::test::synthetic_room();
  Input in;
  in.log.source = "synthetic";
  for (int i = 0; i < n; ++i) {
    const CPose2D pose(2.0 + 0.02 * i, 1.5, 0.0);
    in.log.scans.push_back(rbpf_slam::test::synthetic_scan(world, pose));
    in.odometry.push_back({10.0 + 0.1 * i, pose});
  }
  return in;
}

std::size_t lines_of(const std::string& path) {
  std::ifstream f(path);
  std::size_t n = 0;
  for (std::string l; std::getline(f, l);) n += !l.empty() && l[0] != '#';
  return n;
}

SlamStageOptions small() {
  SlamStageOptions o;
  o.filter.particles = 5;
  return o;
}

TEST(SlamStage, StopRequestEndsTheRunWithPartialOutputs) {
  const auto dir = slam::test::temp_dir("slam_stage_stop");
  const auto in = straight_run(60);
  SlamStageOptions o = small();
  std::size_t calls = 0;
  std::atomic<bool> stop{false};
  o.after_scan = [&](std::size_t done) {
    ++calls;
    if (done == 25) stop = true;  // as SIGINT would, after 25 scans
  };
  const auto r = run_slam_stage(o, odometry::MotionNoise{}, in.log, in.odometry, {dir, true, &stop});
  EXPECT_EQ(calls, 25u);
  ASSERT_EQ(r.trajectory.size(), 25u);
  EXPECT_DOUBLE_EQ(r.trajectory.back().t, in.odometry[24].t);
  EXPECT_NEAR(r.trajectory.back().pose.x(), in.odometry[24].pose.x(), 0.05);
  EXPECT_EQ(lines_of(dir + "/trajectory_online.tum"), 25u);
  for (const char* f : {"map.png", "map.pgm", "map.yaml", "map.gridmap"}) EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  EXPECT_EQ(r.summary["scans_processed"], 25);
  EXPECT_TRUE(r.summary["scans_processed"].is_number_integer()) << "counts are integers";
  EXPECT_EQ(r.summary["particles"], 5);
  EXPECT_EQ(r.summary["ess"].size(), r.summary["updates"].get<std::size_t>() - 1);
  EXPECT_FALSE(fs::exists(dir + "/snapshots"));  // snapshot_every = 0: off
}

TEST(SlamStage, SnapshotsEveryNScans) {
  const auto dir = slam::test::temp_dir("slam_stage_snapshots");
  const auto in = straight_run(35);
  SlamStageOptions o = small();
  o.snapshot_every = 10;
  const auto r = run_slam_stage(o, odometry::MotionNoise{}, in.log, in.odometry, {dir, true});
  EXPECT_EQ(r.trajectory.size(), 35u);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir + "/snapshots")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  const std::vector<std::string> expected = {"snapshot_0.png", "snapshot_10.png", "snapshot_20.png", "snapshot_30.png"};
  EXPECT_EQ(names, expected);
  for (const auto& n : names) EXPECT_GT(fs::file_size(dir + "/snapshots/" + n), 100u) << n;
}

TEST(SlamStage, StopBeforeTheFirstScanIsAnError) {
  const auto dir = slam::test::temp_dir("slam_stage_none");
  const auto in = straight_run(5);
  const std::atomic<bool> stop{true};
  EXPECT_ANY_THROW(run_slam_stage(small(), odometry::MotionNoise{}, in.log, in.odometry, {dir, true, &stop}));
}

}  // namespace
}  // namespace slam::pipeline
