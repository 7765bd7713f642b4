#include "slam/texture/rgbd_cloud.hpp"

#include <gtest/gtest.h>

#include "synthetic_floor.hpp"

namespace slam::texture {
namespace {

TEST(RgbdCloud, FlatFloorBackProjectsToZeroHeight) {
  const kinect::KinectModel k;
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
  const kinect::KinectModel k;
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

// The RGB frame taken 1.5 degrees of turn and 2 cm of travel after the disparity frame:
// registered as if at rest, many points take a neighbour tile's colour; moved into the
// camera as it stood at the RGB stamp, they take their own.
TEST(RgbdCloud, RgbMotionCompensationUndoesTheMotionBetweenStamps) {
  const kinect::KinectModel k;
  const mrpt::poses::CPose3D at_disparity(1.0, 2.0, 0.0, 0.7, 0.0, 0.0);
  const mrpt::poses::CPose3D motion(0.02, 0.0, 0.0, 1.5 * M_PI / 180.0, 0.0, 0.0);
  const auto d = test::render_floor(k, at_disparity, test::tile_colour);
  const auto c = test::render_floor(k, at_disparity + motion, test::tile_colour);
  CloudOptions o;
  o.stride = 2;
  // render_floor paints only the RGB pixels the registration reaches from a depth pixel (the rest
  // stay magenta); a moved camera also reads the others, which are not checked.
  auto wrong = [&](const std::vector<ColorPoint>& body) {
    std::size_t n = 0, checked = 0;
    for (const auto& p : body) {
      if (p.r == 255 && p.g == 0 && p.b == 255) continue;
      ++checked;
      const auto w = at_disparity.composePoint(mrpt::math::TPoint3D(p.x, p.y, p.z));
      const auto t = test::tile_colour(w.x, w.y);
      n += (t[0] != p.r || t[1] != p.g || t[2] != p.b);
    }
    EXPECT_GT(checked, body.size() * 9 / 10);
    return double(n) / double(checked);
  };
  const auto at_rest = body_cloud(d.disparity, c.rgb, k, o);
  const auto moved = body_cloud(d.disparity, c.rgb, k, o, nullptr, &motion);
  ASSERT_GT(moved.size(), 30000u);
  const double ideal = wrong(body_cloud(d.disparity, d.rgb, k, o));  // both images at one pose
  EXPECT_GT(wrong(at_rest), ideal + 0.08);
  EXPECT_LT(wrong(moved), ideal + 0.01);
  // No motion: the same points and colours as without compensation.
  const mrpt::poses::CPose3D none;
  const auto still = body_cloud(d.disparity, d.rgb, k, o, nullptr, &none);
  const auto plain = body_cloud(d.disparity, d.rgb, k, o);
  ASSERT_EQ(still.size(), plain.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < still.size(); ++i)
    differ += still[i].r != plain[i].r || still[i].g != plain[i].g || still[i].b != plain[i].b;
  EXPECT_LT(differ, still.size() / 1000);
}

TEST(RgbdCloud, RejectsWrongImageSize) {
  io::DepthImage16 d;
  d.width = 10;
  d.height = 10;
  d.pixels.assign(100, 500);
  io::ColorImage c;
  EXPECT_THROW(body_cloud(d, c, kinect::KinectModel{}, CloudOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace slam::texture
