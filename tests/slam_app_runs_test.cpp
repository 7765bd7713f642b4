// slam_app end to end on a small simulated room (slam_sim): the outputs are
// the same bytes for any thread count, and one bad encoder sample is a clear
// error naming the data and the scan, not std::terminate.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../tools/slam_sim/src/test_worlds.hpp"
#include "slam/io/npz.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

const std::string app = std::string(SLAM_BINARY_DIR) + "/apps/slam_app/slam_app";

std::string read_all(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The tiny room of the simulator's tests, with 3 RGB-D frames; returns the data folder.
std::string simulate(const std::string& dir) {
  slam::test::write_file(dir + "/room.ini", slam::sim::test_worlds::room());
  std::string out;
  EXPECT_EQ(slam::test::run(std::string(SLAM_SIM_EXE) + " --ini " + dir + "/room.ini --out " + dir + "/data --quiet",
                            &out),
            0)
      << out;
  slam::test::write_file(dir + "/run.ini",
                         "[input]\nformat = ece276a\npath = data\ndataset = 7\nuse_camera = true\n"
                         "[robot]\nlidar_x = 0.30\nlidar_z = 0.51\n[slam]\nparticles = 8\n[refine]\nenabled = true\n");
  return dir + "/data";
}

TEST(SlamAppRuns, SameBytesForAnyThreadCount) {
  const auto dir = slam::test::temp_dir("runs");
  simulate(dir);
  for (const char* threads : {"1", "3"}) {
    std::string out;
    ASSERT_EQ(slam::test::run(app + " --ini " + dir + "/run.ini --set run.threads=" + threads + " --out " + dir +
                                  "/out" + threads + " --quiet",
                              &out),
              0)
        << out;
  }
  std::size_t compared = 0;
  for (const auto& e : fs::directory_iterator(dir + "/out1")) {
    const auto name = e.path().filename().string();
    if (name == "summary.json") continue;  // holds timings
    ASSERT_TRUE(fs::exists(dir + "/out3/" + name)) << name;
    EXPECT_TRUE(read_all(e.path()) == read_all(dir + "/out3/" + name)) << name << " depends on the thread count";
    ++compared;
  }
  EXPECT_GE(compared, 11u) << "trajectories, maps, texture";
}

TEST(SlamAppRuns, ABadEncoderSampleIsAClearError) {
  const auto dir = slam::test::temp_dir("runs");
  const auto data = simulate(dir);
  // One sample of 2e9 ticks (a glitch; int32 counts): a jump of 4 400 km.
  const auto enc = slam::io::NpzFile::read(data + "/Encoders7.npz");
  const auto counts = enc.at("counts").as_int64();
  slam::io::NpyArray bad;
  bad.dtype = slam::io::NpyArray::DType::I32;
  bad.shape = enc.at("counts").shape;
  std::vector<std::int32_t> v(counts.begin(), counts.end());
  const std::size_t n = bad.shape[1];
  for (std::size_t w = 0; w < 4; ++w) v[w * n + n / 2] = 2000000000;
  bad.bytes.resize(v.size() * sizeof(std::int32_t));
  std::memcpy(bad.bytes.data(), v.data(), bad.bytes.size());
  const std::map<std::string, slam::io::NpyArray> arrays{{"counts", bad}, {"time_stamps", enc.at("time_stamps")}};
  slam::io::write_npz(data + "/Encoders7.npz", arrays, true);
  std::string out;
  // [odometry] max_speed holds such an interval at the previous speeds (the
  // fault suite checks that). Lifted, the jump reaches the SLAM stage, whose
  // memory check refuses maps of that size before allocating anything (the
  // filter's own map guard is tested in rbpf_slam_test): a clear error, not
  // std::terminate.
  EXPECT_EQ(slam::test::run(app + " --ini " + dir + "/run.ini --set odometry.max_speed=1e12 --out " + dir +
                                "/out --quiet",
                            &out),
            1)
      << out;
  EXPECT_NE(out.find("slam_app: error: [slam] resolution = 0.05 m: maps of the "), std::string::npos) << out;
  EXPECT_NE(out.find("(or check the odometry)"), std::string::npos) << out;
  EXPECT_EQ(out.find("terminate"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/out/trajectory.tum"));
}

}  // namespace
