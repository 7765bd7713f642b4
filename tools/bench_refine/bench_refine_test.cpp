// bench_refine end to end: it loads the log as slam_app does (pipeline::load_recording), so an
// impossible odometry jump is taken as no motion and warned about, as in slam_app.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "slam/io/tum.hpp"
#include "test_support.hpp"

namespace {

// A corridor 2 m wide seen from poses 0.1 m apart along x; scan 10 books a 50 m jump.
std::string corridor_log() {
  std::string log;
  for (int i = 0; i < 20; ++i) {
    const double x = 0.1 * i + (i >= 10 ? 50.0 : 0.0);
    std::string ranges;
    for (int b = 0; b < 181; ++b) {
      const double a = (b - 90) * M_PI / 180;
      const double s = std::abs(std::sin(a));
      const double r = s > 1e-3 ? std::min(1.0 / s, 8.0) : 8.0;
      char v[16];
      std::snprintf(v, sizeof v, " %.3f", r);
      ranges += v;
    }
    char tail[160];
    std::snprintf(tail, sizeof tail, " %.3f 0 0 %.3f 0 0 %.2f host %.2f\n", x, x, 10.0 + 0.5 * i, 10.0 + 0.5 * i);
    log += "FLASER 181" + ranges + tail;
  }
  return log;
}

}  // namespace

TEST(BenchRefine, LoadsTheLogAsSlamAppDoes) {
  const auto dir = slam::test::temp_dir("bench_refine");
  slam::test::write_file(dir + "/c.log", corridor_log());
  std::string out;
  const std::string exe = BENCH_REFINE_EXE;
  ASSERT_EQ(slam::test::run(exe + " --log " + dir + "/c.log --odom flaser --out " + dir + "/r.tum --init-out " + dir +
                                "/o.tum 2>&1",
                            &out),
            0)
      << out;
  EXPECT_NE(out.find("faster than [odometry] max_speed"), std::string::npos) << out;
  const auto odo = slam::io::read_tum(dir + "/o.tum");
  ASSERT_EQ(odo.size(), 20u);
  EXPECT_LT(odo.back().pose.x(), 5.0) << "the 50 m jump is taken as no motion";
  EXPECT_EQ(slam::io::read_tum(dir + "/r.tum").size(), 20u);
  EXPECT_EQ(slam::test::run(exe + " --log x --out y --odom gps 2>&1", &out), 2);
  EXPECT_NE(out.find("--odom"), std::string::npos) << out;
  EXPECT_EQ(slam::test::run(exe + " --help", &out), 0);
  EXPECT_NE(out.find("--set"), std::string::npos) << out;
}
