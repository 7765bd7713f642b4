#include "slam/odometry/scan_odometry.hpp"

#include <gtest/gtest.h>

#include "slam/io/error.hpp"

using namespace slam;

namespace {

// Reports along +x at 1 m/s from t = 10 s; scans at t = 10.5 and 11.5 s whose stored poses lag by 0.3 m.
io::SensorLog log_with_reports(double velocity) {
  io::SensorLog log;
  log.source = "test.clf";
  for (int i = 0; i < 3; ++i) {
    auto o = mrpt::obs::CObservationOdometry::Create();
    o->timestamp = io::from_seconds(10.0 + i);
    o->odometry = mrpt::poses::CPose2D(1.0 * i, 0, 0);
    o->hasVelocities = true;
    o->velocityLocal = mrpt::math::TTwist2D(velocity, 0, 0);
    log.odometry.push_back(o);
  }
  for (double t : {10.5, 11.5}) {
    auto s = mrpt::obs::CObservation2DRangeScan::Create();
    s->timestamp = io::from_seconds(t);
    log.scans.push_back(s);
    log.scan_odometry.emplace_back(t - 10.0 - 0.3, 0, 0);
  }
  return log;
}

TEST(OdometryAtScans, InterpolatesReportsOrTakesTheScanPoses) {
  auto log = log_with_reports(1.0);
  const auto reports = odometry::odometry_at_scans(log, true, true);
  ASSERT_EQ(reports.size(), 2u);
  EXPECT_DOUBLE_EQ(reports[0].t, 10.5);
  EXPECT_NEAR(reports[0].pose.x(), 0.5, 1e-9);
  EXPECT_NEAR(reports[1].pose.x(), 1.5, 1e-9);
  const auto stored = odometry::odometry_at_scans(log, false, true);
  EXPECT_NEAR(stored[1].pose.x(), 1.2, 1e-9);
  EXPECT_TRUE(log.warnings.empty());
}

TEST(OdometryAtScans, RepairsReversingAndSaysSo) {
  auto log = log_with_reports(-1.0);
  const auto out = odometry::odometry_at_scans(log, true, true);
  EXPECT_NEAR(out[1].pose.x(), -1.5, 1e-9);
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_NE(log.warnings[0].find("test.clf: 2 odometry increments"), std::string::npos) << log.warnings[0];
  auto untouched = log_with_reports(-1.0);
  EXPECT_NEAR(odometry::odometry_at_scans(untouched, true, false)[1].pose.x(), 1.5, 1e-9);
}

TEST(OdometryAtScans, FailsWithoutAnyOdometry) {
  auto log = log_with_reports(1.0);
  log.odometry.clear();
  log.scan_odometry.clear();
  EXPECT_THROW(odometry::odometry_at_scans(log, true, true), io::InputError);
}

}  // namespace
