#include "drift.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "slam/io/carmen.hpp"
#include "slam/io/json_file.hpp"
#include "slam/io/tum.hpp"
#include "test_support.hpp"

using mrpt::poses::CPose2D;
using namespace slam;

namespace {

std::vector<CPose2D> straight(int n, double step) {
  std::vector<CPose2D> p;
  for (int i = 0; i < n; ++i) p.emplace_back(i * step, 0, 0);
  return p;
}

drift::DriftModel none() {
  drift::DriftModel m;
  m.scale = m.rotation_scale = m.heading_bias = m.noise_xy = m.noise_theta = 0;
  return m;
}

std::string exe() { return CARMEN_DRIFT_EXE; }

}  // namespace

TEST(DriftOdometry, WithoutErrorsItIsTheReference) {
  std::vector<CPose2D> ref;
  for (int i = 0; i < 50; ++i) ref.emplace_back(std::cos(i * 0.1) * 5, std::sin(i * 0.1) * 5, i * 0.1 + M_PI / 2);
  const auto odo = drift::drift_odometry(ref, none());
  ASSERT_EQ(odo.size(), ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) EXPECT_LT(ref[i].distanceTo(odo[i]), 1e-9);
}

TEST(DriftOdometry, EachTermDoesWhatItSays) {
  const auto ref = straight(101, 0.5);  // 50 m straight
  auto m = none();
  m.scale = 0.02;
  EXPECT_NEAR(drift::drift_odometry(ref, m).back().x(), 51.0, 1e-9);
  m = none();
  m.heading_bias = 0.001;  // rad per m
  const auto biased = drift::drift_odometry(ref, m);
  EXPECT_NEAR(biased.back().phi(), 0.05, 1e-9);
  EXPECT_GT(biased.back().y(), 1.0) << "a heading bias bends a straight path";
  // A turn on the spot, booked 3 % short.
  m = none();
  m.rotation_scale = -0.03;
  const auto turned = drift::drift_odometry({CPose2D(0, 0, 0), CPose2D(0, 0, 1.0)}, m);
  EXPECT_NEAR(turned.back().phi(), 0.97, 1e-9);
  const auto s = drift::summarize(ref, biased);
  EXPECT_NEAR(s.path_length, 50.0, 1e-9);
  EXPECT_NEAR(s.final_error, biased.back().distanceTo(ref.back()), 1e-12);
  EXPECT_GE(s.max_error, s.final_error);
  EXPECT_NEAR(s.final_heading_error, 0.05, 1e-9);
}

TEST(DriftOdometry, NoiseIsSeededAndGrowsWithTravel) {
  const auto ref = straight(400, 0.25);
  drift::DriftModel m = none();
  m.noise_xy = 0.02, m.noise_theta = 0.005, m.seed = 7;
  const auto a = drift::drift_odometry(ref, m), b = drift::drift_odometry(ref, m);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].x(), b[i].x());
  m.seed = 8;
  const auto c = drift::drift_odometry(ref, m);
  EXPECT_NE(a.back().x(), c.back().x());
  // Standing still adds no noise.
  const auto still = drift::drift_odometry(std::vector<CPose2D>(20, CPose2D(1, 2, 3)), m);
  EXPECT_LT(still.back().distanceTo(CPose2D(1, 2, 3)), 1e-12);
}

TEST(Restamp, KeepsRepairsOrSynthesizes) {
  const std::vector<double> good{1, 2, 3, 4};
  EXPECT_EQ(drift::restamp(good, drift::Restamp::Auto, 1.0).how, "kept");
  std::vector<double> few(100);
  for (int i = 0; i < 100; ++i) few[i] = i;
  few[50] = 49;  // one stamp standing still
  const auto r = drift::restamp(few, drift::Restamp::Auto, 1.0);
  EXPECT_EQ(r.how, "repaired 1");
  for (std::size_t i = 1; i < r.stamps.size(); ++i) EXPECT_GT(r.stamps[i], r.stamps[i - 1]);
  EXPECT_DOUBLE_EQ(r.stamps[99], 99.0) << "the good stamps stay";
  const std::vector<double> broken(10, 1.01893e9);
  const auto s = drift::restamp(broken, drift::Restamp::Auto, 0.5);
  EXPECT_EQ(s.how, "synthesized");
  EXPECT_DOUBLE_EQ(s.stamps[4], 1.01893e9 + 2.0);
  EXPECT_EQ(drift::restamp(broken, drift::Restamp::Never, 0.5).stamps, broken);
  // A clock that starts before the epoch (infinite-corridor: -0.446 s, read back as 1.8e12 s) counts from 0.
  const auto neg = drift::restamp({1844674407370.5, 1844674407370.5, 4.29497e9, 4.29497e9}, drift::Restamp::Auto, 1.0);
  EXPECT_EQ(neg.stamps, (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(drift::restamp(good, drift::Restamp::Always, 2.0).stamps, (std::vector<double>{1, 3, 5, 7}));
}

TEST(CarmenDriftTool, WritesTheDriftedLogAndTheReference) {
  const auto dir = test::temp_dir("carmen_drift");
  // A corrected-style log: the same pose twice per FLASER, a clock stuck at 0, an ODOM line to drop.
  std::string log = "PARAM robot_front_laser_max 10 nohost 0\nODOM 0 0 0 0 0 0 0 pippo 0\n";
  for (int i = 0; i < 30; ++i) {
    const double x = 0.5 * i, y = 0.02 * i * i, th = 0.04 * i;
    char line[256];
    std::snprintf(line, sizeof line, "FLASER 3 1.5 2.5 12.0 %g %g %g %g %g %g 0 pippo 0\n", x, y, th, x, y, th);
    log += line;
  }
  test::write_file(dir + "/in.log", log);
  std::string out;
  const std::string cmd = exe() + " --in " + dir + "/in.log --out " + dir + "/out.clf.gz --reference " + dir +
                          "/ref.tum --json " + dir + "/s.json --seed 3 --period 0.5 2>&1";
  ASSERT_EQ(test::run(cmd, &out), 0) << out;
  EXPECT_NE(out.find("stamps synthesized"), std::string::npos) << out;

  io::CarmenOptions ro;
  ro.path = dir + "/out.clf.gz";
  const auto back = io::load_carmen(ro);
  const auto ref = io::read_tum(dir + "/ref.tum");
  ASSERT_EQ(back.scans.size(), 30u);
  ASSERT_EQ(ref.size(), 30u);
  ASSERT_EQ(back.odometry.size(), 30u) << "one ODOM per scan; the log's own ODOM lines are dropped";
  std::vector<CPose2D> ref2d;
  for (const auto& p : ref) ref2d.emplace_back(p.pose.x(), p.pose.y(), p.pose.yaw());
  drift::DriftModel m;
  m.seed = 3;
  const auto expected = drift::drift_odometry(ref2d, m);
  for (std::size_t i = 0; i < 30; ++i) {
    EXPECT_NEAR(ref[i].t, 0.5 * i, 1e-6);
    EXPECT_NEAR(io::to_seconds(back.scans[i]->timestamp), ref[i].t, 1e-6);
    EXPECT_NEAR(ref2d[i].x(), 0.5 * i, 1e-6) << "the reference is the log's pose";
    EXPECT_NEAR(back.scan_odometry[i].x(), expected[i].x(), 1e-5);
    EXPECT_NEAR(back.odometry[i]->odometry.phi(), expected[i].phi(), 1e-5);
  }
  EXPECT_FALSE(back.scans[0]->getScanRangeValidity(2)) << "12 m is beyond the log's 10 m maximum";
  EXPECT_GT(expected.back().distanceTo(ref2d.back()), 0.05) << "the default model drifts";
  std::ifstream j(dir + "/s.json");
  const auto js = io::Json::parse(j);
  EXPECT_EQ(js["scans"], 30) << js;
  EXPECT_TRUE(js["scans"].is_number_integer()) << js;
  EXPECT_EQ(js["stamps"], "synthesized") << js;
  EXPECT_EQ(js["seed"], 3) << js;
}

TEST(CarmenDriftTool, BadInputsFailClearly) {
  const auto dir = test::temp_dir("carmen_drift");
  std::string out;
  EXPECT_EQ(test::run(exe() + " --in " + dir + "/missing.log --out " + dir + "/o.clf --reference " + dir + "/r.tum 2>&1", &out), 1);
  EXPECT_NE(out.find("missing.log"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/o.clf"));
  EXPECT_EQ(test::run(exe() + " --in x --out y 2>&1", &out), 2);
  EXPECT_NE(out.find("--reference"), std::string::npos) << out;
  EXPECT_EQ(test::run(exe() + " --in x --out y --reference z --scale abc 2>&1", &out), 2);
  EXPECT_NE(out.find("--scale: 'abc' is not a number"), std::string::npos) << out;
  EXPECT_EQ(test::run(exe() + " --in x --out y --reference z --restamp sometimes 2>&1", &out), 2);
  EXPECT_NE(out.find("--restamp"), std::string::npos) << out;
  EXPECT_EQ(test::run(exe() + " --in x --out y --reference z --scale 0.7 2>&1", &out), 2);
  EXPECT_NE(out.find("--scale must be in (-0.5, 0.5)"), std::string::npos) << out;
  EXPECT_EQ(test::run(exe() + " --help", &out), 0);
  EXPECT_NE(out.find("--heading-bias-deg"), std::string::npos) << out;
}

TEST(CarmenDriftTool, RadishLogDriftsByMetres) {
  const std::string data = test::data_dir();
  const std::string log = data + "/radish-corrected-carmen/aces-corrected.log.gz";
  if (data.empty() || !std::filesystem::exists(log)) GTEST_SKIP() << "Radish data not found (SLAM_DATA_DIR): " << log;
  const auto dir = test::temp_dir("carmen_drift");
  std::string out;
  ASSERT_EQ(test::run(exe() + " --in " + log + " --out " + dir + "/aces.clf.gz --reference " + dir + "/aces.tum --json " +
                          dir + "/s.json 2>&1", &out), 0) << out;
  std::ifstream j(dir + "/s.json");
  const auto js = io::Json::parse(j);
  EXPECT_EQ(js["scans"], 440) << js;
  EXPECT_GT(js["dead_reckoning_max_error_m"].get<double>(), 5.0) << "over 323 m the default model should be metres off: " << js;
}
