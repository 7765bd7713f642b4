#include "slam/texture/rgbd_cloud.hpp"

#include <gtest/gtest.h>

#include "synthetic_floor.hpp"

namespace slam::texture {
namespace {

TEST(RgbdCloud, FlatFloorBackProjectsToZeroHeight) {
  const KinectModel k;
  const mrpt::poses::CPose3D robot(1.0, 2.0, 0.0, 0.7, 0.0, 0.0);
  const auto f = test::render_floor(k, robot, test::tile_colour);
  CloudOptions o;
  o.stride = 1;
  CloudStats stats;
  const auto body = body_cloud(f.disparity, f.rgb, k, o, &stats);
  ASSERT_GT(body.size(), 100000u);
  EXPECT_EQ(stats.points, body.size());
  EXPECT_EQ(stats.pixels, 640u * 480u);
  EXPECT_GT(stats.invalid_disparity, 0u);  // the upper image rows see no floor
  std::size_t wrong_colour = 0;
  for (const auto& p : body) {
    const auto w = robot.composePoint(mrpt::math::TPoint3D(p.x, p.y, p.z));
    ASSERT_LT(std::abs(w.z), 0.01) << "at depth " << p.depth;
    ASSERT_GE(p.depth, o.min_depth);
    ASSERT_LE(p.depth, o.max_depth);
    const auto c = test::tile_colour(w.x, w.y);
    wrong_colour += (c[0] != p.r || c[1] != p.g || c[2] != p.b);
  }
  // Only points within a few mm of a tile edge may take a neighbour's colour.
  EXPECT_LT(wrong_colour, body.size() / 50);
}

TEST(RgbdCloud, StrideAndRangeLimitTheWork) {
  const KinectModel k;
  const auto f = test::render_floor(k, mrpt::poses::CPose3D(), test::tile_colour);
  CloudOptions o;
  o.stride = 4;
  o.max_depth = 2.0;
  CloudStats stats;
  const auto body = body_cloud(f.disparity, f.rgb, k, o, &stats);
  EXPECT_EQ(stats.pixels, 160u * 120u);
  EXPECT_GT(stats.out_of_range, 0u);
  for (const auto& p : body) EXPECT_LE(p.depth, 2.0);
}

TEST(RgbdCloud, RejectsWrongImageSize) {
  io::DepthImage16 d;
  d.width = 10;
  d.height = 10;
  d.pixels.assign(100, 500);
  io::ColorImage c;
  EXPECT_THROW(body_cloud(d, c, KinectModel{}, CloudOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace slam::texture
