// Writes small valid inputs for the fuzz targets, and libFuzzer dictionaries:
//   make_seeds DIR -> DIR/npy/*.npy DIR/npz/*.npz DIR/carmen/*.clf DIR/cdr/*
//                     DIR/png/*.png DIR/rawlog/*.rawlog DIR/bag/*.bag
//                     DIR/*.dict
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/serialization/CArchive.h>

#include "slam/io/bag_file.hpp"
#include "slam/io/images.hpp"
#include "slam/io/npy.hpp"
#include "slam/io/npz.hpp"
#include "slam/io/rawlog.hpp"
#include "slam/io/ros_messages.hpp"

namespace fs = std::filesystem;
using slam::io::NpyArray;

namespace {

void write(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

void write(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  write(p, std::string(bytes.begin(), bytes.end()));
}

// A hand-made .npy with any header (big-endian, Fortran order, ...).
std::string npy(const std::string& header, const std::string& data) {
  std::string h = header;
  while ((10 + h.size() + 1) % 64) h += ' ';
  h += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(h.size() & 0xff);
  out += static_cast<char>(h.size() >> 8);
  return out + h + data;
}

namespace ros = slam::io::ros;

/// One message of each type slam_app reads from bags.
struct RosSamples {
  ros::LaserScan scan;
  ros::Odometry odom;
  ros::TFMessage tf;
  ros::Imu imu;
};

RosSamples ros_samples() {
  RosSamples m;
  m.scan.header.stamp = {1600000000, 5000};
  m.scan.header.frame_id = "laser";
  m.scan.angle_min = -1.5f;
  m.scan.angle_increment = 0.5f;
  m.scan.range_max = 30;
  m.scan.ranges = {1, 2, 3, 4, 5, 6, 7};
  m.scan.intensities = {9};
  m.odom.header.frame_id = "odom";
  m.odom.child_frame_id = "base_link";
  m.odom.pose.position = {1, 2, 0};
  m.odom.twist.linear.x = -0.3;
  m.tf.transforms.resize(2);
  m.tf.transforms[0].header.frame_id = "odom";
  m.tf.transforms[0].child_frame_id = "base_link";
  m.tf.transforms[1].header.frame_id = "base_link";
  m.tf.transforms[1].child_frame_id = "laser";
  m.imu.header.frame_id = "imu_link";
  m.imu.angular_velocity.z = 0.1;
  return m;
}

std::map<std::string, NpyArray> seed_npy(const fs::path& dir) {
  const std::map<std::string, NpyArray> arrays = {
      {"f64", NpyArray::from_double({1.5, -2.0, 3.25}, {3})},
      {"f32", NpyArray::from_float({1, 2, 3, 4, 5, 6}, {2, 3})},
      {"i16", NpyArray::from_int16({-3, 7, 1000, 0}, {4, 1})},
      {"scalar", NpyArray::scalar(42.0)},
      {"empty", NpyArray::from_double({}, {0, 3})},
  };
  for (const auto& [name, a] : arrays) write(dir / "npy" / (name + ".npy"), slam::io::serialize_npy(a));
  write(dir / "npy" / "fortran_be.npy",
        npy("{'descr': '>i4', 'fortran_order': True, 'shape': (2, 3), }",
            std::string("\0\0\0\1\0\0\0\2\0\0\0\3\0\0\0\4\0\0\0\5\0\0\0\6", 24)));
  write(dir / "npy" / "bool.npy", npy("{'descr': '|b1', 'fortran_order': False, 'shape': (3,), }", "\1\0\1"));
  write(dir / "npy" / "u8_3d.npy",
        npy("{'descr': '|u1', 'fortran_order': True, 'shape': (2, 1, 2), }", std::string("\1\2\3\4", 4)));

  return arrays;
}

void seed_npz(const fs::path& dir, const std::map<std::string, NpyArray>& arrays) {
  // fuzz_npz: first byte 0 = the rest is the .npz file; 1 / 3 = the rest,
  // split at '|', are the entries of a stored / deflated zip.
  const fs::path tmp = dir / "npz" / "tmp.npz";
  const auto npz_seed = [&](const std::string& name, const std::map<std::string, NpyArray>& a, bool compress) {
    slam::io::write_npz(tmp.string(), a, compress);
    std::ifstream in(tmp, std::ios::binary);
    write(dir / "npz" / name, std::string(1, '\0') + std::string(std::istreambuf_iterator<char>(in), {}));
    fs::remove(tmp);
  };
  npz_seed("deflate.npz", arrays, true);
  npz_seed("stored.npz", arrays, false);
  npz_seed("one.npz", {{"time_stamps", NpyArray::from_double({1, 2}, {2})}}, false);
  const auto bytes = [](const NpyArray& a) {
    const auto v = slam::io::serialize_npy(a);
    return std::string(v.begin(), v.end());
  };
  write(dir / "npz" / "entries_stored", "\1" + bytes(arrays.at("f64")) + "|" + bytes(arrays.at("i16")));
  write(dir / "npz" / "entries_deflate", "\3" + bytes(arrays.at("f32")) + "|" + bytes(arrays.at("scalar")));
}

void seed_carmen(const fs::path& dir) {
  // CARMEN inputs: the first byte selects options in fuzz_carmen.
  const std::string flaser = "FLASER 4 1.0 2.5 81.91 0.0 0.5 0.25 0.1 0.5 0.25 0.1 100.1 bag 100.1\n";
  const std::string odom = "ODOM 0.5 0.25 0.1 0.3 -0.2 0 100.0 bag 100.0\n";
  const std::string robotlaser =
      "ROBOTLASER1 0 -1.5 3.1 1.0 20.0 0.01 0 4 1.0 25.0 3.0 4.0 1 7.0 "
      "0.7 0.3 0.2 0.7 0.3 0.2 0.1 0.0 0.5 0.5 0.2 100.4 host 100.4\n";
  const std::string header =
      "# scan params in bag: angle_min=-1.570796 angle_max=1.570797 range_max=80.00 n=180\n"
      "# static tf base_link->laser (t, parent, child, x, y, theta): [(1.0, 'base_link', 'laser', 0.04, 0.0, 0.0)]\n";
  write(dir / "carmen" / "derived.clf", "\0" + header + odom + flaser + odom + flaser);
  write(dir / "carmen" / "robotlaser.clf", "\1" + robotlaser + odom);
  write(dir / "carmen" / "radish.clf",
        "\3PARAM robot_front_laser_max 50 nohost 0\nPARAM robot_frontlaser_offset -0.04 nohost 0\n" + odom + flaser +
            "NEFF 12.5\nRLASER 2 1 1 0 0 0 0 0 0 100.15 bag 100.15\nTRUEPOS 1 2 3 4 5 6 1 h 1\n");
}

void seed_cdr(const fs::path& dir, const RosSamples& m) {
  // CDR blobs as rosbag2 stores them; the first byte picks the type in fuzz_cdr
  // (0 LaserScan, 1 Odometry, 2 TFMessage, 3 Imu).
  const auto cdr_seed = [&](const std::string& name, char type, const ros::Message& m) {
    const auto b = ros::to_cdr(m);
    write(dir / "cdr" / name, std::string(1, type) + std::string(b.begin(), b.end()));
  };
  cdr_seed("scan", 0, m.scan);
  cdr_seed("odom", 1, m.odom);
  cdr_seed("tf", 2, m.tf);
  cdr_seed("imu", 3, m.imu);
}

void seed_bags(const fs::path& dir, const RosSamples& m) {
  // Bags of both kinds with one message of each type (a .db3 without its
  // metadata.yaml is read, as a recorder's unfinished bag is).
  const auto bag_seed = [&](const fs::path& path, slam::io::BagFormat format) {
    auto bag = slam::io::BagWriter::create(path.string(), format);
    bag->write("/scan", 1600000000000005000, m.scan);
    bag->write("/odom", 1600000000000006000, m.odom);
    bag->write("/tf", 1600000000000007000, m.tf);
    bag->write("/tf_static", 1600000000000000000, m.tf);
    bag->write("/imu", 1600000000000008000, m.imu);
    bag->write("/scan", 1600000000100005000, m.scan);
    bag->close();
  };
  bag_seed(dir / "bag" / "ros1.bag", slam::io::BagFormat::ros1);
  bag_seed(dir / "ros2_bag", slam::io::BagFormat::ros2);
  for (const auto& e : fs::directory_iterator(dir / "ros2_bag"))
    if (e.path().extension() == ".db3") fs::copy_file(e.path(), dir / "bag" / "ros2.bag");
  fs::remove_all(dir / "ros2_bag");
}

void write_dictionaries(const fs::path& dir) {
  write(dir / "bag.dict",
        "\"#ROSBAG V2.0\\x0a\"\n\"SQLite format 3\\x00\"\n\"op=\"\n\"topic=\"\n\"conn=\"\n\"time=\"\n"
        "\"chunk_pos=\"\n\"compression=\"\n\"none\"\n\"bz2\"\n\"lz4\"\n\"size=\"\n\"index_pos=\"\n"
        "\"conn_count=\"\n\"chunk_count=\"\n\"md5sum=\"\n\"type=\"\n\"message_definition=\"\n"
        "\"sensor_msgs/LaserScan\"\n\"\\xff\\xff\\xff\\x7f\"\n");
  write(dir / "npy.dict",
        "\"\\x93NUMPY\"\n\"'descr'\"\n\"'fortran_order'\"\n\"'shape'\"\n\"True\"\n\"False\"\n\"'<f8'\"\n\"'>i2'\"\n"
        "\"'|b1'\"\n\"(\"\n\")\"\n\",\"\n\"{\"\n\"}\"\n");
  write(dir / "carmen.dict",
        "\"FLASER \"\n\"RLASER \"\n\"ROBOTLASER1 \"\n\"ROBOTLASER2 \"\n\"ODOM \"\n\"PARAM \"\n\"NEFF \"\n"
        "\"robot_front_laser_max\"\n\"robot_rear_laser_max\"\n\"robot_frontlaser_offset\"\n\"# scan params\"\n"
        "\"range_max=\"\n\"static tf\"\n\"'laser',\"\n\"nan\"\n\"inf\"\n\"-1e308\"\n\"\\x0a\"\n\" 0 \"\n\" 180 \"\n");
}

void seed_png(const fs::path& dir) {
  // PNG frames as the RGB-D readers meet them: 16-bit grey disparity, 8-bit
  // colour, colour with alpha (the fast path declines it), small sizes.
  slam::io::DepthImage16 depth;
  depth.width = 7;
  depth.height = 5;
  for (int i = 0; i < 35; ++i) depth.pixels.push_back(static_cast<std::uint16_t>(i * 1000 + (i % 3)));
  slam::io::write_depth_png((dir / "png" / "depth.png").string(), depth);
  slam::io::ColorImage color;
  color.width = 6;
  color.height = 4;
  for (int i = 0; i < 72; ++i) color.rgb.push_back(static_cast<std::uint8_t>(i * 37));
  slam::io::write_color_png((dir / "png" / "color.png").string(), color);
  const std::vector<std::uint8_t> alpha(24, 128);
  slam::io::write_color_png((dir / "png" / "color_alpha.png").string(), color, &alpha);
}

void seed_rawlog(const fs::path& dir) {
  // Rawlogs: both forms, plain and gzip.
  slam::io::SensorLog log;
  std::vector<mrpt::poses::CPose2D> poses;
  for (int i = 0; i < 3; ++i) {
    auto scan = mrpt::obs::CObservation2DRangeScan::Create();
    scan->sensorLabel = "LASER";
    scan->timestamp = slam::io::from_seconds(100.0 + 0.1 * i);
    scan->aperture = 3.0f;
    scan->resizeScan(5);
    for (int k = 0; k < 5; ++k) {
      scan->setScanRange(k, 1.0f + 0.5f * k);
      scan->setScanRangeValidity(k, k != 2);
    }
    log.scans.push_back(scan);
    poses.emplace_back(0.1 * i, 0.0, 0.05 * i);
  }
  slam::io::RawlogWriteOptions plain;
  plain.gzip_level = 0;
  slam::io::write_rawlog(log, (dir / "rawlog" / "action_observation.rawlog").string(), poses, plain);
  slam::io::write_rawlog(log, (dir / "rawlog" / "action_observation_gz.rawlog").string(), poses);
  {
    mrpt::io::CFileOutputStream out((dir / "rawlog" / "observations.rawlog").string());
    auto archive = mrpt::serialization::archiveFrom(out);
    auto odo = mrpt::obs::CObservationOdometry::Create();
    odo->timestamp = slam::io::from_seconds(100.0);
    odo->odometry = mrpt::poses::CPose2D(1, 2, 0.5);
    archive << *odo << *log.scans[0];
    auto imu = mrpt::obs::CObservationIMU::Create();
    imu->timestamp = slam::io::from_seconds(100.05);
    archive << *imu << *log.scans[1];
  }
  write(dir / "rawlog.dict",
        "\"mrpt::obs::CActionCollection\"\n\"mrpt::obs::CSensoryFrame\"\n\"mrpt::obs::CActionRobotMovement2D\"\n"
        "\"mrpt::obs::CObservation2DRangeScan\"\n\"mrpt::obs::CObservationOdometry\"\n\"mrpt::obs::CObservationIMU\"\n"
        "\"mrpt::poses::CPose2D\"\n\"\\x88\"\n\"\\xff\\xff\\xff\\x7f\"\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  for (const char* sub : {"npy", "npz", "carmen", "cdr", "png", "rawlog", "bag"}) fs::create_directories(dir / sub);
  seed_npz(dir, seed_npy(dir));
  seed_carmen(dir);
  const RosSamples samples = ros_samples();
  seed_cdr(dir, samples);
  seed_bags(dir, samples);
  write_dictionaries(dir);
  seed_png(dir);
  seed_rawlog(dir);
  std::printf("make_seeds: wrote seeds under %s\n", dir.string().c_str());
  return 0;
}
