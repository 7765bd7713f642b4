#include "slam/io/ece276a.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "slam/io/error.hpp"
#include "slam/io/npz.hpp"
#include "test_support.hpp"

using namespace slam;
using io::NpyArray;

TEST(Ece276a, LoadsRealEncodersImuKinectStamps) {
  const std::string data = test::data_dir();
  if (data.empty()) GTEST_SKIP() << "real data folder " << SLAM_DATA_DIR << " is absent";
  io::Ece276aOptions o;
  o.folder = data + "/ucsd-ece276a-pr2";
  o.dataset = 20;
  o.lidar = false;
  const auto log = io::load_ece276a(o);
  EXPECT_EQ(log.encoders.size(), 4956u);
  EXPECT_EQ(log.imu.size(), 12187u);
  EXPECT_NEAR(log.imu[0]->get(mrpt::obs::IMU_Z_ACC), 1.022 * 9.80665, 0.01);
  // Images are not in the shared folder: asking for the camera names the missing PNG.
  o.camera = true;
  try {
    io::load_ece276a(o);
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("disparity20_1.png"), std::string::npos) << e.what();
  }
}

namespace {

struct BadCase {
  std::string name, file;
  std::map<std::string, NpyArray> arrays;
  std::string expect;  // a fragment the message must contain
};

std::map<std::string, NpyArray> good_encoders() {
  return {{"counts", NpyArray::from_int16(std::vector<std::int16_t>(12, 1), {4, 3})},
          {"time_stamps", NpyArray::from_double({1, 2, 3}, {3})}};
}

}  // namespace

TEST(Ece276a, BadInputsNameFileKeyAndProblem) {
  const auto dir = test::temp_dir("ece");
  std::vector<BadCase> cases;
  auto e = good_encoders();
  e.erase("counts");
  cases.push_back({"missing key", "Encoders7.npz", e, "missing key 'counts'"});
  e = good_encoders();
  e["counts"] = NpyArray::from_double(std::vector<double>(12, 1), {4, 3});
  cases.push_back({"wrong dtype", "Encoders7.npz", e, "expected an integer dtype"});
  e = good_encoders();
  e["counts"] = NpyArray::from_int16(std::vector<std::int16_t>(9, 1), {3, 3});
  cases.push_back({"wrong shape", "Encoders7.npz", e, "expected shape (4, N)"});
  e = good_encoders();
  e["time_stamps"] = NpyArray::from_double({1, 2}, {2});
  cases.push_back({"length mismatch", "Encoders7.npz", e, "has 3 samples but 'time_stamps' has 2"});
  e = good_encoders();
  e["time_stamps"] = NpyArray::from_double({1, 3, 2}, {3});
  cases.push_back({"backwards", "Encoders7.npz", e, "run backwards at index 2"});
  e = good_encoders();
  e["time_stamps"] = NpyArray::from_double({1, std::nan(""), 2}, {3});
  cases.push_back({"non-finite", "Encoders7.npz", e, "non-finite time stamp at index 1"});
  for (const auto& c : cases) {
    std::filesystem::remove_all(dir + "/d");
    std::filesystem::create_directories(dir + "/d");
    io::write_npz(dir + "/d/" + c.file, c.arrays, true);
    io::Ece276aOptions o;
    o.folder = dir + "/d";
    o.dataset = 7;
    o.imu = o.lidar = false;
    try {
      io::load_ece276a(o);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const io::InputError& err) {
      const std::string msg = err.what();
      EXPECT_NE(msg.find(c.file), std::string::npos) << c.name << ": " << msg;
      EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
    }
  }
  // Missing file and missing folder.
  io::Ece276aOptions o;
  o.folder = dir + "/nowhere";
  EXPECT_THROW(io::load_ece276a(o), io::InputError);
  std::filesystem::create_directories(dir + "/empty");
  o.folder = dir + "/empty";
  try {
    io::load_ece276a(o);
    FAIL();
  } catch (const io::InputError& err) {
    EXPECT_NE(std::string(err.what()).find("Encoders20.npz: file not found"), std::string::npos) << err.what();
  }
}

TEST(Ece276a, ReadsHokuyoScans) {
  const auto dir = test::temp_dir("ece");
  io::write_npz(dir + "/Encoders3.npz", good_encoders(), false);
  std::vector<float> ranges(5 * 2, 2.0f);
  ranges[0] = 0.01f;  // below range_min: invalid
  ranges[2] = 40.f;   // beam 1 of scan 0 (C order, (beams, scans)) beyond range_max: invalid
  io::write_npz(dir + "/Hokuyo3.npz",
                {{"angle_min", NpyArray::scalar(-1.0)},
                 {"angle_max", NpyArray::scalar(1.0)},
                 {"angle_increment", NpyArray::scalar(0.5)},
                 {"range_min", NpyArray::scalar(0.1)},
                 {"range_max", NpyArray::scalar(30.0)},
                 {"ranges", NpyArray::from_float(ranges, {5, 2})},
                 {"time_stamps", NpyArray::from_double({1.5, 2.5}, {2})}},
                true);
  io::Ece276aOptions o;
  o.folder = dir;
  o.dataset = 3;
  o.imu = false;
  o.lidar_x = 0.3;
  const auto log = io::load_ece276a(o);
  ASSERT_EQ(log.scans.size(), 2u);
  const auto& s = *log.scans[0];
  EXPECT_EQ(s.getScanSize(), 5u);
  EXPECT_NEAR(s.aperture, 2.0, 1e-6);
  EXPECT_FALSE(s.getScanRangeValidity(0));
  EXPECT_FALSE(s.getScanRangeValidity(1));
  EXPECT_TRUE(s.getScanRangeValidity(2));
  EXPECT_NEAR(s.sensorPose.x(), 0.3, 1e-12);
  EXPECT_NEAR(io::to_seconds(log.scans[1]->timestamp), 2.5, 1e-6);
}
