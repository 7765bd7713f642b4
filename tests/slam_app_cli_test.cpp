// End-to-end checks of the slam_app command line: help, options, errors,
// outputs. They run the real binary.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "slam/io/npz.hpp"
#include "slam/io/tum.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using slam::io::NpyArray;

namespace {

const std::string app = std::string(SLAM_BINARY_DIR) + "/apps/slam_app/slam_app";

int run_app(const std::string& args, std::string* out) { return slam::test::run(app + " " + args, out); }

// A 4 s encoder + IMU set driving a gentle arc.
std::string make_dataset(const std::string& dir) {
  std::vector<std::int16_t> counts;
  std::vector<double> t, wt, w(3 * 400, 0.0), a(3 * 400, 0.0);
  const int n = 160;
  counts.resize(4 * n);
  for (int i = 0; i < n; ++i) {
    t.push_back(1000.0 + 0.025 * (i + 1));
    counts[0 * n + i] = 6;
    counts[1 * n + i] = 5;
    counts[2 * n + i] = 6;
    counts[3 * n + i] = 5;
  }
  for (int i = 0; i < 400; ++i) {
    wt.push_back(1000.0 + 0.01 * i);
    w[2 * 400 + i] = 0.1;
    a[2 * 400 + i] = 1.0;
  }
  slam::io::write_npz(dir + "/Encoders5.npz",
                      {{"counts", NpyArray::from_int16(counts, {4, std::size_t(n)})},
                       {"time_stamps", NpyArray::from_double(t, {t.size()})}},
                      true);
  slam::io::write_npz(dir + "/Imu5.npz",
                      {{"angular_velocity", NpyArray::from_double(w, {3, 400})},
                       {"linear_acceleration", NpyArray::from_double(a, {3, 400})},
                       {"time_stamps", NpyArray::from_double(wt, {wt.size()})}},
                      true);
  const std::string ini = dir + "/run.ini";
  slam::test::write_file(ini, "[input]\nformat = ece276a\npath = .\ndataset = 5\nuse_lidar = false\n");
  return ini;
}

}  // namespace

TEST(SlamAppCli, HelpListsSectionsAndKeys) {
  std::string out;
  ASSERT_EQ(run_app("--help", &out), 0) << out;
  for (const char* s : {"[input]", "format = ece276a", "path = (required)", "[odometry]", "imu_cutoff_hz = 10"})
    EXPECT_NE(out.find(s), std::string::npos) << s;
}

TEST(SlamAppCli, DeadReckoningRunWritesOutputsAtomically) {
  const auto dir = slam::test::temp_dir("cli");
  const auto ini = make_dataset(dir);
  std::string out;
  ASSERT_EQ(run_app("--ini " + ini + " --out " + dir + "/out --quiet", &out), 0) << out;
  for (const char* f : {"trajectory.tum", "dead_reckoning.tum", "summary.json", "path.png"})
    EXPECT_TRUE(fs::exists(dir + "/out/" + f)) << f;
  for (const auto& e : fs::directory_iterator(dir + "/out"))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  const auto tr = slam::io::read_tum(dir + "/out/trajectory.tum");
  ASSERT_EQ(tr.size(), 161u);  // the start pose plus one per encoder stamp
  // 5.5 ticks * 0.0022 m per 25 ms = 0.484 m/s for 4 s.
  double len = 0;
  for (std::size_t i = 1; i < tr.size(); ++i) len += tr[i].pose.distanceTo(tr[i - 1].pose);
  EXPECT_NEAR(len, 160 * 5.5 * 0.0022, 1e-3);
  EXPECT_NEAR(tr.back().pose.yaw(), 0.1 * 4.0, 0.01);
  std::ifstream js(dir + "/out/summary.json");
  const std::string summary((std::istreambuf_iterator<char>(js)), {});
  EXPECT_NE(summary.find("\"encoder_samples\":160"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"peak_rss_mib\""), std::string::npos);
}

TEST(SlamAppCli, SetOverridesAndRelativePaths) {
  const auto dir = slam::test::temp_dir("cli");
  const auto ini = make_dataset(dir);
  std::string out;
  // The ini's relative path resolves against the ini's folder, not the working directory.
  ASSERT_EQ(slam::test::run("cd / && " + app + " --ini " + ini + " --out " + dir + "/o1 --quiet", &out), 0) << out;
  // --set wins over the ini; a --set path resolves against the working directory.
  ASSERT_NE(slam::test::run("cd / && " + app + " --ini " + ini + " --set input.path=nowhere --out " + dir + "/o2", &out),
            0);
  EXPECT_NE(out.find("/nowhere"), std::string::npos) << out;
  ASSERT_EQ(run_app("--ini " + ini + " --set input.use_imu=false --out " + dir + "/o3 --quiet", &out), 0) << out;
  // Without the IMU, the yaw comes from the wheels: 1 tick difference per 25 ms over 0.476 m.
  const auto tr = slam::io::read_tum(dir + "/o3/trajectory.tum");
  EXPECT_NEAR(tr.back().pose.yaw(), 160 * 0.0022 / 0.476, 0.01);
}

TEST(SlamAppCli, BadInputsFailWithMessages) {
  const auto dir = slam::test::temp_dir("cli");
  const auto ini = make_dataset(dir);
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"", "--ini is required"},
      {"--ini " + dir + "/missing.ini", "missing.ini: ini file not found"},
      {"--ini " + ini + " --set input.bogus=1", "--set input.bogus: unknown key"},
      {"--ini " + ini + " --set input.dataset=6", "Encoders6.npz: file not found"},
      {"--ini " + ini + " --set input.dataset=x", "--set input.dataset: expected an integer, got 'x'"},
      {"--ini " + ini + " --set slam.particles=", "--set slam.particles=: empty value (leave the --set out to keep "
                                                  "the default 100)"},
      {"--ini " + dir, dir + ": is a directory, not an ini file"},
      {"--ini " + ini + " --set nodot", "--set expects SECTION.KEY=VALUE"},
      {"--ini " + ini + " --frobnicate", "The following argument was not expected: --frobnicate"},
      {"--ini " + ini + " --set input.use_lidar=true", "Hokuyo5.npz: file not found"},
  };
  for (const auto& c : cases) {
    std::string out;
    EXPECT_NE(run_app(c.args + " --out " + dir + "/bad", &out), 0) << c.args;
    EXPECT_NE(out.find(c.expect), std::string::npos) << c.args << "\n" << out;
  }
  EXPECT_FALSE(fs::exists(dir + "/bad/trajectory.tum"));
}

TEST(SlamAppCli, ReferenceIniIsCurrent) {
  std::string out;
  ASSERT_EQ(slam::test::run(app + " --help-ini 2>/dev/null", &out), 0);
  std::ifstream f(std::string(SLAM_SOURCE_DIR) + "/config/reference.ini");
  const std::string ref((std::istreambuf_iterator<char>(f)), {});
  EXPECT_EQ(ref, out) << "config/reference.ini is stale: regenerate it with "
                         "`build/apps/slam_app/slam_app --help-ini > config/reference.ini`";
}

TEST(SlamAppCli, CarmenLogUsesOdomLinesAtScanStamps) {
  const auto dir = slam::test::temp_dir("cli");
  // Two ODOM reports 1 s apart and a scan half-way: its odometry is interpolated,
  // not the (lagging) pose stored in the FLASER line.
  std::string ranges;
  for (int i = 0; i < 5; ++i) ranges += " 2.0";
  slam::test::write_file(dir + "/tiny.log",
                         "ODOM 0 0 0 0 0 0 10.0 host 10.0\n"
                         "FLASER 5" + ranges + " 0 0 0 0 0 0 10.0 host 10.0\n"
                         "ODOM 1 0 0 0 0 0 11.0 host 11.0\n"
                         "FLASER 5" + ranges + " 0 0 0 0 0 0 10.5 host 10.5\n");
  std::string out;
  const std::string ini = std::string(SLAM_SOURCE_DIR) + "/config/carmen.ini";
  ASSERT_EQ(run_app("--ini " + ini + " --set input.path=" + dir + "/tiny.log --out " + dir + "/o --quiet", &out), 0)
      << out;
  const auto tr = slam::io::read_tum(dir + "/o/dead_reckoning.tum");
  ASSERT_EQ(tr.size(), 2u);
  EXPECT_NEAR(tr[1].pose.x(), 0.5, 1e-9);
  ASSERT_EQ(run_app("--ini " + ini + " --set input.path=" + dir + "/tiny.log --set carmen.odometry=laser --out " + dir +
                        "/l --quiet",
                    &out),
            0)
      << out;
  EXPECT_NEAR(slam::io::read_tum(dir + "/l/dead_reckoning.tum")[1].pose.x(), 0.0, 1e-9);
  // The optional pose-graph stage keeps the filter's trajectory beside the refined one.
  ASSERT_EQ(run_app("--ini " + ini + " --set input.path=" + dir + "/tiny.log --set refine.enabled=true --out " + dir +
                        "/r --quiet",
                    &out),
            0)
      << out;
  EXPECT_EQ(slam::io::read_tum(dir + "/r/trajectory_filter.tum").size(), 2u);
  EXPECT_EQ(slam::io::read_tum(dir + "/r/trajectory.tum").size(), 2u);
  slam::test::write_file(dir + "/bad.log", "FLASER 5 1 2 3\n");
  EXPECT_NE(run_app("--ini " + ini + " --set input.path=" + dir + "/bad.log --out " + dir + "/b", &out), 0);
  EXPECT_NE(out.find("bad.log: line 1"), std::string::npos) << out;
}

TEST(SlamAppCli, SuspectMapWarnsAndStrictExitsThree) {
  const auto dir = slam::test::temp_dir("cli");
  std::string ranges;
  for (int i = 0; i < 5; ++i) ranges += " 2.0";
  slam::test::write_file(dir + "/tiny.log",
                         "ODOM 0 0 0 0 0 0 10.0 host 10.0\n"
                         "FLASER 5" + ranges + " 0 0 0 0 0 0 10.0 host 10.0\n"
                         "ODOM 1 0 0 0 0 0 11.0 host 11.0\n"
                         "FLASER 5" + ranges + " 0 0 0 0 0 0 10.5 host 10.5\n");
  const std::string base = "--ini " + std::string(SLAM_SOURCE_DIR) + "/config/carmen.ini --set input.path=" + dir +
                           "/tiny.log --quiet --out " + dir;
  std::string out;
  // A consistent map: exit 0, the check in summary.json, no warning.
  ASSERT_EQ(run_app(base + "/ok", &out), 0) << out;
  EXPECT_EQ(out.find("suspect"), std::string::npos) << out;
  std::ifstream ok_js(dir + "/ok/summary.json");
  const std::string ok((std::istreambuf_iterator<char>(ok_js)), {});
  EXPECT_NE(ok.find("\"consistency\":{\"kept\":\"refined\",\"suspect\":false"), std::string::npos) << ok;
  // Any map fails a limit below zero: the warning prints even with --quiet,
  // the outputs are written, and --strict (or [check] strict) makes it exit 3.
  const std::string fail = " --set check.max_excess=-1";
  ASSERT_EQ(run_app(base + "/warn" + fail, &out), 0) << out;
  EXPECT_NE(out.find("warning: map: suspect"), std::string::npos) << out;
  EXPECT_EQ(run_app(base + "/strict --strict" + fail, &out), 3) << out;
  EXPECT_NE(out.find("exit code 3"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir + "/strict/trajectory.tum"));
  std::ifstream js(dir + "/strict/summary.json");
  const std::string summary((std::istreambuf_iterator<char>(js)), {});
  EXPECT_NE(summary.find("\"suspect\":true"), std::string::npos) << summary;
  EXPECT_NE(summary.find("map: suspect"), std::string::npos) << "the warning is in summary.json's warnings";
  EXPECT_EQ(run_app(base + "/ini" + fail + " --set check.strict=true", &out), 3) << out;
}
