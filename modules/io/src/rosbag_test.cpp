#include "slam/io/rosbag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "slam/io/bag_file.hpp"
#include "slam/io/error.hpp"
#include "test_support.hpp"

using namespace slam;
namespace fs = std::filesystem;
namespace ros = io::ros;

namespace {

// What a bag of the test robot holds; each test changes what it needs.
struct Recording {
  std::string scan_topic = "/scan", scan_frame = "laser";
  bool odom = true, tf = true, tf_static = true, imu = true, upside_down = false;
  std::string extra_scan_topic;  // a second LaserScan topic
  std::string odom_on;           // write Odometry on this topic instead of /odom
  int scans = 20;
};

ros::Header header(double t, const std::string& frame) {
  ros::Header h;
  h.stamp = ros::Time::from_nanoseconds(std::llround(t * 1e9));
  h.frame_id = frame;
  return h;
}

ros::LaserScan scan(double t, const std::string& frame) {
  ros::LaserScan s;
  s.header = header(t, frame);
  s.angle_min = -1.5f;
  s.angle_increment = 0.05f;
  s.angle_max = s.angle_min + 60 * s.angle_increment;
  s.range_min = 0.1f;
  s.range_max = 30.f;
  s.ranges.assign(61, 2.5f);
  s.ranges[3] = INFINITY;  // no return
  s.ranges[4] = 0.05f;     // below range_min
  s.ranges[5] = 30.f;      // at range_max: no measurement
  return s;
}

// 2 s of driving forward at 0.5 m/s while turning at 0.1 rad/s, 10 Hz scans, 20 Hz odometry, 100 Hz IMU.
void record(const std::string& path, io::BagFormat format, const Recording& r = {}) {
  auto w = io::BagWriter::create(path, format);
  const double t0 = 1600000000.0;
  if (r.tf_static) {
    ros::TFMessage st;
    ros::TransformStamped laser;
    laser.header = header(t0, "base_link");
    laser.child_frame_id = "laser";
    laser.translation = {0.2, -0.05, 0.3};
    laser.rotation = ros::quaternion_from_yaw(0.1);
    if (r.upside_down) laser.rotation = {std::cos(0.05), std::sin(0.05), 0, 0};  // roll pi, then yaw 0.1
    ros::TransformStamped imu = laser;
    imu.child_frame_id = "imu_link";
    imu.translation = {};
    imu.rotation = ros::quaternion_from_yaw(M_PI / 2);  // IMU turned a quarter turn: z stays z
    st.transforms = {laser, imu};
    w->write("/tf_static", std::llround(t0 * 1e9), st);
  }
  for (int i = 0; i <= 200; ++i) {
    const double t = t0 + 0.01 * i;
    const auto ns = std::llround(t * 1e9);
    if (r.imu) {
      ros::Imu m;
      m.header = header(t, "imu_link");
      m.angular_velocity.z = 0.1;
      w->write("/imu", ns, m);
    }
    if (i % 5 == 0 && (r.odom || r.tf)) {
      const double s = 0.01 * i;
      ros::Odometry od;
      od.header = header(t, "odom");
      od.child_frame_id = "base_link";
      od.pose.position = {0.5 * s, 0, 0};
      od.pose.orientation = ros::quaternion_from_yaw(0.1 * s);
      od.twist.linear.x = 0.5;
      od.twist.angular.z = 0.1;
      if (r.odom) w->write(r.odom_on.empty() ? "/odom" : r.odom_on, ns, od);
      if (r.tf) {
        ros::TFMessage tf;
        ros::TransformStamped tr;
        tr.header = od.header;
        tr.child_frame_id = "base_link";
        tr.translation = od.pose.position;
        tr.rotation = od.pose.orientation;
        tf.transforms.push_back(tr);
        w->write("/tf", ns, tf);
      }
    }
    if (i % 10 == 5 && i / 10 < r.scans) {
      w->write(r.scan_topic, ns, scan(t, r.scan_frame));
      if (!r.extra_scan_topic.empty()) w->write(r.extra_scan_topic, ns, scan(t, r.scan_frame));
    }
  }
  w->close();
}

io::SensorLog load(const std::string& path, io::RosbagOptions o = {}) {
  o.path = path;
  return io::load_rosbag(o);
}

// The InputError's message (fails the test if there is none).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class BothFormats : public ::testing::TestWithParam<io::BagFormat> {
 protected:
  std::string bag_path(const std::string& dir) const {
    return dir + (GetParam() == io::BagFormat::ros1 ? "/run.bag" : "/run");
  }
};

}  // namespace

TEST_P(BothFormats, ReadsScansOdometryImuAndTheMountFromTfStatic) {
  const std::string path = bag_path(test::temp_dir("rosbag_read"));
  record(path, GetParam());
  const auto log = load(path);
  ASSERT_EQ(log.scans.size(), 20u);
  EXPECT_EQ(log.odometry.size(), 41u);
  EXPECT_EQ(log.imu.size(), 201u);
  EXPECT_TRUE(log.scan_odometry.empty());
  const auto& s = *log.scans[0];
  EXPECT_NEAR(s.sensorPose.x(), 0.2, 1e-9);
  EXPECT_NEAR(s.sensorPose.y(), -0.05, 1e-9);
  EXPECT_NEAR(s.sensorPose.z(), 0.3, 1e-9);
  // Beams from -1.5 to +1.5 rad around the mount yaw 0.1: centre 0, aperture 3.
  EXPECT_NEAR(s.sensorPose.yaw(), 0.1, 1e-6);
  EXPECT_NEAR(s.aperture, 3.0, 1e-5);
  EXPECT_TRUE(s.rightToLeft);
  EXPECT_NEAR(s.maxRange, 30.0, 1e-6);
  EXPECT_NEAR(io::to_seconds(s.timestamp), 1600000000.05, 1e-6);
  EXPECT_TRUE(s.getScanRangeValidity(0));
  EXPECT_FALSE(s.getScanRangeValidity(3));  // inf
  EXPECT_FALSE(s.getScanRangeValidity(4));  // below range_min
  EXPECT_FALSE(s.getScanRangeValidity(5));  // at range_max
  const auto& last = *log.odometry.back();
  EXPECT_NEAR(last.odometry.x(), 1.0, 1e-9);
  EXPECT_NEAR(last.odometry.phi(), 0.2, 1e-9);
  EXPECT_TRUE(last.hasVelocities);
  EXPECT_NEAR(last.velocityLocal.vx, 0.5, 1e-12);
  // The IMU turned about z: its z rate is the body's.
  EXPECT_NEAR(log.imu[0]->get(mrpt::obs::IMU_WZ), 0.1, 1e-12);
  EXPECT_TRUE(log.warnings.empty()) << log.warnings.front();
  // This recording's headers carry no seq, so the publisher's order cannot be had.
  io::RosbagOptions o;
  o.order = "seq";
  const auto by_seq = load(path, o);
  ASSERT_EQ(by_seq.warnings.size(), 1u);
  EXPECT_TRUE(has(by_seq.warnings[0], "carry no seq")) << by_seq.warnings[0];
}

TEST_P(BothFormats, UpsideDownLidarMirrorsTheBeams) {
  const std::string path = bag_path(test::temp_dir("rosbag_flip"));
  Recording r;
  r.upside_down = true;
  record(path, GetParam(), r);
  const auto log = load(path);
  EXPECT_FALSE(log.scans[0]->rightToLeft);
  EXPECT_NEAR(log.scans[0]->sensorPose.yaw(), 0.1, 1e-6);
}

TEST_P(BothFormats, PicksTheOnlyTopicOfTheTypeWhenTheDefaultIsAbsent) {
  const std::string dir = test::temp_dir("rosbag_pick");
  Recording r;
  r.scan_topic = "/base_scan";
  r.odom_on = "/wheel_odom";
  record(bag_path(dir), GetParam(), r);
  const auto log = load(bag_path(dir));
  EXPECT_EQ(log.scans.size(), 20u);
  EXPECT_EQ(log.odometry.size(), 41u);
  ASSERT_EQ(log.warnings.size(), 2u);
  EXPECT_TRUE(has(log.warnings[0], "using /base_scan")) << log.warnings[0];
  EXPECT_TRUE(has(log.warnings[1], "using /wheel_odom")) << log.warnings[1];
  // A name the user set is not replaced.
  io::RosbagOptions o;
  o.scan_topic = "/front_scan";
  const auto e = error_of([&] { load(bag_path(dir), o); });
  EXPECT_TRUE(has(e, "no topic /front_scan ([rosbag] scan_topic)")) << e;
  EXPECT_TRUE(has(e, "/base_scan (sensor_msgs")) << e;
}

TEST_P(BothFormats, AmbiguousTopicsListTheBagsTopics) {
  const std::string dir = test::temp_dir("rosbag_ambiguous");
  Recording r;
  r.scan_topic = "/scan_front";
  r.extra_scan_topic = "/scan_rear";
  record(bag_path(dir), GetParam(), r);
  const auto e = error_of([&] { load(bag_path(dir)); });
  EXPECT_TRUE(has(e, bag_path(dir))) << e;
  EXPECT_TRUE(has(e, "2 sensor_msgs/LaserScan topics (/scan_front, /scan_rear)")) << e;
  EXPECT_TRUE(has(e, "[rosbag] scan_topic")) << e;
  EXPECT_TRUE(has(e, "/odom (nav_msgs")) << e;
  io::RosbagOptions o;
  o.scan_topic = "/scan_rear";
  EXPECT_EQ(load(bag_path(dir), o).scans.size(), 20u);
}

TEST_P(BothFormats, WrongMessageTypeAndMissingScansAreErrors) {
  const std::string dir = test::temp_dir("rosbag_type");
  Recording r;
  r.odom_on = "/scan";  // Odometry messages on /scan, no LaserScan anywhere
  r.scans = 0;
  record(bag_path(dir), GetParam(), r);
  auto e = error_of([&] { load(bag_path(dir)); });
  EXPECT_TRUE(has(e, "topic /scan is nav_msgs/")) << e;
  EXPECT_TRUE(has(e, "expected sensor_msgs/LaserScan")) << e;
  const std::string dir2 = test::temp_dir("rosbag_noscan");
  Recording none;
  none.scans = 0;
  record(bag_path(dir2), GetParam(), none);
  e = error_of([&] { load(bag_path(dir2)); });
  EXPECT_TRUE(has(e, "no sensor_msgs/LaserScan topic")) << e;
}

TEST_P(BothFormats, NoStaticTransformNeedsTheRobotsMount) {
  const std::string dir = test::temp_dir("rosbag_nostatic");
  Recording r;
  r.tf_static = false;
  record(bag_path(dir), GetParam(), r);
  const auto e = error_of([&] { load(bag_path(dir)); });
  EXPECT_TRUE(has(e, "no transform from base_link to the scans' frame 'laser'")) << e;
  EXPECT_TRUE(has(e, "rosbag.lidar_mount=robot")) << e;
  io::RosbagOptions o;
  o.lidar_mount = "robot";
  o.laser_x = 0.3;
  const auto log = load(bag_path(dir), o);
  EXPECT_NEAR(log.scans[0]->sensorPose.x(), 0.3, 1e-12);
  EXPECT_TRUE(log.imu.size() > 0);
  ASSERT_FALSE(log.warnings.empty());
  EXPECT_TRUE(has(log.warnings.back(), "IMU's frame 'imu_link'")) << log.warnings.back();
}

TEST_P(BothFormats, OdometryFromTfWhenTheBagHasNoOdometryTopic) {
  const std::string dir = test::temp_dir("rosbag_tfodom");
  Recording r;
  r.odom = false;
  record(bag_path(dir), GetParam(), r);
  const auto log = load(bag_path(dir));
  ASSERT_EQ(log.odometry.size(), 41u);
  EXPECT_FALSE(log.odometry.back()->hasVelocities);
  EXPECT_NEAR(log.odometry.back()->odometry.x(), 1.0, 1e-9);
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_TRUE(has(log.warnings[0], "odometry from the transforms on /tf")) << log.warnings[0];
  Recording bare = r;
  bare.tf = false;
  const std::string dir2 = test::temp_dir("rosbag_noodom");
  record(bag_path(dir2), GetParam(), bare);
  const auto e = error_of([&] { load(bag_path(dir2)); });
  EXPECT_TRUE(has(e, "no odometry")) << e;
}

TEST_P(BothFormats, EmptyBagIsAnError) {
  const std::string path = bag_path(test::temp_dir("rosbag_empty"));
  io::BagWriter::create(path, GetParam())->close();
  const auto e = error_of([&] { load(path); });
  EXPECT_TRUE(has(e, path)) << e;
  EXPECT_TRUE(has(e, "empty bag")) << e;
}

INSTANTIATE_TEST_SUITE_P(Rosbag, BothFormats, ::testing::Values(io::BagFormat::ros1, io::BagFormat::ros2),
                         [](const auto& p) { return p.param == io::BagFormat::ros1 ? "ros1" : "ros2"; });

namespace {

std::string read_all(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void write_all(const std::string& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

// Offset of a field's value inside the ROS 1 bag-header record ("#ROSBAG V2.0\n" then
// header_len, fields of field_len "name=value").
std::size_t bag_header_field(const std::string& bag, const std::string& name) {
  std::uint32_t header_len = 0;
  std::memcpy(&header_len, bag.data() + 13, 4);
  std::size_t p = 17;
  while (p < 17 + header_len) {
    std::uint32_t len = 0;
    std::memcpy(&len, bag.data() + p, 4);
    const std::string field = bag.substr(p + 4, len);
    if (field.compare(0, name.size() + 1, name + "=") == 0) return p + 4 + name.size() + 1;
    p += 4 + len;
  }
  return std::string::npos;
}

}  // namespace

TEST(Rosbag1, UnindexedBagFromACrashedRecorder) {
  // A recorder that dies leaves the bag header's index position at 0 and no index
  // records after the last chunk: rebuild exactly that from a finished bag.
  const std::string dir = test::temp_dir("rosbag_unindexed");
  record(dir + "/run.bag", io::BagFormat::ros1);
  std::string bag = read_all(dir + "/run.bag");
  const std::size_t at = bag_header_field(bag, "index_pos");
  ASSERT_NE(at, std::string::npos);
  std::uint64_t index_pos = 0;
  std::memcpy(&index_pos, bag.data() + at, 8);
  ASSERT_GT(index_pos, 4096u);
  ASSERT_LT(index_pos, bag.size());
  bag.resize(index_pos);
  for (const char* f : {"index_pos", "conn_count", "chunk_count"}) {
    const std::size_t v = bag_header_field(bag, f);
    std::memset(&bag[v], 0, std::string(f) == "index_pos" ? 8 : 4);
  }
  write_all(dir + "/run.bag.active", bag);
  const auto e = error_of([&] { load(dir + "/run.bag.active"); });
  EXPECT_TRUE(has(e, dir + "/run.bag.active")) << e;
  EXPECT_TRUE(has(e, "no index")) << e;
  EXPECT_TRUE(has(e, "rosbag reindex")) << e;
}

TEST(Rosbag1, LengthsPositionsAndCountsThatDoNotAddUpAreRefused) {
  // rosbag_storage allocates what a record declares and seeks where the index
  // points; such bags must be refused, naming the record, before it opens them.
  const std::string dir = test::temp_dir("rosbag_structure");
  record(dir + "/run.bag", io::BagFormat::ros1);
  const std::string bag = read_all(dir + "/run.bag");
  std::uint64_t index_pos = 0;
  std::memcpy(&index_pos, bag.data() + bag_header_field(bag, "index_pos"), 8);
  const auto refused = [&](std::string changed, const std::string& why) {
    write_all(dir + "/bad.bag", changed);
    const auto e = error_of([&] { load(dir + "/bad.bag"); });
    EXPECT_TRUE(has(e, dir + "/bad.bag: not a readable ROS 1 bag")) << e;
    EXPECT_TRUE(has(e, why)) << e;
  };
  std::string huge_header = bag;  // the first connection record declares a 4 GiB header
  const std::uint32_t four_gib = 0xfffffff0u;
  std::memcpy(&huge_header[index_pos], &four_gib, 4);
  refused(huge_header, "declares a header of 4294967280 bytes");
  std::string moved_index = bag;  // the index position one byte into a record
  const std::uint64_t off_by_one = index_pos + 1;
  std::memcpy(&moved_index[bag_header_field(bag, "index_pos")], &off_by_one, 8);
  refused(moved_index, "index position is not a record");
  std::string counts = bag;  // more chunks counted than the index has
  const std::uint32_t many = 1000000;
  std::memcpy(&counts[bag_header_field(bag, "chunk_count")], &many, 4);
  refused(counts, "and 1000000 chunks; the index has");
}

TEST(Rosbag1, TruncatedAndNonBagFiles) {
  const std::string dir = test::temp_dir("rosbag_truncated");
  record(dir + "/run.bag", io::BagFormat::ros1);
  const std::string bag = read_all(dir + "/run.bag");
  for (const double keep : {0.9, 0.5, 0.01}) {
    write_all(dir + "/cut.bag", bag.substr(0, static_cast<std::size_t>(keep * static_cast<double>(bag.size()))));
    const auto e = error_of([&] { load(dir + "/cut.bag"); });
    EXPECT_TRUE(has(e, dir + "/cut.bag")) << e;
    EXPECT_TRUE(has(e, "truncated")) << keep << ": " << e;
  }
  write_all(dir + "/notes.bag", "FLASER 3 1 2 3\n");
  auto e = error_of([&] { load(dir + "/notes.bag"); });
  EXPECT_TRUE(has(e, "not a ROS bag")) << e;
  write_all(dir + "/zero.bag", "");
  e = error_of([&] { load(dir + "/zero.bag"); });
  EXPECT_TRUE(has(e, "empty file")) << e;
  e = error_of([&] { load(dir + "/missing.bag"); });
  EXPECT_TRUE(has(e, dir + "/missing.bag: not found")) << e;
  write_all(dir + "/run.mcap", "\x89MCAP0\r\n");
  e = error_of([&] { load(dir + "/run.mcap"); });
  EXPECT_TRUE(has(e, "MCAP")) << e;
  EXPECT_TRUE(has(e, "ros2 bag convert")) << e;
}

TEST(Rosbag2, MetadataWithoutItsDb3AndDb3WithoutMetadata) {
  const std::string dir = test::temp_dir("rosbag2_parts");
  record(dir + "/run", io::BagFormat::ros2);
  ASSERT_TRUE(fs::exists(dir + "/run/metadata.yaml"));
  ASSERT_TRUE(fs::exists(dir + "/run/run_0.db3"));
  // The .db3 alone (its folder copied without metadata.yaml, or a recorder that never wrote it).
  fs::create_directories(dir + "/db3_only");
  fs::copy_file(dir + "/run/run_0.db3", dir + "/db3_only/run_0.db3");
  auto log = load(dir + "/db3_only");
  EXPECT_EQ(log.scans.size(), 20u);
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_TRUE(has(log.warnings[0], "no metadata.yaml")) << log.warnings[0];
  EXPECT_EQ(load(dir + "/db3_only/run_0.db3").scans.size(), 20u);
  EXPECT_EQ(load(dir + "/run/metadata.yaml").scans.size(), 20u);
  // metadata.yaml whose .db3 is gone.
  fs::create_directories(dir + "/meta_only");
  fs::copy_file(dir + "/run/metadata.yaml", dir + "/meta_only/metadata.yaml");
  auto e = error_of([&] { load(dir + "/meta_only"); });
  EXPECT_TRUE(has(e, dir + "/meta_only/metadata.yaml")) << e;
  EXPECT_TRUE(has(e, "lists run_0.db3, which is missing")) << e;
  // Storage or compression this reader does not have.
  std::string meta = read_all(dir + "/run/metadata.yaml");
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string m = meta;
    m.replace(m.find(from), from.size(), to);
    return m;
  };
  write_all(dir + "/meta_only/metadata.yaml", with("storage_identifier: sqlite3", "storage_identifier: mcap"));
  e = error_of([&] { load(dir + "/meta_only"); });
  EXPECT_TRUE(has(e, "MCAP storage")) << e;
  write_all(dir + "/meta_only/metadata.yaml", with("compression_format: \"\"", "compression_format: zstd"));
  e = error_of([&] { load(dir + "/meta_only"); });
  EXPECT_TRUE(has(e, "compressed bag (zstd")) << e;
  write_all(dir + "/meta_only/metadata.yaml", "just: text\n");
  e = error_of([&] { load(dir + "/meta_only"); });
  EXPECT_TRUE(has(e, "not a rosbag2 metadata.yaml")) << e;
  fs::create_directories(dir + "/nothing");
  e = error_of([&] { load(dir + "/nothing"); });
  EXPECT_TRUE(has(e, "neither metadata.yaml nor .db3")) << e;
}

TEST(Rosbag2, TruncatedOrForeignDb3) {
  const std::string dir = test::temp_dir("rosbag2_cut");
  record(dir + "/run", io::BagFormat::ros2);
  const std::string db = read_all(dir + "/run/run_0.db3");
  for (const double keep : {0.6, 0.1}) {
    fs::remove_all(dir + "/cut");
    fs::create_directories(dir + "/cut");
    write_all(dir + "/cut/run_0.db3", db.substr(0, static_cast<std::size_t>(keep * static_cast<double>(db.size()))));
    fs::copy_file(dir + "/run/metadata.yaml", dir + "/cut/metadata.yaml");
    const auto e = error_of([&] { load(dir + "/cut"); });
    EXPECT_TRUE(has(e, dir + "/cut/run_0.db3")) << e;
    EXPECT_TRUE(has(e, "truncated or corrupt")) << keep << ": " << e;
  }
  write_all(dir + "/other.db3", std::string("SQLite format 3\0", 16) + std::string(1000, '\0'));
  const auto e = error_of([&] { load(dir + "/other.db3"); });
  EXPECT_TRUE(has(e, dir + "/other.db3")) << e;
}

TEST(Rosbag2, ConvertedBagReadsLikeTheOriginal) {
  const std::string dir = test::temp_dir("rosbag_convert");
  record(dir + "/run.bag", io::BagFormat::ros1);
  auto in = io::BagReader::open(dir + "/run.bag");
  auto out = io::BagWriter::create(dir + "/run2", io::BagFormat::ros2);
  std::vector<std::string> names;
  for (const auto& t : in->topics()) names.push_back(t.name);
  in->read(names, [&](const io::BagMessage& m) { out->write(m.topic->name, m.receive_ns, m.message); });
  out->close();
  const auto a = load(dir + "/run.bag"), b = load(dir + "/run2");
  ASSERT_EQ(a.scans.size(), b.scans.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    EXPECT_EQ(a.scans[i]->timestamp, b.scans[i]->timestamp);
    for (std::size_t k = 0; k < a.scans[i]->getScanSize(); ++k)
      EXPECT_EQ(a.scans[i]->getScanRange(k), b.scans[i]->getScanRange(k));
  }
  ASSERT_EQ(a.odometry.size(), b.odometry.size());
  for (std::size_t i = 0; i < a.odometry.size(); ++i) EXPECT_EQ(a.odometry[i]->odometry, b.odometry[i]->odometry);
}

// The benchmark's own bags (skipped without the shared data).
TEST(RosbagRealData, Fr079MountComesFromTfStaticAndIntelCountsMatch) {
  const std::string d = test::data_dir();
  if (d.empty()) GTEST_SKIP() << "shared data not found (SLAM_DATA_DIR)";
  const std::string k = d + "/kuemmerle2009-slam-benchmark/";
  const auto fr079 = load(k + "fr079.orig.bag");
  ASSERT_EQ(fr079.scans.size(), 4934u);
  EXPECT_NEAR(fr079.scans[0]->sensorPose.x(), 0.04, 1e-9);
  EXPECT_NEAR(fr079.scans[0]->sensorPose.y(), 0.0, 1e-9);
  EXPECT_EQ(fr079.scans[0]->getScanSize(), 360u);
  EXPECT_NEAR(fr079.scans[0]->aperture, M_PI, 1e-5);
  EXPECT_EQ(fr079.odometry.size(), 8951u);
  const auto intel = load(k + "intel.orig.bag");
  EXPECT_EQ(intel.scans.size(), 13631u);
  EXPECT_EQ(intel.odometry.size(), 26915u);
  EXPECT_NEAR(intel.scans[0]->sensorPose.x(), 0.0, 1e-12);
  // Intel was recorded out of stamp order (its CARMEN log's 631 backward stamps): header.seq tells.
  ASSERT_FALSE(intel.warnings.empty());
  EXPECT_TRUE(has(intel.warnings[0], "header.seq runs backwards 674 times")) << intel.warnings[0];
  EXPECT_TRUE(fr079.warnings.empty()) << fr079.warnings[0];
  // In the publisher's order the stamps run backwards as in the CARMEN log made from the bag's file order.
  io::RosbagOptions o;
  o.order = "seq";
  const auto recorded = load(k + "intel.orig.bag", o);
  ASSERT_EQ(recorded.warnings.size(), 1u);
  EXPECT_TRUE(has(recorded.warnings[0], "scan stamps run backwards 631 times in header.seq order"))
      << recorded.warnings[0];
}

TEST(RosbagRealData, AcesConvertedToRos2ReadsExactlyLikeTheRos1Bag) {
  const std::string d = test::data_dir();
  if (d.empty()) GTEST_SKIP() << "shared data not found (SLAM_DATA_DIR)";
  const std::string bag = d + "/kuemmerle2009-slam-benchmark/aces.orig.bag";
  const std::string out = test::temp_dir("rosbag_aces") + "/aces";
  auto in = io::BagReader::open(bag);
  auto w = io::BagWriter::create(out, io::BagFormat::ros2);
  std::vector<std::string> names;
  for (const auto& t : in->topics()) names.push_back(t.name);
  in->read(names, [&](const io::BagMessage& m) { w->write(m.topic->name, m.receive_ns, m.message); });
  w->close();
  const auto a = load(bag), b = load(out);
  ASSERT_EQ(a.scans.size(), 7374u);
  ASSERT_EQ(b.scans.size(), a.scans.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    ASSERT_EQ(a.scans[i]->timestamp, b.scans[i]->timestamp) << i;
    ASSERT_EQ(a.scans[i]->sensorPose, b.scans[i]->sensorPose) << i;
    for (std::size_t k = 0; k < a.scans[i]->getScanSize(); ++k) {
      ASSERT_EQ(a.scans[i]->getScanRange(k), b.scans[i]->getScanRange(k)) << i;
      ASSERT_EQ(a.scans[i]->getScanRangeValidity(k), b.scans[i]->getScanRangeValidity(k)) << i;
    }
  }
  ASSERT_EQ(b.odometry.size(), a.odometry.size());
  for (std::size_t i = 0; i < a.odometry.size(); ++i) {
    ASSERT_EQ(a.odometry[i]->timestamp, b.odometry[i]->timestamp);
    ASSERT_EQ(a.odometry[i]->odometry, b.odometry[i]->odometry);
    ASSERT_EQ(a.odometry[i]->velocityLocal.vx, b.odometry[i]->velocityLocal.vx);
  }
}
