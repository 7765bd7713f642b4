// slam_app on ROS bags, end to end: the shipped ROS 2 fixture (made by the
// simulator and bag_convert: tools/bag_convert/make_fixture.sh), bad bags,
// config/rosbag.ini in step with config/carmen.ini.
#include <gtest/gtest.h>
#include <mrpt/config/CConfigFile.h>

#include <filesystem>
#include <fstream>

#include "slam/eval/trajectory_eval.hpp"
#include "slam/io/bag_file.hpp"
#include "slam/io/rosbag.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
namespace ros = slam::io::ros;

const std::string app = std::string(SLAM_BINARY_DIR) + "/apps/slam_app/slam_app";
const std::string ini = std::string(SLAM_SOURCE_DIR) + "/config/rosbag.ini";
const std::string fixture = std::string(SLAM_SOURCE_DIR) + "/tests/data/sim_ros2";

int run_app(const std::string& args, std::string* out) { return slam::test::run(app + " " + args, out); }

double ate(const std::string& estimate) {
  const auto gt = slam::eval::read_planar_tum(fixture + "/ground_truth_lidar.tum");
  return slam::eval::evaluate_ate(slam::eval::read_planar_tum(estimate), gt).aligned.rmse;
}

}  // namespace

TEST(RosbagApp, Ros2FixtureMapsTheSimulatedFloor) {
  // The fixture's mount and IMU come from the bag itself.
  slam::io::RosbagOptions o;
  o.path = fixture + "/bag";
  const auto log = slam::io::load_rosbag(o);
  ASSERT_EQ(log.scans.size(), 155u);
  EXPECT_NEAR(log.scans[0]->sensorPose.x(), 0.29833, 1e-9);
  EXPECT_NEAR(log.scans[0]->sensorPose.z(), 0.51435, 1e-9);
  EXPECT_EQ(log.imu.size(), 911u);
  EXPECT_EQ(log.odometry.size(), 388u);

  const auto dir = slam::test::temp_dir("rosbag_app");
  std::string out;
  ASSERT_EQ(run_app("--ini " + ini + " --set input.path=" + fixture + "/bag --out " + dir + "/o --quiet", &out), 0)
      << out;
  const double slam_ate = ate(dir + "/o/trajectory.tum"), odom_ate = ate(dir + "/o/dead_reckoning.tum");
  // Measured: 0.024 m against 0.60 m for the odometry (the simulated gyro is biased).
  EXPECT_LT(slam_ate, 0.06);
  EXPECT_GT(odom_ate, 5 * slam_ate);
  std::ifstream summary(dir + "/o/summary.json");
  const std::string s((std::istreambuf_iterator<char>(summary)), {});
  EXPECT_NE(s.find("\"imu_samples\":911"), std::string::npos) << s.substr(0, 400);
  // The IMU changes the odometry; without it the wheels' heading is used.
  ASSERT_EQ(run_app("--ini " + ini + " --set input.path=" + fixture + "/bag --set input.use_imu=false --set "
                    "slam.enabled=false --out " + dir + "/w --quiet", &out),
            0)
      << out;
  EXPECT_GT(std::abs(ate(dir + "/w/dead_reckoning.tum") - odom_ate), 0.05);
}

TEST(RosbagApp, BadBagsFailWithTheFileAndTheProblem) {
  const auto dir = slam::test::temp_dir("rosbag_app_bad");
  // metadata.yaml without its .db3.
  fs::create_directories(dir + "/no_db3");
  fs::copy_file(fixture + "/bag/metadata.yaml", dir + "/no_db3/metadata.yaml");
  // A ROS 1 bag whose only LaserScan topic is not /scan, and one with two.
  {
    ros::LaserScan s;
    s.header.frame_id = "laser";
    s.angle_increment = 0.1f;
    s.range_max = 10;
    s.ranges.assign(10, 1.f);
    auto w = slam::io::BagWriter::create(dir + "/two_scans.bag", slam::io::BagFormat::ros1);
    w->write("/front", 1000000000, s);
    w->write("/rear", 1000000000, s);
    w->close();
  }
  slam::test::write_file(dir + "/text.bag", "not a bag\n");
  struct Case {
    std::string path, expect;
  };
  const std::vector<Case> cases = {
      {dir + "/missing.bag", dir + "/missing.bag: not found"},
      {dir + "/no_db3", dir + "/no_db3/metadata.yaml: lists bag_0.db3, which is missing"},
      {dir + "/two_scans.bag", "2 sensor_msgs/LaserScan topics (/front, /rear): choose one with [rosbag] scan_topic"},
      {dir + "/text.bag", dir + "/text.bag: not a ROS bag"},
  };
  for (const auto& c : cases) {
    std::string out;
    EXPECT_NE(run_app("--ini " + ini + " --set input.path=" + c.path + " --out " + dir + "/o", &out), 0) << c.path;
    EXPECT_NE(out.find(c.expect), std::string::npos) << c.path << "\n" << out;
  }
  EXPECT_FALSE(fs::exists(dir + "/o/trajectory.tum"));
}

TEST(RosbagApp, RosbagIniKeepsCarmenIniSettings) {
  // The bags and the CARMEN logs are the same robots' runs: one set of filter settings.
  mrpt::config::CConfigFile bag(ini), carmen(std::string(SLAM_SOURCE_DIR) + "/config/carmen.ini");
  for (const char* section : {"slam", "motion_noise", "refine"}) {
    std::vector<std::string> a, b;
    bag.getAllKeys(section, a);
    carmen.getAllKeys(section, b);
    EXPECT_EQ(a, b) << section;
    for (const auto& k : b) EXPECT_EQ(bag.read_string(section, k, ""), carmen.read_string(section, k, "")) << k;
  }
}

TEST(RosbagApp, AcesBagAsAccurateAsItsCarmenLog) {
  // The benchmark's own ROS 1 bag, the mount from its /tf_static: the bounds of
  // CarmenAccuracy.AcesWithTheShippedConfig (measured on the bag: 0.0374 m / 0.341 deg, seed 1).
  const std::string data = slam::test::data_dir();
  const std::string bench = data + "/kuemmerle2009-slam-benchmark";
  const std::string bag = bench + "/aces.orig.bag", rel = bench + "/aces.relations";
  if (data.empty() || !fs::exists(bag) || !fs::exists(rel)) GTEST_SKIP() << "benchmark data absent (" << bag << ")";
  const std::string out = slam::test::temp_dir("rosbag_accuracy");
  std::string text;
  ASSERT_EQ(run_app("--ini " + ini + " --set input.path=" + bag + " --out " + out + " --quiet", &text), 0) << text;
  const auto r = slam::eval::evaluate_relations(slam::eval::read_planar_tum(out + "/trajectory.tum"),
                                                slam::eval::read_relations(rel));
  EXPECT_EQ(r.unmatched, 0u);
  EXPECT_EQ(r.evaluated, 1279u);
  EXPECT_LT(r.trans.mean, 0.040) << "relation metric, m";
  EXPECT_LT(r.rot_deg.mean, 0.38) << "relation metric, deg";
}
