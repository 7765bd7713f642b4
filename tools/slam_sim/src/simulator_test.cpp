#include "slam/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "slam/io/ece276a.hpp"
#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/io/json_file.hpp"
#include "slam/io/npz.hpp"
#include "slam/io/tum.hpp"
#include "slam/parallel/parallel.hpp"
#include "slam/sim/floor_texture.hpp"
#include "slam/sim/kinect_render.hpp"
#include "slam/sim/sensors.hpp"
#include "slam/sim/trajectory.hpp"
#include "test_support.hpp"
#include "test_worlds.hpp"

using namespace slam;
using namespace slam::sim;
namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// Generates the tiny room once per test binary run, per seed, on `threads` threads (0: all cores).
std::string generate(const std::string& tag, long long seed = -1, const std::string& sensors = "", int threads = 0) {
  const std::string dir = test::temp_dir(tag);
  test::write_file(dir + "/room.ini", test_worlds::room("", sensors));
  parallel::Arena(threads).run([&] { simulate(load_scenario(dir + "/room.ini", seed), dir + "/out", {}); });
  return dir + "/out";
}

}  // namespace

TEST(Simulator, OutputLoadsWithTheCourseLoader) {
  const std::string out = generate("load");
  io::Ece276aOptions o;
  o.folder = out;
  o.dataset = 7;
  o.camera = true;
  o.lidar_x = 0.30;
  const auto log = io::load_ece276a(o);
  EXPECT_GT(log.encoders.size(), 200u);
  EXPECT_GT(log.imu.size(), 500u);
  EXPECT_GT(log.scans.size(), 200u);
  ASSERT_EQ(log.rgbd.size(), 3u);
  for (const auto& f : log.rgbd) EXPECT_FALSE(f.rgb_path.empty()) << "every disparity frame pairs with an RGB frame";
  EXPECT_NEAR(log.imu[0]->get(mrpt::obs::IMU_Z_ACC), 9.80665, 0.3);
  EXPECT_EQ(log.scans[0]->getScanSize(), 1081u);
  const auto d = io::read_depth_png(log.rgbd[0].disparity_path);
  const auto c = io::read_color_png(log.rgbd[0].rgb_path);
  EXPECT_EQ(d.width, 640);
  EXPECT_EQ(d.height, 480);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  for (const char* f : {"trajectory.tum", "lidar.tum", "disparity.tum", "rgb.tum", "occupancy.png", "occupancy.yaml",
                        "floor_texture.png", "floor_texture.yaml", "world.json"})
    EXPECT_TRUE(fs::exists(fs::path(out) / "ground_truth" / f)) << f;
  const auto lidar_gt = io::read_tum(out + "/ground_truth/lidar.tum");
  ASSERT_EQ(lidar_gt.size(), log.scans.size());
  EXPECT_NEAR(lidar_gt[5].t, io::to_seconds(log.scans[5]->timestamp), 1e-5);
  // The ramp tilts the robot: some poses leave the floor plane.
  double max_z = 0;
  for (const auto& p : io::read_tum(out + "/ground_truth/trajectory.tum")) max_z = std::max(max_z, p.pose.z());
  EXPECT_GT(max_z, 0.02);
  const std::string yaml = read_all(out + "/ground_truth/occupancy.yaml");
  EXPECT_NE(yaml.find("occupied_thresh: 0.65"), std::string::npos);
  EXPECT_NE(yaml.find("negate: 0"), std::string::npos);
}

// Keys, dtypes and dimensions as numpy sees them, against the real course files.
TEST(Simulator, NumpyReadsSameKeysDtypesShapesAsRealFiles) {
  const std::string why = test::ensure_numpy();
  if (!why.empty()) GTEST_SKIP() << why;
  const std::string out = generate("numpy");
  const std::string script = out + "/../describe.py";
  test::write_file(script,
                   "import sys, numpy as np\n"
                   "d = np.load(sys.argv[1])\n"
                   "for k in sorted(d.files):\n"
                   "    a = d[k]\n"
                   "    print(k, a.dtype, a.ndim, a.shape[0] if a.ndim else '-')\n");
  auto describe = [&](const std::string& file) {
    std::string text;
    EXPECT_EQ(test::run("python3 " + script + " " + file, &text), 0) << text;
    return text;
  };
  const std::string hok = describe(out + "/Hokuyo7.npz");
  EXPECT_EQ(hok,
            "angle_increment float64 0 -\nangle_max float64 0 -\nangle_min float64 0 -\nrange_max float64 0 -\n"
            "range_min float64 0 -\nranges float32 2 1081\ntime_stamps float64 1 " +
                std::to_string(io::NpzFile::read(out + "/Hokuyo7.npz").vector("time_stamps").size()) + "\n");
  std::string ranges_ok;
  test::run("python3 -c \"import numpy as np; d=np.load('" + out +
                "/Hokuyo7.npz'); print(d['ranges'].shape[1] == d['time_stamps'].shape[0], float(d['angle_min']))\"",
            &ranges_ok);
  EXPECT_EQ(ranges_ok, "True -2.356194490192345\n");
  const std::string real = test::data_dir();
  if (real.empty()) GTEST_SKIP() << "real data folder " << SLAM_DATA_DIR << " is absent: compared Hokuyo only";
  for (const char* stem : {"Encoders", "Imu", "Kinect"}) {
    const std::string a = describe(out + "/" + stem + "7.npz");
    const std::string b = describe(real + "/ucsd-ece276a-pr2/" + stem + "20.npz");
    // Same keys, dtypes and ndim; the leading dimension (4 or 3 rows) matches for 2-d arrays.
    auto strip_1d_len = [](const std::string& s) {
      std::istringstream in(s);
      std::string line, res;
      while (std::getline(in, line)) {
        std::istringstream l(line);
        std::string k, dt, nd, n0;
        l >> k >> dt >> nd >> n0;
        res += k + " " + dt + " " + nd + " " + (nd == "2" ? n0 : "") + "\n";
      }
      return res;
    };
    EXPECT_EQ(strip_1d_len(a), strip_1d_len(b)) << stem;
  }
}

TEST(Simulator, SameSeedSameBytesAnyThreadCountOtherSeedOtherNoise) {
  const std::string a = generate("seed_a", -1, "", 1), b = generate("seed_b", -1, "", 3), c = generate("seed_c", 12345);
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const auto rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(fs::path(b) / rel)) << rel;
    EXPECT_TRUE(read_all(e.path()) == read_all(fs::path(b) / rel)) << rel << " differs between identical runs";
    ++files;
  }
  EXPECT_GT(files, 15u);
  for (const char* f : {"Hokuyo7.npz", "Encoders7.npz", "Imu7.npz"})
    EXPECT_FALSE(read_all(fs::path(a) / f) == read_all(fs::path(c) / f)) << f << " ignores --seed";
  EXPECT_EQ(io::Json::parse(read_all(fs::path(c) / "ground_truth/world.json"))["seed"], 12345);
}

// Back-projecting a rendered frame with the true pose puts floor pixels on
// the floor, and the published registration finds the floor's true colour.
TEST(Simulator, BackProjectedFloorLiesFlatWithTrueColours) {
  const std::string dir = test::temp_dir("backproject");
  test::write_file(dir + "/room.ini", test_worlds::room());
  const Scenario sc = load_scenario(dir + "/room.ini");
  const TrueMotion m = make_motion(sc);
  const FloorTexture tex = make_floor_texture(sc.world);
  const Scene scene(sc.world, &tex);
  const auto& k = sc.robot.kinect;
  const double t = 1.2;  // on the flat floor, facing along the room
  const auto body = m.pose3d(t);
  std::mt19937_64 rng(1);
  const auto disp = render_disparity(scene, k, body, sc.kinect, rng);
  const auto rgb = render_rgb(scene, k, body, sc.kinect);
  const auto cam = optical_pose(body, k);
  double sum_abs_z = 0;
  std::size_t floor_px = 0, same_point = 0, near_px = 0, near_texel = 0;
  for (int j = 0; j < k.height; j += 2) {
    for (int i = 0; i < k.width; i += 2) {
      const double d = disp.at(i, j);
      const double depth = kinect::KinectModel::depth_of_disparity(d);
      if (!(depth > 0) || d == kInvalidDisparity) continue;
      const auto p = k.back_project(i, j, depth);
      double x, y, z;
      cam.composePoint(p.x, p.y, p.z, x, y, z);
      // The true point this depth pixel sees; only floor pixels count.
      const auto ray = optical_pose(body, k).rotateVector({(i - k.cx) / k.fx, (j - k.cy) / k.fy, 1.0});
      const Hit hit = scene.cast({cam.x(), cam.y(), cam.z()}, {ray.x, ray.y, ray.z}, 10);
      if (hit.kind != HitKind::Floor) continue;
      ++floor_px;
      sum_abs_z += std::abs(z);
      // The consumer's lookup: registered pixel, rounded to nearest.
      const double dd = kinect::KinectModel::dd_of_disparity(d);
      const int c = static_cast<int>(std::lround(kinect::KinectModel::rgb_col(i, dd)));
      const int r = static_cast<int>(std::lround(kinect::KinectModel::rgb_row(j)));
      ASSERT_TRUE(c >= 0 && c < 640 && r >= 0 && r < 480);
      const std::uint8_t* px = rgb.at(c, r);
      const Rgb truth = tex.at(cam.x() + hit.t * ray.x, cam.y() + hit.t * ray.y);
      if (px[0] == truth.r && px[1] == truth.g && px[2] == truth.b) ++same_point;
      // Back-projected from the rounded disparity (a few mm off up close): mostly the same texel.
      if (depth < 1.5) {
        ++near_px;
        const Rgb bp = tex.at(x, y);
        if (px[0] == bp.r && px[1] == bp.g && px[2] == bp.b) ++near_texel;
      }
    }
  }
  ASSERT_GT(floor_px, 10000u);
  EXPECT_LT(sum_abs_z / floor_px, 0.01);
  // Several depth pixels share an RGB pixel (the registration scales by 0.9):
  // the nearest wins, so ~5% of lookups return a neighbouring point's colour.
  EXPECT_GT(static_cast<double>(same_point) / floor_px, 0.93) << same_point << " of " << floor_px;
  ASSERT_GT(near_px, 1000u);
  EXPECT_GT(static_cast<double>(near_texel) / near_px, 0.85) << near_texel << " of " << near_px;
}

TEST(Simulator, BadIniNamesFileSectionAndKey) {
  const std::string dir = test::temp_dir("badini");
  struct Case {
    std::string ini, expect;
  };
  const std::vector<Case> cases = {
      {test_worlds::room() + "\n[lidar]\nrange_noise = abc\n", "[lidar] range_noise: expected a number, got 'abc'"},
      {test_worlds::room() + "\n[lidar]\nrange_nosie = 0.1\n", "[lidar] range_nosie: unknown key"},
      {test_worlds::room() + "\n[lidr]\nx = 1\n", "unknown section [lidr]"},
      {test_worlds::room("[motion]\nwaypoints = 1 2 3\n"), "[motion] waypoints: expected at least two 'x y' pairs"},
      {test_worlds::room() + "\n[imu]\ngyro_noise = -1\n", "[imu] gyro_noise: must not be negative"},
  };
  for (const auto& c : cases) {
    test::write_file(dir + "/bad.ini", c.ini);
    try {
      load_scenario(dir + "/bad.ini");
      ADD_FAILURE() << "accepted: " << c.expect;
    } catch (const io::InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(dir + "/bad.ini: ", 0), 0u) << msg;
      EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
    }
  }
  // The program exits non-zero with the same message.
  test::write_file(dir + "/bad.ini", cases[0].ini);
  std::string text;
  EXPECT_EQ(test::run(std::string(SLAM_SIM_EXE) + " --ini " + dir + "/bad.ini --out " + dir + "/o", &text), 1);
  EXPECT_NE(text.find("range_noise: expected a number, got 'abc'"), std::string::npos) << text;
  EXPECT_NE(test::run(std::string(SLAM_SIM_EXE) + " --ini " + dir + "/missing.ini --out " + dir + "/o", &text), 0);
  EXPECT_NE(text.find("missing.ini: ini file not found"), std::string::npos) << text;
}

TEST(Simulator, ReplaysRealEncoderAndImuMotion) {
  const std::string real = test::data_dir();
  if (real.empty()) GTEST_SKIP() << "real data folder " << SLAM_DATA_DIR << " is absent";
  const std::string dir = test::temp_dir("replay");
  const std::string src = real + "/ucsd-ece276a-pr2/";
  test::write_file(dir + "/replay.ini", test_worlds::room("[motion]\nmode = replay\nencoders = " + src +
                                                          "Encoders20.npz\nimu = " + src + "Imu20.npz\n"));
  const Scenario sc = load_scenario(dir + "/replay.ini");
  const TrueMotion m = make_motion(sc);
  EXPECT_NEAR(m.duration(), 1298445398.17937 - 1298445274.541885 + 0.025, 0.05);
  // The encoder ticks the simulator emits reproduce the real travel.
  const auto enc = simulate_encoders(m, sc.encoders, sc.robot, sc.seed);
  const auto real_enc = io::NpzFile::read(src + "Encoders20.npz");
  std::size_t n = 0;
  const auto counts = real_enc.matrix("counts", 4, &n);
  double real_fr = 0, sim_fr = 0;
  for (std::size_t i = 0; i < n; ++i) real_fr += 0.5 * (counts[i] + counts[2 * n + i]);
  for (std::size_t i = 0; i < enc.t.size(); ++i) sim_fr += 0.5 * (enc.counts[i] + enc.counts[2 * enc.t.size() + i]);
  EXPECT_NEAR(sim_fr / real_fr, 1.0, 0.01);
}

TEST(Simulator, TeleportMovesTheTruthButNotTheOdometry) {
  const std::string dir = test::temp_dir("teleport");
  const std::string motion = R"(
[motion]
waypoints = 1.0 1.0  5.0 1.0  5.0 2.6  1.0 2.6
closed = false
laps = 1
start_pause = 0.5
end_pause = 0.5
teleport = 1 1.5 2.0 -90
)";
  test::write_file(dir + "/room.ini", test_worlds::room(motion));
  const Scenario sc = load_scenario(dir + "/room.ini");
  ASSERT_EQ(sc.motion.teleports.size(), 1u);
  const TrueMotion m = make_motion(sc);
  ASSERT_EQ(m.jumps().size(), 1u);
  const Jump& j = m.jumps()[0];
  EXPECT_NEAR(j.from.x(), 5.0, 0.2);  // reached waypoint 1 (5, 1)...
  EXPECT_NEAR(j.from.y(), 1.0, 0.2);
  EXPECT_NEAR(m.pose2d(j.t + 1e-6).x(), 1.5, 1e-6);  // ...and stood at (1.5, 2) facing -90 degrees
  EXPECT_NEAR(m.pose2d(j.t + 1e-6).y(), 2.0, 1e-6);
  EXPECT_NEAR(m.pose2d(j.t + 1e-6).phi(), -M_PI / 2, 1e-6);
  // The wheels do not turn across the jump.
  double r0, l0, r1, l1;
  m.wheel_travel(j.t - 1e-3, r0, l0);
  m.wheel_travel(j.t + 1e-3, r1, l1);
  EXPECT_LT(std::abs(r1 - r0) + std::abs(l1 - l0), 1e-3);
  // world.json lists it at its absolute stamp.
  simulate(sc, dir + "/out", {});
  const auto world = io::Json::parse(read_all(dir + "/out/ground_truth/world.json"));
  ASSERT_EQ(world["teleports"].size(), 1u) << world;
  EXPECT_NEAR(world["teleports"][0]["stamp"].get<double>(), sc.start_time + j.t, 1e-9) << world;
  // A waypoint index beyond the route is an error.
  test::write_file(dir + "/bad.ini", test_worlds::room(motion.substr(0, motion.find("teleport")) + "teleport = 9 1 1 0\n"));
  EXPECT_THROW(load_scenario(dir + "/bad.ini"), io::InputError);
}
