// The course configurations end to end: config/ds20.ini on a complete
// course-format folder (made by the simulator) writes every promised output;
// on a folder without camera data it writes the rest and says why not.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "slam/io/images.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

const std::string app = std::string(SLAM_BINARY_DIR) + "/apps/slam_app/slam_app";
const std::string sim = std::string(SLAM_BINARY_DIR) + "/tools/slam_sim/slam_sim";
const std::string ds20 = std::string(SLAM_SOURCE_DIR) + "/config/ds20.ini";

// A 6 x 4 m room driven once around (about 15 s), a few camera frames: data set 20.
const char* const kWorld = R"(
[world]
name = course_config_test
seed = 3
dataset = 20
start_time = 1500000000.0
wall_height = 2.0
[walls]
outer = rectangle 0 0 6 4
inner = segment 2.5 2.0 3.5 2.0
[obstacles]
crate = box 4.8 3.2 0.5 0.4 10 height=0.7 color=150,90,40
[floor]
resolution = 0.01
[motion]
waypoints = 1.0 1.0  5.0 1.0  5.0 3.0  1.0 3.0
laps = 1
start_pause = 0.5
end_pause = 0.5
[kinect]
rate = 2
start_delay = 0.6
max_frames = 6
)";

std::string read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class CourseConfig : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = slam::test::temp_dir("course_config_data");
    slam::test::write_file(data_ + "/world.ini", kWorld);
    std::string out;
    ASSERT_EQ(slam::test::run(sim + " --ini " + data_ + "/world.ini --out " + data_ + "/set --quiet", &out), 0) << out;
  }
  static void TearDownTestSuite() { fs::remove_all(data_); }
  static std::string data_;
};
std::string CourseConfig::data_;

TEST_F(CourseConfig, CompleteFolderWritesTextureCloudsAndOctrees) {
  const auto out_dir = slam::test::temp_dir("course_config_full");
  std::string out;
  ASSERT_EQ(slam::test::run(app + " --ini " + ds20 + " --set input.path=" + data_ + "/set --out " + out_dir, &out), 0)
      << out;
  EXPECT_EQ(out.find("warning:"), std::string::npos) << out;
  for (const char* f : {"trajectory.tum", "map.pgm", "map.yaml", "map.png", "path.png", "texture.png", "texture.yaml",
                        "texture_path.png", "floor.pcd", "cloud.pcd", "map.bt", "map_color.ot", "summary.json"})
    EXPECT_TRUE(fs::exists(out_dir + "/" + f) && fs::file_size(out_dir + "/" + f) > 0) << f;
  EXPECT_EQ(read(out_dir + "/map.bt").rfind("# Octomap OcTree binary file", 0), 0u);
  EXPECT_EQ(read(out_dir + "/map_color.ot").rfind("# Octomap OcTree file", 0), 0u);
  EXPECT_NE(read(out_dir + "/floor.pcd").find("FIELDS x y z rgb"), std::string::npos);
  const std::string summary = read(out_dir + "/summary.json");
  EXPECT_NE(summary.find("\"warnings\":[]"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"frames_textured\":6"), std::string::npos) << summary;

  // map.pgm and texture.png: one pixel per map cell, the same grid (their yaml files say so);
  // map.png and texture_path.png: the same area enlarged to read on a screen.
  const auto texture = slam::io::read_color_png(out_dir + "/texture.png");
  const std::string pgm = read(out_dir + "/map.pgm");
  std::istringstream header(pgm.substr(2));
  int w = 0, h = 0;
  header >> w >> h;
  EXPECT_EQ(texture.width, w);
  EXPECT_EQ(texture.height, h);
  const auto yaml = read(out_dir + "/texture.yaml"), map_yaml = read(out_dir + "/map.yaml");
  EXPECT_NE(yaml.find("image: texture.png"), std::string::npos);
  EXPECT_EQ(yaml.substr(yaml.find("resolution:"), 40), map_yaml.substr(map_yaml.find("resolution:"), 40));
  for (const char* f : {"map.png", "texture_path.png"}) {
    const auto view = slam::io::read_color_png(out_dir + "/" + f);
    EXPECT_GE(std::max(view.width, view.height), 1500) << f;
    EXPECT_EQ(view.width % w, 0) << f;
    EXPECT_EQ(view.width / w, view.height / h) << f;
  }
  fs::remove_all(out_dir);
}

TEST_F(CourseConfig, FolderWithoutCameraDataWritesTheRestAndWarns) {
  // The same set without Kinect20.npz and dataRGBD/.
  const auto folder = slam::test::temp_dir("course_config_nocam");
  for (const char* f : {"Encoders20.npz", "Hokuyo20.npz", "Imu20.npz"})
    fs::copy_file(data_ + "/set/" + f, folder + "/" + f);
  const auto out_dir = folder + "/out";
  std::string out;
  ASSERT_EQ(slam::test::run(app + " --ini " + ds20 + " --set input.path=" + folder + " --out " + out_dir, &out), 0)
      << out;
  EXPECT_NE(out.find("warning: " + folder + ": no camera data (Kinect20.npz, "), std::string::npos) << out;
  for (const char* f : {"trajectory.tum", "map.pgm", "map.yaml", "map.png", "path.png", "summary.json"})
    EXPECT_TRUE(fs::exists(out_dir + "/" + f)) << f;
  for (const char* f : {"texture.png", "texture.yaml", "texture_path.png", "floor.pcd", "cloud.pcd", "map.bt",
                        "map_color.ot"})
    EXPECT_FALSE(fs::exists(out_dir + "/" + f)) << f;
  const std::string summary = read(out_dir + "/summary.json");
  EXPECT_NE(summary.find("no camera data"), std::string::npos) << summary;
  EXPECT_NE(summary.find("not written: texture.png, texture.yaml, texture_path.png, floor.pcd, cloud.pcd, map.bt, "
                         "map_color.ot"),
            std::string::npos)
      << summary;

  // Kinect20.npz without its images: the same, naming the missing folders.
  fs::copy_file(data_ + "/set/Kinect20.npz", folder + "/Kinect20.npz");
  ASSERT_EQ(slam::test::run(app + " --ini " + ds20 + " --set input.path=" + folder + " --out " + out_dir, &out), 0)
      << out;
  EXPECT_NE(out.find("dataRGBD/Disparity20"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(out_dir + "/texture.png"));

  // Camera data there but switched off: said too.
  fs::copy(data_ + "/set/dataRGBD", folder + "/dataRGBD", fs::copy_options::recursive);
  ASSERT_EQ(slam::test::run(app + " --ini " + ds20 + " --set input.path=" + folder +
                                " --set input.use_camera=false --set texture.export_3d=false --out " + out_dir,
                            &out),
            0)
      << out;
  EXPECT_NE(out.find("camera data present (Kinect20.npz, dataRGBD/) but [input] use_camera = false"),
            std::string::npos)
      << out;
  fs::remove_all(folder);
}

}  // namespace
