#include "slam/texture/floor_filter.hpp"

#include <gtest/gtest.h>

#include "synthetic_floor.hpp"

namespace slam::texture {
namespace {

std::vector<ColorPoint> floor_with_box(const mrpt::poses::CPose3D& true_pose) {
  const kinect::KinectModel k;
  auto pts = body_cloud(test::render_floor(k, true_pose, test::tile_colour).disparity,
                        test::render_floor(k, true_pose, test::tile_colour).rgb, k, CloudOptions{});
  // A box face 1.5 m ahead (clutter the floor fit must ignore).
  for (int a = 0; a < 40; ++a)
    for (int b = 0; b < 40; ++b) {
      ColorPoint p;
      p.x = 1.5f;
      p.y = -0.4f + 0.02f * a;
      p.z = 0.05f + 0.01f * b;
      pts.push_back(p);
    }
  return pts;
}

TEST(FloorFilter, BothMethodsFindALevelFloor) {
  const auto pts = floor_with_box(mrpt::poses::CPose3D());
  for (const std::string method : {"ransac", "height"}) {
    FloorOptions o;
    o.method = method;
    const auto floor = select_floor(pts, mrpt::poses::CPose3D(), o);
    EXPECT_GT(floor.size(), (pts.size() - 1600) * 9 / 10) << method;
    for (const auto& p : floor) ASSERT_LT(std::abs(p.z), 0.05) << method;
  }
}

TEST(FloorFilter, RansacKeepsATiltedFloorWhereHeightFails) {
  // The robot is pitched (on a ramp) but its pose says level: in the body
  // frame the floor is a plane tilted by 0.15 rad.
  const mrpt::poses::CPose3D truth(0, 0, 0, 0.0, 0.15, 0.0);
  const auto pts = floor_with_box(truth);
  const std::size_t floor_points = pts.size() - 1600;
  FloorOptions o;
  FloorPlane plane;
  const auto ransac = select_floor(pts, mrpt::poses::CPose3D(), o, &plane);
  ASSERT_TRUE(plane.found);
  EXPECT_NEAR(std::acos(plane.nz), 0.15, 0.01);
  EXPECT_GT(ransac.size(), floor_points * 9 / 10);
  // Projected onto the plane: every kept point is (nearly) on the true floor.
  for (const auto& p : ransac) {
    const auto w = truth.composePoint(mrpt::math::TPoint3D(p.x, p.y, p.z));
    ASSERT_LT(std::abs(w.z), 0.01);
  }
  o.method = "height";
  const auto height = select_floor(pts, mrpt::poses::CPose3D(), o);
  EXPECT_LT(height.size(), floor_points / 5);
}

TEST(FloorFilter, NoFloorInView) {
  std::vector<ColorPoint> wall;
  for (int a = 0; a < 100; ++a)
    for (int b = 0; b < 100; ++b) {
      ColorPoint p;
      p.x = 2.0f;
      p.y = -1.0f + 0.02f * a;
      p.z = 0.2f + 0.02f * b;
      wall.push_back(p);
    }
  FloorPlane plane;
  EXPECT_TRUE(select_floor(wall, mrpt::poses::CPose3D(), FloorOptions{}, &plane).empty());
  EXPECT_FALSE(plane.found);
}

TEST(FloorFilter, Deterministic) {
  const auto pts = floor_with_box(mrpt::poses::CPose3D(0, 0, 0, 0.0, 0.1, 0.05));
  FloorPlane a, b;
  const auto fa = select_floor(pts, mrpt::poses::CPose3D(), FloorOptions{}, &a);
  const auto fb = select_floor(pts, mrpt::poses::CPose3D(), FloorOptions{}, &b);
  ASSERT_EQ(fa.size(), fb.size());
  EXPECT_EQ(a.nx, b.nx);
  EXPECT_EQ(a.d, b.d);
}

}  // namespace
}  // namespace slam::texture
