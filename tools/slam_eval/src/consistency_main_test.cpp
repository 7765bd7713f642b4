// End-to-end tests of the slam_consistency command line.
#include <gtest/gtest.h>
#include <mrpt/poses/CPose3D.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "slam/io/json_file.hpp"

#include "slam/io/tum.hpp"
#include "test_support.hpp"

namespace {

std::string exe() { return SLAM_CONSISTENCY_EXE; }

}  // namespace

TEST(SlamConsistencyCli, ScoresATrajectoryAndNamesBadInputs) {
  const auto dir = slam::test::temp_dir("consistency");
  std::string ranges;
  for (int i = 0; i < 5; ++i) ranges += " 2.0";
  slam::test::write_file(dir + "/tiny.log", "FLASER 5" + ranges + " 0 0 0 0 0 0 10.0 host 10.0\n"
                                            "FLASER 5" + ranges + " 0.5 0 0 0.5 0 0 10.5 host 10.5\n");
  std::vector<slam::io::TumPose> two{{10.0, mrpt::poses::CPose3D(0, 0, 0, 0, 0, 0)},
                                     {10.5, mrpt::poses::CPose3D(0.5, 0, 0, 0, 0, 0)}};
  slam::io::write_tum(dir + "/two.tum", two);
  std::string out;
  ASSERT_EQ(slam::test::run(exe() + " --log " + dir + "/tiny.log --estimate " + dir + "/two.tum --json " + dir +
                                "/c.json",
                            &out),
            0)
      << out;
  EXPECT_NE(out.find("free share 0, local 0, excess 0"), std::string::npos) << out;
  EXPECT_NE(out.find("scans used 2"), std::string::npos) << out;
  std::ifstream json(dir + "/c.json");
  const auto j = slam::io::Json::parse(json);
  EXPECT_EQ(j["scans_used"], 2) << j;
  EXPECT_TRUE(j["beams"].is_number_integer()) << j;
  EXPECT_EQ(j["free_share"], 0.0) << j;
  two.push_back(two.back());
  slam::io::write_tum(dir + "/three.tum", two);
  EXPECT_EQ(slam::test::run(exe() + " --log " + dir + "/tiny.log --estimate " + dir + "/three.tum", &out), 1);
  EXPECT_NE(out.find("three.tum: 3 poses, but"), std::string::npos) << out;
  EXPECT_EQ(slam::test::run(exe() + " --estimate " + dir + "/two.tum", &out), 2) << out;
  EXPECT_EQ(slam::test::run(exe() + " --log " + dir + "/tiny.log --estimate " + dir + "/two.tum --lidar-x x", &out), 2);
  EXPECT_NE(out.find("--lidar-x: 'x' is not a number"), std::string::npos) << out;
}
