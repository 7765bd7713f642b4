#include "slam/io/log_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "slam/io/error.hpp"

using namespace slam;

namespace {

mrpt::obs::CObservation2DRangeScan::Ptr scan(double t, float range) {
  auto s = mrpt::obs::CObservation2DRangeScan::Create();
  s->timestamp = io::from_seconds(t);
  s->resizeScan(10);
  for (std::size_t k = 0; k < 10; ++k) {
    s->setScanRange(k, range);
    s->setScanRangeValidity(k, std::isfinite(range) && range > 0);
  }
  return s;
}

// Encoders and scans over 10 s at 40 Hz, and an IMU over the same span.
io::SensorLog good_log() {
  io::SensorLog log;
  log.source = "/data/set";
  log.files.encoders = "/data/set/Encoders20.npz";
  log.files.scans = "/data/set/Hokuyo20.npz";
  log.files.imu = "/data/set/Imu20.npz";
  for (int i = 0; i < 400; ++i) {
    io::EncoderSample e;
    e.t = 100 + 0.025 * i;
    log.encoders.push_back(e);
    log.scans.push_back(scan(100 + 0.025 * i, 2.0f));
    auto m = mrpt::obs::CObservationIMU::Create();
    m->timestamp = io::from_seconds(100 + 0.025 * i);
    log.imu.push_back(m);
  }
  return log;
}

std::string error_of(io::SensorLog log) {
  try {
    io::check_log(log);
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

bool warned(const io::SensorLog& log, const std::string& part) {
  for (const auto& w : log.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(LogChecks, AGoodLogPassesSilently) {
  auto log = good_log();
  io::check_log(log);
  EXPECT_TRUE(log.warnings.empty()) << log.warnings.front();
}

TEST(LogChecks, StampsThatDoNotAdvanceAreAnError) {
  auto log = good_log();
  for (auto& s : log.scans) s->timestamp = io::from_seconds(105);
  EXPECT_NE(error_of(log).find("/data/set/Hokuyo20.npz: all 400 scan stamps are equal (105.000 s)"), std::string::npos)
      << error_of(log);
  log = good_log();
  for (auto& e : log.encoders) e.t = 105;
  EXPECT_NE(error_of(log).find("Encoders20.npz: all 400 encoder stamps are equal"), std::string::npos);
  // Scans that carry their own pose can still be placed in file order.
  log = good_log();
  for (auto& s : log.scans) s->timestamp = io::from_seconds(105);
  log.scan_odometry.resize(log.scans.size());
  io::check_log(log);
  EXPECT_TRUE(warned(log, "Hokuyo20.npz: all 400 scan stamps are equal"));
  // Repeats are counted once they pass 1 %.
  log = good_log();
  for (int i = 1; i < 400; i += 10) log.scans[i]->timestamp = log.scans[i - 1]->timestamp;
  io::check_log(log);
  EXPECT_TRUE(warned(log, "40 of 400 scan stamps repeat the previous one"));
}

TEST(LogChecks, SensorsMustOverlapInTime) {
  auto log = good_log();
  for (auto& s : log.scans) s->timestamp = io::from_seconds(io::to_seconds(s->timestamp) + 1000);
  EXPECT_NE(error_of(log).find("none of the 400 scan stamps (1100.000 .. 1109.975 s) lies within the encoder stamps"),
            std::string::npos)
      << error_of(log);
  log = good_log();
  for (int i = 300; i < 400; ++i) log.scans[i]->timestamp = io::from_seconds(200 + i);
  io::check_log(log);
  EXPECT_TRUE(warned(log, "100 of 400 scans lie outside the encoder stamps"));
  log = good_log();
  for (auto& m : log.imu) m->timestamp = io::from_seconds(io::to_seconds(m->timestamp) + 1000);
  io::check_log(log);
  EXPECT_TRUE(warned(log, "Imu20.npz: the IMU stamps (1100.000 .. 1109.975 s) cover 0 % of the encoders'"));
}

TEST(LogChecks, ScansNeedValidBeams) {
  auto log = good_log();
  for (auto& s : log.scans) s = scan(io::to_seconds(s->timestamp), std::numeric_limits<float>::quiet_NaN());
  EXPECT_NE(error_of(log).find("Hokuyo20.npz: no valid beam in any of the 400 scans"), std::string::npos);
  log = good_log();
  for (int i = 0; i < 100; ++i) log.scans[i] = scan(io::to_seconds(log.scans[i]->timestamp), 0.0f);
  io::check_log(log);
  EXPECT_TRUE(warned(log, "100 of 400 scans have fewer than 5 % valid beams"));
}
