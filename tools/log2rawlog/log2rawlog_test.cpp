#include <gtest/gtest.h>

#include <filesystem>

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
