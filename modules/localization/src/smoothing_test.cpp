#include "slam/localization/smoothing.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace slam::localization {
namespace {

TEST(Smoothing, EqualSpreadsMeetHalfWay) {
  const SpreadPose f{{1.0, 2.0, 0.10}, 0.04, 0.02}, b{{1.1, 1.9, 0.14}, 0.04, 0.02};
  const SpreadPose s = fuse(f, b, 0.5, 0.35);
  EXPECT_NEAR(s.pose.x(), 1.05, 1e-9);
  EXPECT_NEAR(s.pose.y(), 1.95, 1e-9);
  EXPECT_NEAR(s.pose.phi(), 0.12, 1e-9);
  EXPECT_NEAR(s.xy_std, 0.04 / std::sqrt(2.0), 1e-9);
}

TEST(Smoothing, TheTighterEstimateWeighsMore) {
  // Spreads 0.02 and 0.06: weights 9 : 1, whichever filter is the tighter one.
  const SpreadPose f{{0.0, 0.0, 0.0}, 0.02, 0.01}, b{{0.1, 0.0, 0.0}, 0.06, 0.01};
  EXPECT_NEAR(fuse(f, b, 0.5, 0.35).pose.x(), 0.01, 1e-9);
  EXPECT_NEAR(fuse(b, f, 0.5, 0.35).pose.x(), 0.01, 1e-9);
  EXPECT_NEAR(fuse(f, b, 0.5, 0.35).xy_std, 1.0 / std::sqrt(2500.0 + 2500.0 / 9.0), 1e-9);
}

TEST(Smoothing, SpreadsAreFlooredSoOneFilterCannotTakeAll) {
  // A collapsed cloud (spread 0) counts as min_std_xy, not as certainty.
  const SpreadPose f{{0.0, 0.0, 0.0}, 0.0, 0.0}, b{{0.1, 0.0, 0.0}, 0.0, 0.0};
  EXPECT_NEAR(fuse(f, b, 0.5, 0.35).pose.x(), 0.05, 1e-9);
}

TEST(Smoothing, HeadingsAverageAcrossPi) {
  const SpreadPose f{{0.0, 0.0, M_PI - 0.02}, 0.05, 0.02}, b{{0.0, 0.0, -M_PI + 0.04}, 0.05, 0.02};
  const double phi = fuse(f, b, 0.5, 0.35).pose.phi();
  EXPECT_NEAR(std::remainder(phi - (M_PI + 0.01), 2 * M_PI), 0.0, 1e-9);
}

TEST(Smoothing, EstimatesThatDisagreeKeepTheForwardOne) {
  const SpreadPose f{{0.0, 0.0, 0.0}, 0.05, 0.02};
  const SpreadPose far{{0.6, 0.0, 0.0}, 0.05, 0.02}, turned{{0.0, 0.0, 0.5}, 0.05, 0.02};
  EXPECT_DOUBLE_EQ(fuse(f, far, 0.5, 0.35).pose.x(), 0.0);
  EXPECT_DOUBLE_EQ(fuse(f, turned, 0.5, 0.35).pose.phi(), 0.0);
  EXPECT_DOUBLE_EQ(fuse(f, far, 0.5, 0.35).xy_std, 0.05);
}

}  // namespace
}  // namespace slam::localization
