#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"
#include "test_support.hpp"

using namespace slam;

namespace {

mrpt::obs::CObservation2DRangeScan::Ptr make_scan(double t, std::vector<float> ranges, double aperture, double max_range,
                                                  double laser_x, double yaw) {
  auto s = mrpt::obs::CObservation2DRangeScan::Create();
  s->timestamp = io::from_seconds(t);
  s->aperture = static_cast<float>(aperture);
  s->maxRange = static_cast<float>(max_range);
  s->rightToLeft = true;
  s->sensorPose = mrpt::poses::CPose3D(laser_x, 0, 0, yaw, 0, 0);
  s->resizeScan(ranges.size());
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    s->setScanRange(k, ranges[k]);
    s->setScanRangeValidity(k, ranges[k] > 0 && ranges[k] < max_range);
  }
  return s;
}

mrpt::obs::CObservationOdometry::Ptr make_odom(double t, double x, double y, double phi, double v, double w) {
  auto m = mrpt::obs::CObservationOdometry::Create();
  m->timestamp = io::from_seconds(t);
  m->odometry = mrpt::poses::CPose2D(x, y, phi);
  m->hasVelocities = true;
  m->velocityLocal = mrpt::math::TTwist2D(v, 0, w);
  return m;
}

io::SensorLog sample_log(double aperture, double yaw) {
  io::SensorLog log;
  // UNIX-sized stamps: microseconds must survive (they do not in %g).
  log.odometry.push_back(make_odom(1298445274.000001, 1, 2, 0.5, 0.3, -0.1));
  log.scans.push_back(make_scan(1298445274.100002, {1.0f, 2.5f, 50.0f, 0.0f}, aperture, 50, 0.22, yaw));
  log.scan_odometry.emplace_back(1.01, 2.0, 0.51);
  log.odometry.push_back(make_odom(1298445274.2, 1.1, 2, 0.52, 0.3, 0.0));
  // Stamp order between the streams; file order within each (this scan is older).
  log.scans.push_back(make_scan(1298445274.05, {1.5f, 2.0f, 3.25f, 4.0f}, aperture, 50, 0.22, yaw));
  log.scan_odometry.emplace_back(1.2, 2.1, -3.0);
  return log;
}

void expect_same(const io::SensorLog& a, const io::SensorLog& b) {
  ASSERT_EQ(a.scans.size(), b.scans.size());
  ASSERT_EQ(a.odometry.size(), b.odometry.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    const auto &s = *a.scans[i], &r = *b.scans[i];
    EXPECT_NEAR(io::to_seconds(s.timestamp), io::to_seconds(r.timestamp), 2e-6);
    ASSERT_EQ(s.getScanSize(), r.getScanSize());
    for (std::size_t k = 0; k < s.getScanSize(); ++k) {
      EXPECT_NEAR(s.getScanRange(k), r.getScanRange(k), 5e-4);
      EXPECT_EQ(s.getScanRangeValidity(k), r.getScanRangeValidity(k)) << "scan " << i << " beam " << k;
    }
    EXPECT_NEAR(s.aperture, r.aperture, 1e-6);
    EXPECT_NEAR(s.maxRange, r.maxRange, 1e-4);
    EXPECT_NEAR(s.sensorPose.yaw(), r.sensorPose.yaw(), 1e-6);
    EXPECT_NEAR(a.scan_odometry[i].x(), b.scan_odometry[i].x(), 1e-6);
    EXPECT_NEAR(a.scan_odometry[i].y(), b.scan_odometry[i].y(), 1e-6);
    EXPECT_NEAR(a.scan_odometry[i].phi(), b.scan_odometry[i].phi(), 1e-6);
  }
  for (std::size_t i = 0; i < a.odometry.size(); ++i) {
    const auto &m = *a.odometry[i], &r = *b.odometry[i];
    EXPECT_NEAR(io::to_seconds(m.timestamp), io::to_seconds(r.timestamp), 2e-6);
    EXPECT_NEAR(m.odometry.x(), r.odometry.x(), 1e-6);
    EXPECT_NEAR(m.odometry.phi(), r.odometry.phi(), 1e-6);
    EXPECT_NEAR(m.velocityLocal.vx, r.velocityLocal.vx, 1e-6);
    EXPECT_NEAR(m.velocityLocal.omega, r.velocityLocal.omega, 1e-6);
  }
}

}  // namespace

TEST(CarmenWriter, FlaserRoundTripsThroughTheReader) {
  const auto dir = test::temp_dir("carmen_writer");
  const auto log = sample_log(M_PI, 0.0);
  for (const std::string name : {"a.clf", "a.clf.gz"}) {
    io::CarmenWriteOptions wo;
    wo.header = {"made by a test"};
    io::write_carmen(dir + "/" + name, log, wo);
    io::CarmenOptions ro;
    ro.path = dir + "/" + name;
    ro.laser_x = 0.22;
    const auto back = io::load_carmen(ro);
    expect_same(log, back);
    EXPECT_EQ(back.scans[0]->sensorLabel, "FLASER");
    EXPECT_FALSE(back.scans[0]->getScanRangeValidity(2)) << "50 is the maximum range: no return";
    EXPECT_TRUE(back.warnings.size() == 1 && back.warnings[0].find("backwards 1 times") != std::string::npos)
        << "only the scan written out of order is reported";
  }
  // gzip really compresses, plain stays text.
  std::ifstream plain(dir + "/a.clf");
  std::string first;
  std::getline(plain, first);
  EXPECT_EQ(first, "# made by a test");
}

TEST(CarmenWriter, RobotLaserKeepsAnAsymmetricFieldOfView) {
  const auto dir = test::temp_dir("carmen_writer");
  // The held-out hospital log's layout: 180 beams, first at -1.56643 rad, 1 deg apart.
  const double aperture = 179 * M_PI / 180, first = -1.56643;
  auto log = sample_log(aperture, first + aperture / 2);
  for (auto& s : log.scans) {
    std::vector<float> r(180, 7.0f);
    r[3] = 0.0f;
    s->resizeScan(180);
    for (std::size_t k = 0; k < 180; ++k) s->setScanRange(k, r[k]), s->setScanRangeValidity(k, r[k] > 0);
  }
  io::CarmenWriteOptions wo;
  wo.robot_laser = true;
  io::write_carmen(dir + "/b.log", log, wo);
  io::CarmenOptions ro;
  ro.path = dir + "/b.log";
  ro.laser_x = 0.22;
  const auto back = io::load_carmen(ro);
  expect_same(log, back);
  EXPECT_EQ(back.scans[0]->sensorLabel, "ROBOTLASER1");
  EXPECT_NEAR(back.scans[0]->getScanAngle(0) + back.scans[0]->sensorPose.yaw(), first, 1e-6);
}

TEST(CarmenWriter, InvalidBeamsStayInvalid) {
  const auto dir = test::temp_dir("carmen_writer");
  auto log = sample_log(M_PI, 0.0);
  log.scans[0]->setScanRangeValidity(0, false);  // e.g. flagged by a filter, range 1.0 kept
  io::write_carmen(dir + "/c.clf", log);
  io::CarmenOptions ro;
  ro.path = dir + "/c.clf";
  const auto back = io::load_carmen(ro);
  EXPECT_FALSE(back.scans[0]->getScanRangeValidity(0));
  EXPECT_TRUE(back.scans[0]->getScanRangeValidity(1));
}

TEST(CarmenWriter, RejectsWhatItCannotWrite) {
  const auto dir = test::temp_dir("carmen_writer");
  auto log = sample_log(M_PI, 0.0);
  log.scan_odometry.pop_back();
  EXPECT_THROW(io::write_carmen(dir + "/d.clf", log), std::invalid_argument);
  auto mixed = sample_log(M_PI, 0.0);
  mixed.scans[1]->maxRange = 30;
  EXPECT_THROW(io::write_carmen(dir + "/d.clf", mixed), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir + "/d.clf"));
  try {
    io::write_carmen(dir + "/no/such/folder/e.clf", sample_log(M_PI, 0.0));
    ADD_FAILURE() << "no error for a folder that does not exist";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("e.clf"), std::string::npos) << e.what();
  }
}
