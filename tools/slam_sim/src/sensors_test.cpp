#include "slam/sim/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "slam/io/error.hpp"
#include "test_support.hpp"
#include "test_worlds.hpp"

using namespace slam;
using namespace slam::sim;

namespace {

Scenario scenario(const std::string& motion, const std::string& sensors = "") {
  const std::string dir = test::temp_dir("sim_sensors");
  test::write_file(dir + "/w.ini", test_worlds::room(motion, sensors));
  return load_scenario(dir + "/w.ini");
}

const char* kStill = R"(
[motion]
waypoints = 1.5 2.0  1.6 2.0
closed = false
start_pause = 20
end_pause = 0
)";

double mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

}  // namespace

TEST(Sensors, StampsIncreaseAndImuSpansLikeTheRealFiles) {
  const Scenario sc = scenario(kStill);
  const TrueMotion m = make_motion(sc);
  const auto enc = simulate_encoders(m, sc.encoders, sc.robot, sc.seed);
  const auto imu = simulate_imu(m, sc.imu, sc.seed);
  for (const auto* t : {&enc.t, &imu.t})
    for (std::size_t i = 1; i < t->size(); ++i) ASSERT_GT((*t)[i], (*t)[i - 1]);
  EXPECT_NEAR(imu.t.front() - enc.t.front(), 0.3, 0.02);
  EXPECT_NEAR(enc.t.back() - imu.t.back(), 2.0, 0.03);
  EXPECT_NEAR((enc.t.back() - enc.t.front()) / (enc.t.size() - 1), 0.025, 1e-4);
  EXPECT_NEAR((imu.t.back() - imu.t.front()) / (imu.t.size() - 1), 0.01, 1e-4);
}

TEST(Sensors, GyroNoiseAndGravityMatchSettings) {
  const Scenario sc = scenario(kStill, R"(
[imu]
gyro_noise = 0.02
gyro_bias = 0.01
gyro_bias_walk = 0
accel_noise = 0.03
accel_bias = 0
)");
  const TrueMotion m = make_motion(sc);
  const auto imu = simulate_imu(m, sc.imu, sc.seed);
  const std::size_t n = imu.t.size();
  // Standing still until ~t = 20 s: use the first 15 s.
  std::vector<double> wz, az;
  for (std::size_t i = 0; i < n && imu.t[i] < 15; ++i) {
    wz.push_back(imu.gyro[2 * n + i]);
    az.push_back(imu.accel[2 * n + i]);
  }
  ASSERT_GT(wz.size(), 1000u);
  EXPECT_NEAR(stddev(wz), 0.02, 0.02 * 0.06);
  EXPECT_NEAR(mean(wz), imu.gyro_bias0[2], 0.002);
  EXPECT_NEAR(stddev(az), 0.03, 0.03 * 0.06);
  EXPECT_NEAR(mean(az), 1.0, 0.003);  // z ~ +1 g at rest
}

TEST(Sensors, EncoderScaleAndTicksCarryTheRemainder) {
  const Scenario sc = scenario(R"(
[motion]
waypoints = 1.0 2.0  5.0 2.0
closed = false
)",
                               R"(
[encoders]
scale = 1.05 1 1 0.97
slip_std = 0
)");
  const TrueMotion m = make_motion(sc);
  const auto enc = simulate_encoders(m, sc.encoders, sc.robot, sc.seed);
  double right = 0, left = 0;
  m.wheel_travel(m.duration(), right, left);
  ASSERT_NEAR(right, 4.0, 0.1);
  const std::size_t n = enc.t.size();
  long long sum[4] = {0, 0, 0, 0};
  for (int w = 0; w < 4; ++w)
    for (std::size_t i = 0; i < n; ++i) sum[w] += enc.counts[w * n + i];
  const double tick = sc.robot.meters_per_tick;
  // Whole ticks of the cumulative travel: at most one tick short, never drifting.
  EXPECT_NEAR(sum[0] * tick, 1.05 * right, tick);
  EXPECT_NEAR(sum[1] * tick, 1.00 * left, tick);
  EXPECT_NEAR(sum[2] * tick, 1.00 * right, tick);
  EXPECT_NEAR(sum[3] * tick, 0.97 * left, tick);
  int max_count = 0;
  for (auto c : enc.counts) max_count = std::max<int>(max_count, c);
  EXPECT_LE(max_count, 16);  // 0.9 m/s * 25 ms / 2.2 mm ~ 10 ticks (+ scale, jitter up to 4.5 ms)
  EXPECT_GE(max_count, 8);
}

TEST(Sensors, RangeNoiseAndDropoutsMatchSettings) {
  auto run = [](double noise, double dropout) {
    const Scenario sc = scenario(kStill, "\n[lidar]\nrange_noise = " + std::to_string(noise) +
                                             "\ndropout = " + std::to_string(dropout) + "\n");
    const TrueMotion m = make_motion(sc);
    const FloorTexture tex = make_floor_texture(sc.world);
    const Scene scene(sc.world, &tex);
    LidarOptions o = sc.lidar;
    o.clock.end_early = m.duration() - 3;  // 3 s of scans is plenty
    return simulate_lidar(scene, m, o, sc.robot, sc.seed);
  };
  const LidarData exact = run(0, 0.01), noisy = run(0.025, 0.01);
  ASSERT_EQ(exact.ranges.size(), noisy.ranges.size());
  ASSERT_GT(exact.t.size(), 100u);
  std::vector<double> diff;
  std::size_t dropped = 0, valid = 0;
  for (std::size_t i = 0; i < exact.ranges.size(); ++i) {
    if (exact.ranges[i] == 0) {
      ++dropped;
      EXPECT_EQ(noisy.ranges[i], 0.0f);  // same dropouts: noise is drawn for every beam
      continue;
    }
    if (exact.ranges[i] >= 30) continue;
    ++valid;
    diff.push_back(noisy.ranges[i] - exact.ranges[i]);
  }
  EXPECT_NEAR(stddev(diff), 0.025, 0.025 * 0.03);
  EXPECT_NEAR(mean(diff), 0.0, 0.001);
  EXPECT_NEAR(static_cast<double>(dropped) / exact.ranges.size(), 0.01, 0.002);
  EXPECT_GT(valid, exact.ranges.size() * 9 / 10);  // closed room: almost every beam returns
}

TEST(Sensors, StreamsAreIndependent) {
  const Scenario a = scenario(kStill, "\n[lidar]\nrange_noise = 0.01\n");
  const Scenario b = scenario(kStill, "\n[lidar]\nrange_noise = 0.03\n");
  const TrueMotion ma = make_motion(a), mb = make_motion(b);
  EXPECT_EQ(simulate_imu(ma, a.imu, a.seed).gyro, simulate_imu(mb, b.imu, b.seed).gyro);
  EXPECT_EQ(simulate_encoders(ma, a.encoders, a.robot, a.seed).counts,
            simulate_encoders(mb, b.encoders, b.robot, b.seed).counts);
  EXPECT_NE(stream_seed(1, "lidar"), stream_seed(1, "imu"));
  EXPECT_NE(stream_seed(1, "lidar"), stream_seed(2, "lidar"));
}
