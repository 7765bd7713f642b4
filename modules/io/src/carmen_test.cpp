#include "slam/io/carmen.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "slam/io/error.hpp"
#include "test_support.hpp"

using namespace slam;

namespace {

constexpr double kPi = 3.14159265358979323846;

void write_gz(const std::string& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  gzclose(f);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A small log in the layout of the derived benchmark logs and of old CARMEN.
const char* const kLog =
    "# scan params in bag: angle_min=-1.570796 angle_max=1.570797 angle_increment=0.017551 range_min=0.10 "
    "range_max=80.00 n=180\n"
    "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
    "ODOM 0.5 0.25 0.1 0.3 -0.2 0 100.0 bag 100.0\n"
    "FLASER 4 1.0 2.5 81.91 0.0 0.5 0.25 0.1 0.5 0.25 0.1 100.1 bag 100.1\n"
    "NEFF 12.5\n"
    "\n"
    "   \r\n"
    "FOO 1 2 3\n"
    "RLASER 2 1 1 0 0 0 0 0 0 100.15 bag 100.15\n"
    "ODOM 0.6 0.25 0.1 0.3 -0.2 0 100.2 bag 100.2\n"
    "FLASER 4 1.0 2.5 3.0 4.0 0.6 0.25 0.1 0.6 0.25 0.1 100.05 bag 100.3\n"
    "ROBOTLASER1 0 -1.5 3.1 1.0 20.0 0.01 0 4 1.0 25.0 3.0 4.0 1 7.0 "
    "0.7 0.3 0.2 0.7 0.3 0.2 0.1 0.0 0.5 0.5 0.2 100.4 host 100.4\n";

io::CarmenOptions options(const std::string& path) {
  io::CarmenOptions o;
  o.path = path;
  o.laser_x = 0.04;
  return o;
}

bool has_warning(const io::SensorLog& log, const std::string& needle) {
  for (const auto& w : log.warnings)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

// Expects exactly one InputError whose message holds every `needles` entry.
void expect_error(const std::string& path, const std::vector<std::string>& needles) {
  try {
    io::load_carmen(options(path));
    ADD_FAILURE() << "no InputError for " << path;
  } catch (const io::InputError& e) {
    for (const auto& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Carmen, ParsesAllMessageTypesInFileOrder) {
  const auto dir = test::temp_dir("carmen");
  test::write_file(dir + "/a.clf", kLog);
  const io::SensorLog log = io::load_carmen(options(dir + "/a.clf"));
  ASSERT_EQ(log.scans.size(), 3u);
  ASSERT_EQ(log.scan_odometry.size(), 3u);
  ASSERT_EQ(log.odometry.size(), 2u);
  EXPECT_EQ(log.source, dir + "/a.clf");

  const auto& s0 = *log.scans[0];
  EXPECT_EQ(s0.sensorLabel, "FLASER");
  EXPECT_NEAR(s0.aperture, kPi, 1e-6);
  EXPECT_TRUE(s0.rightToLeft);
  ASSERT_EQ(s0.getScanSize(), 4u);
  EXPECT_FLOAT_EQ(s0.getScanRange(1), 2.5f);
  EXPECT_TRUE(s0.getScanRangeValidity(0));
  EXPECT_FALSE(s0.getScanRangeValidity(2)) << "81.91 is 'no return' (>= range_max 80 from the header)";
  EXPECT_FALSE(s0.getScanRangeValidity(3)) << "0 is not a measurement";
  EXPECT_NEAR(s0.maxRange, 80.0, 1e-4);
  // Configured offset, not the pose in the line.
  EXPECT_NEAR(s0.sensorPose.x(), 0.04, 1e-12);
  EXPECT_NEAR(s0.sensorPose.y(), 0.0, 1e-12);
  EXPECT_NEAR(s0.sensorPose.yaw(), 0.0, 1e-12);
  EXPECT_NEAR(io::to_seconds(s0.timestamp), 100.1, 1e-6);
  EXPECT_NEAR(log.scan_odometry[0].x(), 0.5, 1e-12);
  EXPECT_NEAR(log.scan_odometry[0].phi(), 0.1, 1e-12);

  // ROBOTLASER1: own angles, own max range, robot pose = second triple.
  const auto& s2 = *log.scans[2];
  EXPECT_EQ(s2.sensorLabel, "ROBOTLASER1");
  EXPECT_NEAR(s2.aperture, 3.0, 1e-6);  // (n-1) * resolution
  EXPECT_NEAR(s2.sensorPose.yaw(), -1.5 + 1.5, 1e-6);
  EXPECT_NEAR(s2.sensorPose.x(), 0.04, 1e-12);
  EXPECT_FALSE(s2.getScanRangeValidity(1)) << "25 >= the line's max range 20";
  EXPECT_TRUE(s2.getScanRangeValidity(2));
  EXPECT_NEAR(log.scan_odometry[2].x(), 0.7, 1e-12);
  EXPECT_NEAR(log.scan_odometry[2].phi(), 0.2, 1e-12);

  const auto& o0 = *log.odometry[0];
  EXPECT_NEAR(o0.odometry.x(), 0.5, 1e-12);
  EXPECT_NEAR(o0.odometry.y(), 0.25, 1e-12);
  EXPECT_TRUE(o0.hasVelocities);
  EXPECT_NEAR(o0.velocityLocal.vx, 0.3, 1e-12);
  EXPECT_NEAR(o0.velocityLocal.omega, -0.2, 1e-12);
  EXPECT_NEAR(io::to_seconds(o0.timestamp), 100.0, 1e-6);

  // File order is kept; the backward step and the unknown type are reported.
  EXPECT_NEAR(io::to_seconds(log.scans[1]->timestamp), 100.05, 1e-6);
  EXPECT_TRUE(has_warning(log, "a.clf: scan time stamps run backwards 1 times (max 0.05 s); kept file order"));
  EXPECT_TRUE(has_warning(log, "FOO x1"));
  EXPECT_TRUE(has_warning(log, "1 rear-laser lines"));
  EXPECT_TRUE(has_warning(log, "differs from the configured laser x offset")) << "PARAM says 0.0, configured 0.04";
}

TEST(Carmen, OptionsOverrideTheLog) {
  const auto dir = test::temp_dir("carmen");
  io::CarmenOptions o = options(dir + "/a.clf");
  test::write_file(o.path, kLog);
  o.fov_deg = 90;
  o.max_range = 2.0;
  o.laser_yaw = 0.5;
  o.rear_laser = true;
  const auto log = io::load_carmen(o);
  ASSERT_EQ(log.scans.size(), 4u);
  EXPECT_NEAR(log.scans[0]->aperture, kPi / 2, 1e-6);
  EXPECT_FALSE(log.scans[0]->getScanRangeValidity(1)) << "2.5 >= max_range 2";
  EXPECT_NEAR(log.scans[0]->sensorPose.yaw(), 0.5, 1e-9);
  EXPECT_EQ(log.scans[1]->sensorLabel, "RLASER");
  EXPECT_NEAR(std::abs(log.scans[1]->sensorPose.yaw()), kPi, 1e-6);
}

TEST(Carmen, ParamSetsTheMaximumRange) {
  const std::string text =
      "PARAM robot_front_laser_max 50 nohost 0\n"
      "FLASER 2 49.9 50.0 0 0 0 0 0 0 1.0 h 1.0\n";
  const auto log = io::parse_carmen_text(text, {}, "mem.log");
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_TRUE(log.scans[0]->getScanRangeValidity(0));
  EXPECT_FALSE(log.scans[0]->getScanRangeValidity(1));
}

TEST(Carmen, ReadsGzipAndPlainAlike) {
  const auto dir = test::temp_dir("carmen");
  write_gz(dir + "/a.clf.gz", kLog);
  test::write_file(dir + "/a.clf", kLog);
  const auto gz = io::load_carmen(options(dir + "/a.clf.gz"));
  const auto plain = io::load_carmen(options(dir + "/a.clf"));
  ASSERT_EQ(gz.scans.size(), plain.scans.size());
  EXPECT_EQ(gz.scans[1]->getScanRange(3), plain.scans[1]->getScanRange(3));
  // A last line without newline still counts.
  std::string text = kLog;
  text.pop_back();
  test::write_file(dir + "/b.clf", text);
  EXPECT_EQ(io::load_carmen(options(dir + "/b.clf")).scans.size(), 3u);
}

TEST(Carmen, BadInputGivesOneClearError) {
  const auto dir = test::temp_dir("carmen");
  struct Case {
    std::string name, text;
    std::vector<std::string> needles;
  };
  const std::string good = "FLASER 2 1 1 0 0 0 0 0 0 5.0 h 5.0\n";
  const std::vector<Case> cases = {
      {"odom_fields", good + "ODOM 1 2 3 4 5 6 7 h\n", {"odom_fields.clf: line 2: ODOM: expected 10 fields", "got 9"}},
      {"beams_short", "FLASER 3 1 1 0 0 0 0 0 0 5.0 h 5.0\n", {"line 1: FLASER", "says 3 beams", "needs 14", "got 13"}},
      {"beams_long", good + "FLASER 1 1 1 0 0 0 0 0 0 5.0 h 5.0\n", {"line 2:", "says 1 beams", "got 13"}},
      {"beams_text", "FLASER x 1 1\n", {"line 1: FLASER: field 2 (beam count) 'x' is not a non-negative integer"}},
      {"beams_huge", "FLASER 99999999999999999999999 1\n", {"line 1: FLASER", "beam count"}},
      {"range_text", "FLASER 2 1 abc 0 0 0 0 0 0 5.0 h 5.0\n", {"line 1: FLASER: field 4 (range) 'abc' is not a number"}},
      {"range_nan", "FLASER 2 1 nan 0 0 0 0 0 0 5.0 h 5.0\n", {"line 1:", "(range) is not finite"}},
      {"range_huge", "FLASER 2 1 1e300 0 0 0 0 0 0 5.0 h 5.0\n", {"line 1:", "implausible"}},
      {"pose_inf", "FLASER 2 1 1 inf 0 0 0 0 0 5.0 h 5.0\n", {"line 1:", "(x) is not finite"}},
      {"stamp_nan", good + "FLASER 2 1 1 0 0 0 0 0 0 nan h 5.0\n", {"line 2:", "ipc_timestamp", "not finite"}},
      {"stamp_huge", "FLASER 2 1 1 0 0 0 0 0 0 1e300 h 5.0\n", {"line 1:", "out of range"}},
      {"odom_text", good + "ODOM 1 2 x 4 5 6 7 h 7\n", {"line 2: ODOM: field 4 (theta) 'x' is not a number"}},
      {"odom_stamp", good + "ODOM 1 2 3 4 5 6 -inf h 7\n", {"line 2: ODOM:", "ipc_timestamp", "not finite"}},
      {"param_short", "PARAM robot_front_laser_max\n" + good, {"line 1: PARAM"}},
      {"param_max", "PARAM robot_front_laser_max -3 h 0\n" + good, {"line 1: PARAM robot_front_laser_max", "positive"}},
      {"robotlaser", "ROBOTLASER1 0 -1.5 3.1 1.0 20 0.01 0 4 1 2 3\n", {"line 1: ROBOTLASER1"}},
      {"robotlaser_m", "ROBOTLASER1 0 -1.5 3.1 1.0 20 0.01 0 2 1 2 9 0 0 0 0 0 0 0 0 0 0 0 1 h 1\n",
       {"line 1: ROBOTLASER1: with 2 beams and 9 remissions", "got 26"}},
      {"robotlaser_fov", "ROBOTLASER1 0 -1.5 0 0 20 0.01 0 2 1 2 0 0 0 0 0 0 0 0 0 0 0 0 1 h 1\n",
       {"line 1: ROBOTLASER1: field of view"}},
      {"binary", good + "FL\x01\x02SER 3\n", {"line 2: binary data"}},
      {"no_scans", "# nothing\nODOM 1 2 3 4 5 6 7 h 7\n", {"no_scans.clf: no laser scans"}},
      {"empty", "", {"empty.clf: no laser scans"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = dir + "/" + c.name + ".clf";
    test::write_file(path, c.text);
    expect_error(path, c.needles);
    EXPECT_THROW(io::parse_carmen_text(c.text, {}, c.name), io::InputError);
  }
  expect_error(dir + "/missing.clf", {"missing.clf: file not found"});
  expect_error(dir, {"is a directory"});
  // A "line" without end (a binary file, /dev/zero) stops at 4 MiB, in both readers.
  const std::string endless(5 << 20, 'A');
  test::write_file(dir + "/endless.clf", endless);
  expect_error(dir + "/endless.clf", {"endless.clf: line 1: longer than 4 MiB without a line break"});
  expect_error("/dev/zero", {"/dev/zero: line 1: longer than 4 MiB"});
  EXPECT_THROW(io::parse_carmen_text(good + endless, {}, "endless"), io::InputError);
}

TEST(Carmen, TruncatedGzipIsAnError) {
  const auto dir = test::temp_dir("carmen");
  std::string big;
  for (int i = 0; i < 2000; ++i) big += "FLASER 2 1.5 2.5 0 0 0 0 0 0 " + std::to_string(i) + ".5 h 1\n";
  write_gz(dir + "/full.clf.gz", big);
  const std::string bytes = read_bytes(dir + "/full.clf.gz");
  test::write_file(dir + "/cut.clf.gz", bytes.substr(0, bytes.size() / 2));
  expect_error(dir + "/cut.clf.gz", {"cut.clf.gz: truncated or corrupt gzip data"});
  // Cut inside the 8-byte trailer: all lines decode, the check sum is missing.
  test::write_file(dir + "/tail.clf.gz", bytes.substr(0, bytes.size() - 4));
  expect_error(dir + "/tail.clf.gz", {"tail.clf.gz: truncated or corrupt gzip data"});
  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x5a);
  test::write_file(dir + "/flip.clf.gz", flipped);
  EXPECT_THROW(io::load_carmen(options(dir + "/flip.clf.gz")), io::InputError);
}

// ---- the real logs (skipped when the data folder is absent) ----

namespace {

struct RealLog {
  const char* file;
  std::size_t scans, beams, odom;
  double first_stamp;
};

std::string benchmark_log(const char* name) {
  const std::string dir = test::data_dir();
  if (dir.empty()) return "";
  const std::string p = dir + "/kuemmerle2009-slam-benchmark/derived/" + name;
  return std::filesystem::exists(p) ? p : "";
}

}  // namespace

TEST(CarmenRealData, BenchmarkLogsHaveTheDocumentedCounts) {
  const RealLog logs[] = {{"intel.from-bag.clf.gz", 13631, 180, 26915, 976052857.337530},
                          {"aces.from-bag.clf.gz", 7374, 180, 7375, 70.2899},
                          {"fr079.from-bag.clf.gz", 4934, 360, 8951, 1211.520329}};
  std::size_t tested = 0;
  for (const auto& r : logs) {
    const std::string path = benchmark_log(r.file);
    if (path.empty()) continue;
    SCOPED_TRACE(r.file);
    ++tested;
    io::CarmenOptions o;
    o.path = path;
    const auto log = io::load_carmen(o);
    ASSERT_EQ(log.scans.size(), r.scans);
    EXPECT_EQ(log.scan_odometry.size(), r.scans);
    EXPECT_EQ(log.odometry.size(), r.odom);
    for (const auto& s : log.scans) {
      ASSERT_EQ(s->getScanSize(), r.beams);
      ASSERT_NEAR(s->aperture, kPi, 1e-6);
    }
    EXPECT_NEAR(io::to_seconds(log.scans.front()->timestamp), r.first_stamp, 2e-6);
    for (const auto& w : log.warnings) std::cout << "  warning: " << w << "\n";
  }
  if (!tested) GTEST_SKIP() << "no derived benchmark logs under " << test::data_dir();
}

TEST(CarmenRealData, IntelStampsRunBackwardsAndFileOrderIsKept) {
  const std::string path = benchmark_log("intel.from-bag.clf.gz");
  if (path.empty()) GTEST_SKIP() << "intel.from-bag.clf.gz not found under " << test::data_dir();
  io::CarmenOptions o;
  o.path = path;
  const auto log = io::load_carmen(o);
  EXPECT_TRUE(has_warning(log, "intel.from-bag.clf.gz: scan time stamps run backwards 631 times"));
  std::size_t back = 0;
  for (std::size_t i = 1; i < log.scans.size(); ++i) back += log.scans[i]->timestamp < log.scans[i - 1]->timestamp;
  EXPECT_EQ(back, 631u);
  // 81.83 m is intel's "no return"; the header's range_max 80 makes it invalid.
  std::size_t invalid = 0;
  for (const auto& s : log.scans)
    for (std::size_t k = 0; k < s->getScanSize(); ++k) invalid += !s->getScanRangeValidity(k);
  EXPECT_EQ(invalid, 68313u);
  EXPECT_NEAR(log.scan_odometry.front().phi(), -0.002458, 1e-9);
}

TEST(CarmenRealData, FlaserPoseIsTheFirstTriple) {
  const std::string path = benchmark_log("fr079.from-bag.clf.gz");
  if (path.empty()) GTEST_SKIP() << "fr079.from-bag.clf.gz not found under " << test::data_dir();
  io::CarmenOptions o;
  o.path = path;
  o.laser_x = 0.04;  // the bag's static tf
  const auto log = io::load_carmen(o);
  EXPECT_NEAR(log.scan_odometry.front().x(), -3.034287, 1e-9);
  EXPECT_NEAR(log.scan_odometry.front().y(), 8.291214, 1e-9);
  EXPECT_NEAR(log.scans.front()->sensorPose.x(), 0.04, 1e-12);
  EXPECT_FALSE(has_warning(log, "header says the laser sits"));
  o.laser_x = 0;
  EXPECT_TRUE(has_warning(io::load_carmen(o), "header says the laser sits at x 0.04"));
}

TEST(CarmenRealData, RadishCorrectedLogsLoad) {
  const std::string dir = test::data_dir() + "/radish-corrected-carmen";
  if (test::data_dir().empty() || !std::filesystem::is_directory(dir))
    GTEST_SKIP() << "radish-corrected-carmen not found under " << test::data_dir();
  io::CarmenOptions o;
  o.path = dir + "/intel-corrected.log.gz";
  const auto intel = io::load_carmen(o);
  EXPECT_EQ(intel.scans.size(), 910u);
  EXPECT_EQ(intel.odometry.size(), 14541u);
  EXPECT_EQ(intel.scans.front()->getScanSize(), 180u);
  o.path = dir + "/csail-corrected.log.gz";
  const auto csail = io::load_carmen(o);
  EXPECT_EQ(csail.scans.size(), 406u);
  EXPECT_EQ(csail.scans.front()->getScanSize(), 361u);
  EXPECT_NEAR(csail.scans.front()->maxRange, 50.0, 1e-4) << "PARAM robot_front_laser_max 50";
  for (const auto& w : csail.warnings) EXPECT_EQ(w.find("unknown"), std::string::npos) << w;
  // Every corrected log loads, with its FLASER count (= NEFF count).
  std::size_t logs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string p = entry.path().string();
    if (p.size() < 7 || p.compare(p.size() - 7, 7, ".log.gz") != 0) continue;
    SCOPED_TRACE(p);
    o.path = p;
    const auto log = io::load_carmen(o);
    EXPECT_GT(log.scans.size(), 200u);
    EXPECT_GT(log.odometry.size(), 200u);
    ++logs;
  }
  EXPECT_EQ(logs, 13u);
}
