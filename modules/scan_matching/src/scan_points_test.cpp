#include "slam/scan_matching/scan_points.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace slam::scan_matching {
namespace {

// Five beams over 90 degrees, the sensor 0.2 m ahead and turned 0.1 rad on the robot.
mrpt::obs::CObservation2DRangeScan::Ptr five_beams(bool right_to_left) {
  auto s = mrpt::obs::CObservation2DRangeScan::Create();
  s->aperture = static_cast<float>(M_PI / 2);
  s->rightToLeft = right_to_left;
  s->maxRange = 10.f;
  s->sensorPose = mrpt::poses::CPose3D(0.2, 0, 0.3, 0.1, 0, 0);
  s->resizeScan(5);
  const float ranges[5] = {1.0f, 0.05f, 2.0f, 10.0f, 6.0f};
  for (int i = 0; i < 5; ++i) {
    s->setScanRange(i, ranges[i]);
    s->setScanRangeValidity(i, true);
  }
  return s;
}

TEST(ScanRays, BeamDirectionsAndMount) {
  const auto scan = five_beams(true);
  const ScanRays rays(*scan);
  ASSERT_EQ(rays.size(), 5u);
  EXPECT_DOUBLE_EQ(rays.origin().x, 0.2);
  // Beam 0 points at -45 degrees from the sensor's axis, beam 4 at +45 (the aperture is a float).
  const double a0 = 0.1 - M_PI / 4, a4 = 0.1 + M_PI / 4;
  EXPECT_NEAR(rays.at(0, 1.0).x, 0.2 + std::cos(a0), 1e-6);
  EXPECT_NEAR(rays.at(0, 1.0).y, std::sin(a0), 1e-6);
  EXPECT_NEAR(rays.at(4, 2.0).y, 2 * std::sin(a4), 1e-6);
  // Left to right mirrors the beams about the sensor's axis.
  const ScanRays mirrored(*five_beams(false));
  EXPECT_NEAR(mirrored.at(0, 1.0).y, std::sin(a4), 1e-6);
}

TEST(ScanRays, OneRuleForWhatCountsAsAHit) {
  auto scan = five_beams(true);
  scan->setScanRangeValidity(2, false);
  const ScanRays rays(*scan);
  const RangeLimits limits{0.1, 5.0};
  EXPECT_EQ(rays.kind(0, limits), BeamKind::Hit);
  EXPECT_EQ(rays.kind(1, limits), BeamKind::NoReturn) << "shorter than min_range";
  EXPECT_EQ(rays.kind(2, limits), BeamKind::NoReturn) << "flagged invalid";
  EXPECT_EQ(rays.kind(3, limits), BeamKind::NoReturn) << "the scanner's maxRange is its no-return code";
  EXPECT_EQ(rays.kind(4, limits), BeamKind::BeyondRange);
  const auto points = scan_points(*scan, limits);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_DOUBLE_EQ(points[0].x, rays.at(0, 1.0).x);
  EXPECT_EQ(scan_points(*scan, RangeLimits{0.1, 6.0}).size(), 2u);
}

TEST(VoxelFilter, KeepsTheFirstPointOfEachVoxel) {
  const std::vector<Point2> pts{{0.01, 0.01}, {0.09, 0.02}, {0.15, 0.0}, {-0.01, 0.0}, {0.05, 0.05}};
  const auto out = voxel_filter(pts, 0.1);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_DOUBLE_EQ(out[0].x, 0.01);
  EXPECT_DOUBLE_EQ(out[1].x, 0.15);
  EXPECT_DOUBLE_EQ(out[2].x, -0.01);
}

}  // namespace
}  // namespace slam::scan_matching
