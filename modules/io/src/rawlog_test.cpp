#include "slam/io/rawlog.hpp"

#include <gtest/gtest.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservationGPS.h>
#include <mrpt/serialization/CArchive.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"
#include "test_support.hpp"

using namespace slam;
using mrpt::poses::CPose2D;

namespace {

mrpt::obs::CObservation2DRangeScan::Ptr make_scan(double t, float base) {
  auto s = mrpt::obs::CObservation2DRangeScan::Create();
  s->sensorLabel = "FLASER";
  s->timestamp = io::from_seconds(t);
  s->aperture = static_cast<float>(M_PI);
  s->maxRange = 80.f;
  s->sensorPose = mrpt::poses::CPose3D(0.04, 0, 0, 0, 0, 0);
  s->resizeScan(5);
  for (std::size_t k = 0; k < 5; ++k) {
    s->setScanRange(k, base + static_cast<float>(k));
    s->setScanRangeValidity(k, k != 3);
  }
  return s;
}

io::SensorLog sample_log() {
  io::SensorLog log;
  const double t0 = 1298445274.541885;
  for (int i = 0; i < 6; ++i) {
    log.scans.push_back(make_scan(t0 + 0.1 * i - (i == 4 ? 0.25 : 0.0), 1.0f + static_cast<float>(i)));
    log.scan_odometry.emplace_back(0.3 * i, -0.1 * i * i, mrpt::math::wrapToPi(0.9 * i));
  }
  return log;
}

void expect_same_scans(const io::SensorLog& a, const io::SensorLog& b) {
  ASSERT_EQ(a.scans.size(), b.scans.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    const auto& x = *a.scans[i];
    const auto& y = *b.scans[i];
    EXPECT_EQ(x.timestamp, y.timestamp) << i;
    EXPECT_EQ(x.sensorLabel, y.sensorLabel);
    EXPECT_FLOAT_EQ(x.aperture, y.aperture);
    EXPECT_NEAR(x.sensorPose.x(), y.sensorPose.x(), 1e-12);
    ASSERT_EQ(x.getScanSize(), y.getScanSize());
    for (std::size_t k = 0; k < x.getScanSize(); ++k) {
      EXPECT_EQ(x.getScanRange(k), y.getScanRange(k));
      EXPECT_EQ(x.getScanRangeValidity(k), y.getScanRangeValidity(k));
    }
  }
}

void expect_error(const std::string& path, const std::string& needle) {
  try {
    io::load_rawlog(path);
    ADD_FAILURE() << "no InputError for " << path;
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    std::cout << "  error: " << e.what() << "\n";
  }
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST(Rawlog, WriteThenReadGivesTheSameScansStampsAndPoses) {
  const auto dir = test::temp_dir("rawlog");
  const auto log = sample_log();
  for (const bool odometry_observations : {true, false}) {
    SCOPED_TRACE(odometry_observations);
    io::RawlogWriteOptions w;
    w.odometry_observations = odometry_observations;
    io::write_rawlog(log, dir + "/a.rawlog", log.scan_odometry, w);
    const auto back = io::load_rawlog(dir + "/a.rawlog");
    expect_same_scans(log, back);
    ASSERT_EQ(back.scan_odometry.size(), log.scans.size());
    // Poses are relative to the first scan's odometry when they come from
    // integrated actions alone; exact when the frames carry odometry.
    const CPose2D origin = odometry_observations ? CPose2D() : log.scan_odometry[0];
    for (std::size_t i = 0; i < log.scans.size(); ++i) {
      const CPose2D want = odometry_observations ? log.scan_odometry[i] : log.scan_odometry[i] - origin;
      EXPECT_NEAR(back.scan_odometry[i].x(), want.x(), 1e-9) << i;
      EXPECT_NEAR(back.scan_odometry[i].y(), want.y(), 1e-9) << i;
      EXPECT_NEAR(mrpt::math::wrapToPi(back.scan_odometry[i].phi() - want.phi()), 0.0, 1e-9) << i;
    }
    EXPECT_EQ(back.odometry.size(), odometry_observations ? log.scans.size() : 0u);
    bool warned = false;
    for (const auto& wn : back.warnings) warned |= wn.find("run backwards 1 times") != std::string::npos;
    EXPECT_TRUE(warned);
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/.a.tmp" + std::to_string(::getpid()) + ".rawlog"));
  EXPECT_THROW(io::write_rawlog(log, dir + "/b.rawlog", {CPose2D()}), std::invalid_argument);
}

TEST(Rawlog, ReadsObservationOnlyForm) {
  const auto dir = test::temp_dir("rawlog");
  {
    mrpt::io::CFileGZOutputStream out(dir + "/obs.rawlog");
    auto ar = mrpt::serialization::archiveFrom(out);
    auto odo = mrpt::obs::CObservationOdometry::Create();
    odo->odometry = CPose2D(1, 2, 0.5);
    odo->timestamp = io::from_seconds(10.0);
    ar << *odo;
    ar << *make_scan(10.05, 2.0f);
    auto imu = mrpt::obs::CObservationIMU::Create();
    imu->timestamp = io::from_seconds(10.07);
    ar << *imu;
    ar << *mrpt::obs::CObservationGPS::Create();
    ar << *make_scan(10.1, 3.0f);
  }
  const auto log = io::load_rawlog(dir + "/obs.rawlog");
  ASSERT_EQ(log.scans.size(), 2u);
  EXPECT_TRUE(log.scan_odometry.empty());
  ASSERT_EQ(log.odometry.size(), 1u);
  EXPECT_NEAR(log.odometry[0]->odometry.y(), 2.0, 1e-12);
  EXPECT_EQ(log.imu.size(), 1u);
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_NE(log.warnings[0].find("CObservationGPS x1"), std::string::npos) << log.warnings[0];
  EXPECT_NEAR(io::to_seconds(log.scans[1]->timestamp), 10.1, 1e-6);
}

TEST(Rawlog, ConvertsACarmenLog) {
  const auto dir = test::temp_dir("rawlog");
  test::write_file(dir + "/a.clf",
                   "FLASER 3 1 2 3 0.5 0.25 0.1 0.5 0.25 0.1 100.1 h 100.1\n"
                   "FLASER 3 1 2 90 0.7 0.25 0.2 0.7 0.25 0.2 100.2 h 100.2\n");
  io::CarmenOptions o;
  o.path = dir + "/a.clf";
  const auto log = io::load_carmen(o);
  io::write_rawlog(log, dir + "/a.rawlog", log.scan_odometry);
  const auto back = io::load_rawlog(dir + "/a.rawlog");
  expect_same_scans(log, back);
  EXPECT_NEAR(back.scan_odometry[1].x(), 0.7, 1e-12);
}

TEST(Rawlog, BadInputGivesOneClearError) {
  const auto dir = test::temp_dir("rawlog");
  const auto log = sample_log();
  io::RawlogWriteOptions plain;
  plain.gzip_level = 0;
  io::write_rawlog(log, dir + "/good.rawlog", log.scan_odometry, plain);
  const std::string bytes = read_bytes(dir + "/good.rawlog");
  ASSERT_GT(bytes.size(), 200u);

  test::write_file(dir + "/cut.rawlog", bytes.substr(0, bytes.size() - 37));
  expect_error(dir + "/cut.rawlog", "cut.rawlog: ");
  test::write_file(dir + "/cut_early.rawlog", bytes.substr(0, 10));
  expect_error(dir + "/cut_early.rawlog", "cut_early.rawlog: ");
  std::string garbage = bytes;
  for (std::size_t i = 0; i < 64; ++i) garbage[i] = static_cast<char>(0xA5 ^ i);
  test::write_file(dir + "/garbage.rawlog", garbage);
  expect_error(dir + "/garbage.rawlog", "garbage.rawlog: corrupt or truncated rawlog at object #0");
  test::write_file(dir + "/text.rawlog", "FLASER 3 1 2 3\n");
  expect_error(dir + "/text.rawlog", "text.rawlog: corrupt or truncated rawlog");
  test::write_file(dir + "/empty.rawlog", "");
  expect_error(dir + "/empty.rawlog", "empty.rawlog: no 2-D laser scans");
  expect_error(dir + "/missing.rawlog", "missing.rawlog: file not found");

  // Truncated gzip container.
  io::write_rawlog(log, dir + "/good.rawlog.gz", log.scan_odometry);
  const std::string gz = read_bytes(dir + "/good.rawlog.gz");
  test::write_file(dir + "/cut.rawlog.gz", gz.substr(0, gz.size() / 2));
  expect_error(dir + "/cut.rawlog.gz", "cut.rawlog.gz: ");
}

// MRPT sizes containers from counts in the file; one corrupt count must give
// an error naming the object, not gigabytes of memory or a crash.
TEST(Rawlog, CorruptCountsAreErrorsNotBombs) {
  const auto dir = test::temp_dir("rawlog");
  const auto log = sample_log();
  io::RawlogWriteOptions plain;
  plain.gzip_level = 0;
  io::write_rawlog(log, dir + "/good.rawlog", log.scan_odometry, plain);
  const std::string bytes = read_bytes(dir + "/good.rawlog");
  const std::uint32_t huge = 0x7fffffff;
  // The action count of the first CActionCollection (right after its version byte).
  const std::string actions = std::string(1, char(0x80 | 28)) + "mrpt::obs::CActionCollection";
  ASSERT_EQ(bytes.find(actions), 0u);
  std::string bad = bytes;
  std::memcpy(&bad[actions.size() + 1], &huge, 4);
  test::write_file(dir + "/actions.rawlog", bad);
  expect_error(dir + "/actions.rawlog", "actions.rawlog: corrupt rawlog at object #0: it declares more data than");
  // The beam count of the first scan.
  const std::string scan = std::string(1, char(0x80 | 34)) + "mrpt::obs::CObservation2DRangeScan";
  const std::size_t at = bytes.find(scan);
  ASSERT_NE(at, std::string::npos);
  const std::uint32_t beams = static_cast<std::uint32_t>(log.scans[0]->getScanSize());
  const std::size_t n_at = bytes.find(std::string(reinterpret_cast<const char*>(&beams), 4), at + scan.size());
  ASSERT_LT(n_at, at + scan.size() + 200);
  bad = bytes;
  std::memcpy(&bad[n_at], &huge, 4);
  test::write_file(dir + "/beams.rawlog", bad);
  expect_error(dir + "/beams.rawlog", "beams.rawlog: corrupt rawlog at object #1");
}
