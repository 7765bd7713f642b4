// End-to-end tests of the slam_eval command line.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "slam/io/json_file.hpp"
#include "slam/io/tum.hpp"
#include "test_support.hpp"

namespace {

std::string exe() { return SLAM_EVAL_EXE; }

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Square loop of 0.1 m steps; `yaw_bias` is added to the heading of every pose.
std::vector<slam::io::TumPose> square(double yaw_bias, double dx = 0) {
  std::vector<slam::io::TumPose> out;
  double t = 1000.0;
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < 20; ++k) {
      const double yaw = side * M_PI / 2;
      double x = 0, y = 0;
      const double s = 0.1 * k;
      switch (side) {
        case 0: x = s; break;
        case 1: x = 2; y = s; break;
        case 2: x = 2 - s; y = 2; break;
        default: y = 2 - s;
      }
      out.push_back({t, mrpt::poses::CPose3D(x + dx, y, 0, yaw + yaw_bias, 0, 0)});
      t += 0.1;
    }
  return out;
}

TEST(SlamEvalCli, RelationsAndGroundTruthToJson) {
  const std::string dir = slam::test::temp_dir("slam_eval_cli");
  slam::io::write_tum(dir + "/gt.tum", square(0));
  slam::io::write_tum(dir + "/est.tum", square(0, 0.05));  // shifted 5 cm in x
  // One relation 1 m straight ahead on the first side (matched), one with an unknown stamp.
  slam::test::write_file(dir + "/r.relations",
                         "# t1 t2 x y z roll pitch yaw\n"
                         "1000.000000 1001.000000 1.0 0 0 0 0 0\n"
                         "1000.000000 1234.000000 1.0 0 0 0 0 0\n");
  std::string out;
  const int rc = slam::test::run(exe() + " --estimate " + dir + "/est.tum --relations " + dir +
                                     "/r.relations --ground-truth " + dir + "/gt.tum --rpe-delta-m 0.5 --json " +
                                     dir + "/out.json",
                                 &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("2 total, 1 evaluated, 1 unmatched"), std::string::npos) << out;
  EXPECT_NE(out.find(" 3: 1000.000000 1234.000000;"), std::string::npos) << out;
  const auto j = slam::io::Json::parse(read(dir + "/out.json"));
  // A pure shift: relation error 0, unaligned ATE 0.05, aligned 0, RPE 0.
  EXPECT_EQ(j["relations"]["translation_m"]["n"], 1) << j;
  EXPECT_TRUE(j["relations"]["unmatched"].is_number_integer()) << j;
  EXPECT_EQ(j["relations"]["unmatched"], 1) << j;
  EXPECT_LT(j["relations"]["translation_m"]["mean"].get<double>(), 1e-6) << j;
  EXPECT_EQ(j["ate"]["unaligned_m"]["n"], 80) << j;
  EXPECT_NEAR(j["ate"]["unaligned_m"]["mean"].get<double>(), 0.05, 1e-9) << j;
  EXPECT_LT(j["ate"]["aligned_m"]["rmse"].get<double>(), 1e-6) << j;
  EXPECT_EQ(j["rpe"]["delta"], 0.5) << j;
  EXPECT_GT(j["rpe"]["pairs"].get<int>(), 0) << j;
  EXPECT_LT(j["rpe"]["translation_m"]["rmse"].get<double>(), 1e-6) << j;
}

TEST(SlamEvalCli, FrameOnTheBody) {
  // A relation given in the frame of a laser 0.1 m ahead of the body, from
  // the start (heading 0) to the far corner (heading pi): the body's own
  // relation differs from it by 0.2 m, the laser's matches it.
  const std::string dir = slam::test::temp_dir("slam_eval_cli");
  slam::io::write_tum(dir + "/est.tum", square(0));
  slam::test::write_file(dir + "/r.relations", "1000.0 1004.0 1.8 2.0 0 0 0 3.141592653589793\n");
  const std::string cmd = exe() + " --estimate " + dir + "/est.tum --relations " + dir + "/r.relations";
  std::string out;
  ASSERT_EQ(slam::test::run(cmd + " --json " + dir + "/body.json", &out), 0) << out;
  ASSERT_EQ(slam::test::run(cmd + " --frame 0.1,0,0 --json " + dir + "/laser.json", &out), 0) << out;
  EXPECT_NE(out.find("evaluated frame: (0.1, 0, 0 rad)"), std::string::npos) << out;
  const auto body = slam::io::Json::parse(read(dir + "/body.json"));
  EXPECT_EQ(body["relations"]["translation_m"]["n"], 1) << body;
  EXPECT_NEAR(body["relations"]["translation_m"]["mean"].get<double>(), 0.2, 1e-9) << body;
  const auto laser = slam::io::Json::parse(read(dir + "/laser.json"));
  EXPECT_EQ(laser["frame"], slam::io::Json({{"x", 0.1}, {"y", 0.0}, {"yaw", 0.0}})) << laser;
  EXPECT_EQ(laser["relations"]["translation_m"]["n"], 1) << laser;
  EXPECT_LT(laser["relations"]["translation_m"]["mean"].get<double>(), 1e-6) << laser;
  EXPECT_EQ(slam::test::run(cmd + " --frame 0.1,0", &out), 2);
  EXPECT_NE(out.find("--frame: '0.1,0' is not X,Y,YAW"), std::string::npos) << out;
}

TEST(SlamEvalCli, BadInputAndUsage) {
  const std::string dir = slam::test::temp_dir("slam_eval_cli");
  slam::io::write_tum(dir + "/est.tum", square(0));
  slam::test::write_file(dir + "/bad.relations", "1000 1001 1 0 0 0 0 0\n1000 1001 1 0 0 zero 0 0\n");
  std::string out;
  EXPECT_EQ(slam::test::run(exe() + " --estimate " + dir + "/est.tum --relations " + dir + "/bad.relations", &out),
            1);
  EXPECT_NE(out.find(dir + "/bad.relations: line 2: field 6 (roll) 'zero' is not a number"), std::string::npos)
      << out;
  EXPECT_EQ(slam::test::run(exe() + " --estimate " + dir + "/missing.tum --relations " + dir + "/bad.relations",
                            &out),
            1);
  EXPECT_NE(out.find("missing.tum: file not found"), std::string::npos) << out;
  // No relation matches: reported, non-zero.
  slam::test::write_file(dir + "/other.relations", "5 6 1 0 0 0 0 0\n");
  EXPECT_EQ(slam::test::run(exe() + " --estimate " + dir + "/est.tum --relations " + dir + "/other.relations", &out),
            1);
  EXPECT_NE(out.find("no relation of"), std::string::npos) << out;
  EXPECT_NE(out.find("1 total, 0 evaluated, 1 unmatched"), std::string::npos) << out;
  // Usage errors: exit 2.
  EXPECT_EQ(slam::test::run(exe() + " --estimate " + dir + "/est.tum", &out), 2);
  EXPECT_NE(out.find("--relations and/or --ground-truth"), std::string::npos) << out;
  EXPECT_EQ(slam::test::run(exe() + " --estimate x --relations y --tolerance abc", &out), 2);
  EXPECT_NE(out.find("--tolerance: 'abc' is not a number"), std::string::npos) << out;
  EXPECT_EQ(slam::test::run(exe() + " --estimate x --relations y --rpe-delta-m 0", &out), 2);
  EXPECT_NE(out.find("--rpe-delta-m: '0' is not a positive number"), std::string::npos) << out;
  EXPECT_EQ(slam::test::run(exe() + " --bogus 1", &out), 2);
  EXPECT_NE(out.find("slam_eval: "), std::string::npos) << out;
  EXPECT_EQ(slam::test::run(exe() + " --help", &out), 0);
  EXPECT_NE(out.find("Usage: slam_eval"), std::string::npos) << out;
  EXPECT_NE(out.find("--ground-truth"), std::string::npos) << out;
}

}  // namespace
