// CARMEN output, configurable lidar layouts, the rooms generator and --set overrides.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/io/tum.hpp"
#include "slam/sim/simulator.hpp"
#include "test_support.hpp"
#include "test_worlds.hpp"

using namespace slam;
using namespace slam::sim;
namespace fs = std::filesystem;

namespace {

const char* const kCarmenSensors = R"(
[kinect]
enabled = false
[robot]
lidar_x = 0.22
[encoders]
rate = 10
scale = 1.002 1.0 1.002 1.0
[lidar]
rate = 5
beams = 180
fov_deg = 179
first_deg = -89.75
range_max = 20
[output]
format = carmen
)";

std::string read_all(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Occupancy lookup in the ground-truth map: is a cell within `r` cells of (x, y) occupied?
struct TrueMap {
  io::ColorImage img;
  double res = 0.05, x0 = 0, y0 = 0;
  explicit TrueMap(const std::string& gt) {
    img = io::read_color_png(gt + "/occupancy.png");
    const std::string y = read_all(gt + "/occupancy.yaml");
    res = std::stod(y.substr(y.find("resolution: ") + 12));
    const auto o = y.find("origin: [") + 9;
    x0 = std::stod(y.substr(o));
    y0 = std::stod(y.substr(y.find(',', o) + 1));
  }
  bool occupied_near(double x, double y, int r) const {
    const int c = static_cast<int>(std::floor((x - x0) / res)), row = img.height - 1 - static_cast<int>(std::floor((y - y0) / res));
    for (int dr = -r; dr <= r; ++dr)
      for (int dc = -r; dc <= r; ++dc) {
        const int cc = c + dc, rr = row + dr;
        if (cc < 0 || rr < 0 || cc >= img.width || rr >= img.height) continue;
        if (img.rgb[(static_cast<std::size_t>(rr) * img.width + cc) * 3] == 0) return true;
      }
    return false;
  }
};

}  // namespace

TEST(CarmenOutput, ALogTheCarmenLoaderReadsWithTheTrueGeometry) {
  const std::string dir = test::temp_dir("sim_carmen");
  test::write_file(dir + "/room.ini", test_worlds::room("", kCarmenSensors));
  const auto sum = simulate(load_scenario(dir + "/room.ini"), dir + "/out", {});
  EXPECT_FALSE(fs::exists(dir + "/out/Hokuyo7.npz")) << "a CARMEN data set is the log and its ground truth";
  io::CarmenOptions o;
  o.path = dir + "/out/log.clf.gz";
  o.laser_x = 0.22;
  const auto log = io::load_carmen(o);
  const auto gt = io::read_tum(dir + "/out/ground_truth/lidar.tum");
  ASSERT_EQ(log.scans.size(), sum.scans);
  ASSERT_EQ(gt.size(), log.scans.size());
  EXPECT_EQ(log.scans[0]->sensorLabel, "ROBOTLASER1");
  ASSERT_EQ(log.scans[0]->getScanSize(), 180u);
  EXPECT_NEAR(log.scans[0]->getScanAngle(0) + log.scans[0]->sensorPose.yaw(), -89.75 * M_PI / 180, 1e-5);
  EXPECT_NEAR(log.scans[0]->aperture, 179 * M_PI / 180, 1e-5);
  EXPECT_EQ(log.odometry.size(), sum.encoders + 1) << "one ODOM per encoder stamp, plus the start";
  // Every valid beam, cast from the true pose through the configured mount, ends on a true surface.
  const TrueMap map(dir + "/out/ground_truth");
  std::size_t valid = 0, on_surface = 0;
  for (std::size_t i = 0; i < log.scans.size(); i += 7) {
    EXPECT_NEAR(io::to_seconds(log.scans[i]->timestamp), gt[i].t, 2e-6);
    const auto& s = *log.scans[i];
    const mrpt::poses::CPose2D body(gt[i].pose.x(), gt[i].pose.y(), gt[i].pose.yaw());
    const mrpt::poses::CPose2D laser = body + mrpt::poses::CPose2D(s.sensorPose.x(), s.sensorPose.y(), s.sensorPose.yaw());
    for (std::size_t k = 0; k < s.getScanSize(); ++k) {
      if (!s.getScanRangeValidity(k)) continue;
      const double a = s.getScanAngle(k), r = s.getScanRange(k);
      const auto p = laser + mrpt::math::TPoint2D(r * std::cos(a), r * std::sin(a));
      ++valid;
      on_surface += map.occupied_near(p.x, p.y, 1);
    }
  }
  ASSERT_GT(valid, 1000u);
  EXPECT_GT(static_cast<double>(on_surface) / valid, 0.97);
  // The odometry is the encoders' dead reckoning: close to the truth over a short run, but not equal.
  const auto odo_d = log.scan_odometry.back() - log.scan_odometry.front();
  const mrpt::poses::CPose2D g0(gt.front().pose.x(), gt.front().pose.y(), gt.front().pose.yaw());
  const mrpt::poses::CPose2D g1(gt.back().pose.x(), gt.back().pose.y(), gt.back().pose.yaw());
  const auto true_d = g1 - g0;
  const double err = std::hypot(odo_d.x() - true_d.x(), odo_d.y() - true_d.y());
  EXPECT_LT(err, 1.0);
  EXPECT_GT(err, 1e-3);
}

TEST(CarmenOutput, LayoutsTheFormatCannotHoldAreErrors) {
  const std::string dir = test::temp_dir("sim_carmen");
  auto expect_error = [&](const std::string& sensors, const std::string& needle) {
    test::write_file(dir + "/w.ini", test_worlds::room("", sensors));
    try {
      load_scenario(dir + "/w.ini");
      ADD_FAILURE() << "no error, expected: " << needle;
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("[lidar]\nbeams = 180\n[kinect]\nenabled = false\n", "other layouts need [output] format = carmen");
  expect_error("[output]\nformat = carmen\n", "CARMEN logs hold no camera");
  expect_error("[output]\nformat = rosbag\n[kinect]\nenabled = false\n", "expected ece276a or carmen");
  expect_error("[lidar]\nbeams = 1\n[output]\nformat = carmen\n[kinect]\nenabled = false\n", "beams: must be in 2..10000");
}

TEST(RoomsGenerator, LookAlikeRoomsWithSeededDoorsAndFurniture) {
  const std::string dir = test::temp_dir("sim_rooms");
  auto world = [&](const std::string& rooms, const std::string& seed = "5") {
    test::write_file(dir + "/r.ini", "[world]\nseed = " + seed + "\n[walls]\nouter = rectangle 0 0 20 10\n" + rooms +
                                         "\n[floor]\nresolution = 0.05\n[motion]\nwaypoints = 1 1 19 1\n[kinect]\nenabled = false\n");
    return load_scenario(dir + "/r.ini");
  };
  // 16 m of corridor wall, rooms ~4 m wide: 4 rooms; per room two wall pieces beside the door and a
  // partition, then the last partition and the back wall; plus the 4 outer walls.
  const auto open = world("ward = rooms 2 2 18 2 5 4 door=1.0");
  EXPECT_EQ(open.world.walls.size(), 4u + 4 * 3 + 2);
  EXPECT_TRUE(open.world.boxes.empty());
  const auto shut = world("ward = rooms 2 2 18 2 5 4 door=1.0 closed=1 furniture=3");
  EXPECT_EQ(shut.world.walls.size(), 4u + 4 * 4 + 2) << "a shut door is one more wall";
  EXPECT_EQ(shut.world.boxes.size(), 12u);
  for (const auto& b : shut.world.boxes) {
    EXPECT_GT(b.center.y, 2.0) << "furniture stands inside the rooms (left of the wall line)";
    EXPECT_LT(b.center.y, 7.0);
    EXPECT_GT(b.center.x, 2.0);
    EXPECT_LT(b.center.x, 18.0);
  }
  // Seeded: the same ini gives the same rooms; another world seed moves the furniture.
  const auto again = world("ward = rooms 2 2 18 2 5 4 door=1.0 closed=1 furniture=3");
  EXPECT_EQ(again.world.boxes[5].center.x, shut.world.boxes[5].center.x);
  const auto other = world("ward = rooms 2 2 18 2 5 4 door=1.0 closed=1 furniture=3", "6");
  EXPECT_NE(other.world.boxes[5].center.x, shut.world.boxes[5].center.x);
  // --seed changes noise, not the building.
  EXPECT_EQ(load_scenario(dir + "/r.ini", 99).world.boxes[5].center.x, other.world.boxes[5].center.x);
  // Half the doors shut: some but not all, and the ground-truth map reaches only the open rooms.
  test::write_file(dir + "/h.ini", "[world]\nseed = 5\n[walls]\nouter = rectangle 0 0 40 10\n"
                                   "ward = rooms 1 2 39 2 5 4 door=1.0 closed=0.5\n[floor]\nresolution = 0.05\n"
                                   "[motion]\nwaypoints = 1 1 3 1\n[kinect]\nenabled = false\n");
  const auto half = load_scenario(dir + "/h.ini");
  const std::size_t shut_doors = half.world.walls.size() - (4 + 10 * 3 + 2);
  EXPECT_GT(shut_doors, 0u);
  EXPECT_LT(shut_doors, 10u);
  simulate(half, dir + "/out", {});
  const auto img = io::read_color_png(dir + "/out/ground_truth/occupancy.png");
  std::size_t free_rooms = 0;
  for (int k = 0; k < 10; ++k) {  // the centre of each room, 4.5 m up from the wall line
    const double x = 1 + 3.8 * k + 1.9, y = 4.5;
    const int c = static_cast<int>((x - half.world.lo.x) / 0.05), r = img.height - 1 - static_cast<int>((y - half.world.lo.y) / 0.05);
    free_rooms += img.rgb[(static_cast<std::size_t>(r) * img.width + c) * 3] == 254;
  }
  EXPECT_EQ(free_rooms, 10 - shut_doors);
}

TEST(RoomsGenerator, BadRowsNameTheKey) {
  const std::string dir = test::temp_dir("sim_rooms");
  auto expect_error = [&](const std::string& rooms, const std::string& needle) {
    test::write_file(dir + "/r.ini", "[walls]\n" + rooms + "\n[motion]\nwaypoints = 1 1 2 1\n[kinect]\nenabled = false\n");
    try {
      load_scenario(dir + "/r.ini");
      ADD_FAILURE() << "no error, expected: " << needle;
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("w = rooms 0 0 10 0 5", "[walls] w: 'rooms' takes x0 y0 x1 y1 depth width");
  expect_error("w = rooms 0 0 10 0 5 2 door=1.9", "door must be positive");
  expect_error("w = rooms 0 0 10 0 5 2 closed=2", "closed must be in [0, 1]");
  expect_error("w = rooms 0 0 10 0 5 2 windows=3", "unknown option 'windows='");
}

TEST(ScenarioOverrides, SetReplacesKeysInMemoryOnly) {
  const std::string dir = test::temp_dir("sim_overrides");
  test::write_file(dir + "/room.ini", test_worlds::room("", kCarmenSensors));
  const std::string before = read_all(dir + "/room.ini");
  const auto sc = load_scenario(dir + "/room.ini", -1, {"lidar.beams=361", "lidar.fov_deg=180", "world.name=other"});
  EXPECT_EQ(sc.lidar.beams, 361);
  EXPECT_NEAR(sc.lidar.increment, M_PI / 360, 1e-12);
  EXPECT_NEAR(sc.lidar.angle_min, -89.75 * M_PI / 180, 1e-12) << "first_deg of the file stays";
  EXPECT_EQ(sc.name, "other");
  EXPECT_EQ(read_all(dir + "/room.ini"), before) << "the file is never rewritten";
  EXPECT_THROW(load_scenario(dir + "/room.ini", -1, {"lidar.colour=red"}), io::InputError);
  EXPECT_THROW(load_scenario(dir + "/room.ini", -1, {"nodot=3"}), io::InputError);
}
