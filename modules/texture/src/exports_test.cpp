// Every 3-D export read back with the libraries' own readers.
#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <filesystem>
#include <memory>

#include "slam/texture/texture_builder.hpp"
#include "synthetic_floor.hpp"
#include "test_support.hpp"

namespace slam::texture {
namespace {

TEST(Exports, PcdRoundTripKeepsPointsAndColours) {
  const auto dir = slam::test::temp_dir("texture_export");
  std::vector<ColorPoint> pts;
  for (int i = 0; i < 50; ++i) {
    ColorPoint p;
    p.x = 0.1f * i;
    p.y = -0.5f;
    p.z = 0.25f;
    p.r = static_cast<std::uint8_t>(i);
    p.g = 100;
    p.b = 200;
    pts.push_back(p);
  }
  write_pcd(dir + "/a.pcd", pts);
  pcl::PointCloud<pcl::PointXYZRGB> back;
  ASSERT_EQ(pcl::io::loadPCDFile(dir + "/a.pcd", back), 0);
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_FLOAT_EQ(back[i].x, pts[i].x);
    EXPECT_EQ(back[i].r, pts[i].r);
    EXPECT_EQ(back[i].b, 200);
  }
  // Voxel downsampling averages positions and colours within a voxel.
  const auto down = voxel_downsample({pts[0], pts[1]}, 0.5);
  ASSERT_EQ(down.size(), 1u);
  EXPECT_NEAR(down[0].x, 0.05, 1e-6);
  EXPECT_NEAR(down[0].r, 0.5, 1.0);
}

TEST(Exports, RunExportsLoadBack) {
  const auto dir = slam::test::temp_dir("texture_export");
  const kinect::KinectModel k;
  std::vector<FrameJob> jobs;
  for (int f = 0; f < 3; ++f) {
    FrameJob j;
    j.t = f;
    j.body_in_world = mrpt::poses::CPose3D(0.4 * f, 0, 0, 0, 0, 0);
    const auto img = test::render_floor(k, j.body_in_world, test::tile_colour, 4.0);
    j.disparity_path = dir + "/d" + std::to_string(f) + ".png";
    j.rgb_path = dir + "/c" + std::to_string(f) + ".png";
    io::write_depth_png(j.disparity_path, img.disparity);
    io::write_color_png(j.rgb_path, img.rgb);
    jobs.push_back(j);
  }
  io::GeoRef g;
  g.origin_x = -1;
  g.origin_y = -4;
  g.width = 140;
  g.height = 160;
  TextureOptions o;
  o.export_3d = true;
  TextureBuilder b(g, o);
  b.add_frames(jobs);
  // One lidar scan straight ahead hitting a wall 3 m away, lidar 0.5 m up.
  auto scan = mrpt::obs::CObservation2DRangeScan::Create();
  scan->aperture = 0.5f;
  scan->resizeScanAndAssign(11, 3.0f, true);
  scan->sensorPose = mrpt::poses::CPose3D(0, 0, 0.5, 0, 0, 0);
  scan->timestamp = io::from_seconds(1.0);
  b.add_lidar({scan}, {{0.0, mrpt::poses::CPose3D()}, {2.0, mrpt::poses::CPose3D()}});
  EXPECT_EQ(b.stats().lidar_scans, 1u);
  b.write_3d(dir);

  pcl::PointCloud<pcl::PointXYZRGB> floor, cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(dir + "/floor.pcd", floor), 0);
  ASSERT_EQ(pcl::io::loadPCDFile(dir + "/cloud.pcd", cloud), 0);
  EXPECT_GT(floor.size(), 1000u);
  EXPECT_GE(cloud.size(), floor.size());
  std::size_t right_colour = 0;
  for (const auto& p : floor) {
    ASSERT_LT(std::abs(p.z), 0.01f);
    ASSERT_GT(p.x, 0.0f);
    ASSERT_LT(p.x, 0.8f + 4.5f);  // last pose + camera offset + render range (4 m along the axis)
    const auto c = test::tile_colour(p.x, p.y);
    right_colour += std::abs(p.r - c[0]) <= 3 && std::abs(p.g - c[1]) <= 3 && std::abs(p.b - c[2]) <= 3;
  }
  EXPECT_GT(right_colour, floor.size() * 9 / 10);  // only voxels on tile edges mix colours

  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(dir + "/map.bt"));
  EXPECT_NEAR(tree.getResolution(), o.octomap.resolution, 1e-9);
  // The floor 1.5 m ahead is occupied, the air above it free, the lidar's wall occupied.
  auto* floor_node = tree.search(1.5, 0.0, -0.01);
  ASSERT_NE(floor_node, nullptr);
  EXPECT_TRUE(tree.isNodeOccupied(floor_node));
  auto* air = tree.search(1.5, 0.0, 0.2);
  ASSERT_NE(air, nullptr);
  EXPECT_FALSE(tree.isNodeOccupied(air));
  auto* wall = tree.search(3.0, 0.0, 0.5);
  ASSERT_NE(wall, nullptr);
  EXPECT_TRUE(tree.isNodeOccupied(wall));

  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(dir + "/map_color.ot"));
  ASSERT_NE(abstract, nullptr);
  auto* color = dynamic_cast<octomap::ColorOcTree*>(abstract.get());
  ASSERT_NE(color, nullptr);
  std::size_t occupied = 0, coloured_right = 0;
  for (auto it = color->begin_leafs(); it != color->end_leafs(); ++it) {
    if (!color->isNodeOccupied(*it)) continue;
    ++occupied;
    const auto c = test::tile_colour(it.getX(), it.getY());
    const auto n = it->getColor();
    coloured_right += std::abs(n.r - c[0]) <= 10 && std::abs(n.g - c[1]) <= 10 && std::abs(n.b - c[2]) <= 10;
  }
  EXPECT_GT(occupied, 500u);
  EXPECT_GT(coloured_right, occupied * 8 / 10);
}

TEST(Exports, OffByDefaultWritesNothing) {
  const auto dir = slam::test::temp_dir("texture_export");
  io::GeoRef g;
  g.width = g.height = 10;
  TextureBuilder b(g, TextureOptions{});
  b.write_3d(dir);
  EXPECT_FALSE(std::filesystem::exists(dir + "/cloud.pcd"));
}

}  // namespace
}  // namespace slam::texture
