#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "slam/io/npz.hpp"

#include "slam/io/rawlog.hpp"
#include "test_support.hpp"

using namespace slam;

namespace {

const std::string kTool = std::string(SLAM_BINARY_DIR) + "/tools/log2rawlog/log2rawlog";

const char* const kLog =
    "ODOM 0.0 0.0 0.0 0 0 0 100.0 h 100.0\n"
    "FLASER 3 1 2 3 9 9 9 9 9 9 100.1 h 100.1\n"
    "ODOM 1.0 0.0 0.0 0 0 0 100.2 h 100.2\n"
    "FLASER 3 1 2 3 9 9 9 9 9 9 100.05 h 100.15\n"
    "ODOM 2.0 0.0 0.0 0 0 0 100.4 h 100.4\n";

}  // namespace

TEST(Log2Rawlog, ConvertsWithLaserOrOdomOdometry) {
  const auto dir = test::temp_dir("log2rawlog");
  test::write_file(dir + "/a.clf", kLog);
  std::string out;
  ASSERT_EQ(test::run(kTool + " --in " + dir + "/a.clf --out " + dir + "/laser.rawlog --laser-x 0.04", &out), 0)
      << out;
  EXPECT_NE(out.find("run backwards 1 times"), std::string::npos) << out;
  const auto laser = io::load_rawlog(dir + "/laser.rawlog");
  ASSERT_EQ(laser.scans.size(), 2u);
  EXPECT_NEAR(laser.scan_odometry[1].x(), 9.0, 1e-12);
  EXPECT_NEAR(laser.scans[0]->sensorPose.x(), 0.04, 1e-12);
  EXPECT_NEAR(io::to_seconds(laser.scans[1]->timestamp), 100.05, 1e-6);

  ASSERT_EQ(test::run(kTool + " --in " + dir + "/a.clf --out " + dir + "/odom.rawlog --odometry odom --fov 90", &out),
            0)
      << out;
  const auto odom = io::load_rawlog(dir + "/odom.rawlog");
  ASSERT_EQ(odom.scans.size(), 2u);
  EXPECT_NEAR(odom.scan_odometry[0].x(), 0.5, 1e-9);   // halfway between 100.0 and 100.2
  EXPECT_NEAR(odom.scan_odometry[1].x(), 0.25, 1e-9);
  EXPECT_NEAR(odom.scans[0]->aperture, M_PI / 2, 1e-6);
}

TEST(Log2Rawlog, ReportsBadInputAndUsage) {
  const auto dir = test::temp_dir("log2rawlog");
  std::string out;
  EXPECT_EQ(test::run(kTool + " --in " + dir + "/none.clf --out " + dir + "/x.rawlog", &out), 1);
  EXPECT_NE(out.find("none.clf: file not found"), std::string::npos) << out;
  test::write_file(dir + "/bad.clf", "FLASER 3 1 2\n");
  EXPECT_EQ(test::run(kTool + " --in " + dir + "/bad.clf --out " + dir + "/x.rawlog", &out), 1);
  EXPECT_NE(out.find("bad.clf: line 1: FLASER"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.rawlog"));
  test::write_file(dir + "/no_odom.clf", "FLASER 3 1 2 3 9 9 9 9 9 9 100.1 h 100.1\n");
  EXPECT_EQ(test::run(kTool + " --in " + dir + "/no_odom.clf --out " + dir + "/x.rawlog --odometry odom", &out), 1);
  EXPECT_NE(out.find("no ODOM lines"), std::string::npos) << out;
  EXPECT_EQ(test::run(kTool + " --in a.clf", &out), 2);
  EXPECT_EQ(test::run(kTool + " --in a.clf --out b.rawlog --odometry gps", &out), 2);
  EXPECT_EQ(test::run(kTool + " --in a.clf --out b.rawlog --fov abc", &out), 2);
}

TEST(Log2Rawlog, ConvertsAnEce276aFolderWithDeadReckoningAtScanStamps) {
  using slam::io::NpyArray;
  const auto dir = test::temp_dir("log2rawlog_ece");
  // 2 s straight ahead: every wheel 10 ticks per 25 ms = 0.88 m/s; no yaw.
  const int n = 80;
  std::vector<std::int16_t> counts(4 * n, 10);
  std::vector<double> t, wt, w(3 * 300, 0.0), a(3 * 300, 0.0);
  for (int i = 0; i < n; ++i) t.push_back(1000.0 + 0.025 * (i + 1));
  for (int i = 0; i < 300; ++i) {
    wt.push_back(999.9 + 0.01 * i);
    a[2 * 300 + i] = 1.0;
  }
  io::write_npz(dir + "/Encoders7.npz",
                {{"counts", NpyArray::from_int16(counts, {4, std::size_t(n)})},
                 {"time_stamps", NpyArray::from_double(t, {t.size()})}},
                true);
  io::write_npz(dir + "/Imu7.npz",
                {{"angular_velocity", NpyArray::from_double(w, {3, 300})},
                 {"linear_acceleration", NpyArray::from_double(a, {3, 300})},
                 {"time_stamps", NpyArray::from_double(wt, {wt.size()})}},
                true);
  const std::size_t beams = 5, scans = 3;
  std::vector<float> ranges(beams * scans, 2.5f);
  const std::vector<double> st = {1000.5, 1001.0, 1001.5};
  auto scalar = [](double v) { return NpyArray::from_double({v}, {}); };
  io::write_npz(dir + "/Hokuyo7.npz",
                {{"ranges", NpyArray::from_float(ranges, {beams, scans})},
                 {"time_stamps", NpyArray::from_double(st, {scans})},
                 {"angle_min", scalar(-1.0)},
                 {"angle_max", scalar(1.0)},
                 {"angle_increment", scalar(0.5)},
                 {"range_min", scalar(0.1)},
                 {"range_max", scalar(30.0)}},
                true);
  std::string out;
  ASSERT_EQ(test::run(kTool + " --ece276a " + dir + " --dataset 7 --lidar-x 0.3 --out " + dir + "/e.rawlog", &out), 0)
      << out;
  EXPECT_NE(out.find("3 scans"), std::string::npos) << out;
  const auto r = io::load_rawlog(dir + "/e.rawlog");
  ASSERT_EQ(r.scans.size(), 3u);
  ASSERT_EQ(r.scan_odometry.size(), 3u);
  EXPECT_NEAR(r.scans[0]->sensorPose.x(), 0.3, 1e-12);
  EXPECT_NEAR(io::to_seconds(r.scans[2]->timestamp), 1001.5, 1e-6);
  // 0.88 m/s from 1000.0, where the first 25 ms encoder interval starts.
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(r.scan_odometry[k].x(), 0.88 * (st[k] - 1000.0), 0.01) << k;
    EXPECT_NEAR(r.scan_odometry[k].y(), 0.0, 1e-6);
  }
  EXPECT_EQ(test::run(kTool + " --ece276a " + dir + " --dataset 8 --out " + dir + "/x.rawlog", &out), 1);
  EXPECT_NE(out.find("Encoders8.npz: file not found"), std::string::npos) << out;
  EXPECT_EQ(test::run(kTool + " --ece276a " + dir + " --in a.clf --out b.rawlog", &out), 2);
}
