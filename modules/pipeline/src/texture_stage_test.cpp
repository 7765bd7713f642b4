#include "texture_stage.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/io/tum.hpp"
#include "slam/kinect/kinect_model.hpp"
#include "test_support.hpp"

namespace slam::pipeline {
namespace {

namespace fs = std::filesystem;

// A grey floor with one bright stripe, seen straight down from the Kinect's
// nominal pose: enough to check the stage end to end (the texture module's
// own tests check the geometry and colours in detail).
io::SensorLog synthetic_log(const std::string& dir, int n) {
  const kinect::KinectModel k;
  io::SensorLog log;
  log.source = dir;
  const auto cam = k.optical_in_body();
  for (int f = 0; f < n; ++f) {
    io::DepthImage16 d;
    io::ColorImage c;
    d.width = c.width = k.width;
    d.height = c.height = k.height;
    d.pixels.assign(static_cast<std::size_t>(k.width) * k.height, 2047);
    c.rgb.assign(d.pixels.size() * 3, 128);
    const auto& rot = cam.getRotationMatrix();
    for (int j = 0; j < k.height; ++j)
      for (int i = 0; i < k.width; ++i) {
        const double ox = (i - k.cx) / k.fx, oy = (j - k.cy) / k.fy;
        const double dz = rot(2, 0) * ox + rot(2, 1) * oy + rot(2, 2);
        if (dz >= 0) continue;
        const double depth = -cam.z() / dz;
        if (depth > 4.0) continue;
        d.pixels[static_cast<std::size_t>(j) * k.width + i] =
            static_cast<std::uint16_t>(std::round(kinect::KinectModel::disparity_of_depth(depth)));
      }
    io::RgbdFrame fr;
    fr.t = 100.0 + f;
    fr.disparity_path = dir + "/d" + std::to_string(f) + ".png";
    io::write_depth_png(fr.disparity_path, d);
    if (f != 1) {  // frame 1 has no RGB partner
      fr.rgb_t = fr.t + 0.01;
      fr.rgb_path = dir + "/c" + std::to_string(f) + ".png";
      io::write_color_png(fr.rgb_path, c);
    }
    log.rgbd.push_back(fr);
  }
  return log;
}

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(TextureStage, WritesTextureAndCountsFrames) {
  const auto dir = slam::test::temp_dir("texture_stage");
  const auto log = synthetic_log(dir, 4);
  std::vector<odometry::TimedPose> estimate = {{99.0, mrpt::poses::CPose2D(0, 0, 0)},
                                               {102.5, mrpt::poses::CPose2D(1.0, 0, 0)}};
  TextureStageOptions o;
  const auto r = run_texture_stage(o, log, estimate, nullptr, nullptr, {dir, true});
  EXPECT_EQ(r.summary["unpaired_frames"], 1);
  EXPECT_EQ(r.summary["frames_outside_trajectory"], 1);
  EXPECT_EQ(r.summary["frames_textured"], 2);
  EXPECT_TRUE(r.summary["frames_textured"].is_number_integer());
  // Frames asked for but not textured are warnings, not just counts.
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[0].find("1 of 4 RGB-D frames have no RGB frame within"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[1].find("1 of 4 RGB-D frames lie outside the trajectory"), std::string::npos) << r.warnings[1];
  for (const char* f : {"texture.png", "texture.yaml", "texture_path.png"}) EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  EXPECT_FALSE(fs::exists(dir + "/cloud.pcd"));  // export_3d is off by default
  const auto yaml = read(dir + "/texture.yaml");
  EXPECT_NE(yaml.find("image: texture.png"), std::string::npos);
  EXPECT_NE(yaml.find("resolution: 0.050000"), std::string::npos);
  const auto img = io::read_color_png(dir + "/texture.png");
  std::size_t grey = 0;
  for (std::size_t p = 0; p < img.rgb.size(); p += 3) grey += img.rgb[p] == 128 && img.rgb[p + 2] == 128;
  EXPECT_GT(grey, 500u);
}

TEST(TextureStage, OccupancyGridAndTumTrajectoryAreUsed) {
  const auto dir = slam::test::temp_dir("texture_stage");
  const auto log = synthetic_log(dir, 3);
  io::write_tum(dir + "/truth.tum", {{90.0, mrpt::poses::CPose3D()}, {110.0, mrpt::poses::CPose3D(2, 0, 0, 0, 0, 0)}});
  TextureStageOptions o;
  o.trajectory = dir + "/truth.tum";
  o.builder.export_3d = true;
  io::GeoRef grid;
  grid.resolution = 0.1;
  grid.origin_x = -1;
  grid.origin_y = -3;
  grid.width = 80;
  grid.height = 60;
  // A trajectory from a file may be in another frame than the map: own grid.
  const auto r = run_texture_stage(o, log, {}, &grid, nullptr, {dir, true});
  EXPECT_EQ(r.summary["frames_textured"], 2);
  EXPECT_EQ(r.summary["grid"]["from_occupancy_map"], false);
  // With the estimate, the texture takes the occupancy map's grid.
  const std::vector<odometry::TimedPose> estimate = {{90.0, mrpt::poses::CPose2D()},
                                                     {110.0, mrpt::poses::CPose2D(2, 0, 0)}};
  o.trajectory.clear();
  const auto r2 = run_texture_stage(o, log, estimate, &grid, nullptr, {dir, true});
  EXPECT_EQ(r2.summary["grid"]["from_occupancy_map"], true);
  EXPECT_EQ(r2.summary["grid"]["width"], 80);
  const auto img = io::read_color_png(dir + "/texture.png");
  EXPECT_EQ(img.width, 80);
  EXPECT_EQ(img.height, 60);
  for (const char* f : {"floor.pcd", "cloud.pcd", "map.bt", "map_color.ot"}) EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;

  // The map's cells limit the paint: with every cell occupied (map_server 0) nothing is painted.
  const std::vector<std::uint8_t> walls(80 * 60, 0);
  const auto r3 = run_texture_stage(o, log, estimate, &grid, &walls, {dir, true});
  EXPECT_EQ(r3.summary["paint_cells"], "free");
  EXPECT_EQ(r3.summary["observed_cells"], 0);
  EXPECT_GT(r3.summary["masked_samples"], 0);
  o.paint_cells = "all";
  const auto r4 = run_texture_stage(o, log, estimate, &grid, &walls, {dir, true});
  EXPECT_EQ(r4.summary["paint_cells"], "all");
  EXPECT_GT(r4.summary["observed_cells"], 0);
}

TEST(TextureStage, MissingTrajectoryFileIsAnInputError) {
  const auto dir = slam::test::temp_dir("texture_stage");
  TextureStageOptions o;
  o.trajectory = dir + "/absent.tum";
  EXPECT_THROW(run_texture_stage(o, io::SensorLog{}, {}, nullptr, nullptr, {dir, true}), io::InputError);
}

}  // namespace
}  // namespace slam::pipeline
