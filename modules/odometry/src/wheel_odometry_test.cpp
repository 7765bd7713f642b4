#include "slam/odometry/wheel_odometry.hpp"

#include <gtest/gtest.h>
#include <mrpt/math/wrap2pi.h>

#include <cmath>
#include <filesystem>

#include "slam/io/ece276a.hpp"
#include "slam/io/error.hpp"
#include "test_support.hpp"

using namespace slam;

namespace {

io::SensorLog synthetic_log(double v, double w, double seconds, double imu_late, double imu_early) {
  io::SensorLog log;
  const double dt = 0.025, tick = 0.0022, track = 0.476;
  double right = 0, left = 0;  // exact travel in ticks; counts carry the rounding
  int right_ticks = 0, left_ticks = 0;
  for (double t = dt; t <= seconds + 1e-9; t += dt) {
    right += (v + w * track / 2) * dt / tick;
    left += (v - w * track / 2) * dt / tick;
    io::EncoderSample e;
    e.t = 100 + t;
    e.fr = e.rr = static_cast<int>(std::lround(right)) - right_ticks;
    e.fl = e.rl = static_cast<int>(std::lround(left)) - left_ticks;
    right_ticks += e.fr;
    left_ticks += e.fl;
    log.encoders.push_back(e);
  }
  for (double t = imu_late; t <= seconds - imu_early; t += 0.01) {
    auto m = mrpt::obs::CObservationIMU::Create();
    m->timestamp = io::from_seconds(100 + t);
    m->set(mrpt::obs::IMU_WZ, w);
    log.imu.push_back(m);
  }
  return log;
}

}  // namespace

TEST(WheelOdometry, LowpassKeepsConstantsAndDampsNoise) {
  std::vector<double> t, x, noisy;
  for (int i = 0; i < 1000; ++i) {
    t.push_back(i * 0.01);
    x.push_back(2.0);
    noisy.push_back(i % 2 ? 1.0 : -1.0);  // 50 Hz square wave
  }
  for (double v : odometry::lowpass(t, x, 10)) EXPECT_NEAR(v, 2.0, 1e-9);
  const auto y = odometry::lowpass(t, noisy, 10);
  for (std::size_t i = 100; i < 900; ++i) EXPECT_LT(std::abs(y[i]), 0.05);
}

TEST(WheelOdometry, CircleFromEncodersAndImuWithImuGaps) {
  const double v = 0.5, w = 0.4;
  const auto log = synthetic_log(v, w, 10.0, 0.3, 2.0);
  odometry::MotionStats stats;
  odometry::OdometryOptions o;
  const auto steps = odometry::motion_steps(log, o, &stats);
  const std::size_t fallback = stats.imu_fallback_steps;
  ASSERT_EQ(steps.size(), log.encoders.size());
  EXPECT_GT(fallback, 80u);  // ~0.3 s at the start and ~2 s at the end
  EXPECT_LT(fallback, 100u);
  EXPECT_NEAR(odometry::path_length(steps), v * 10.0, 0.01);
  const auto path = odometry::dead_reckoning(steps);
  // A circle of radius v/w traversed for 10 s.
  const double R = v / w, th = w * 10.0;
  EXPECT_NEAR(path.back().pose.x(), R * std::sin(th), 0.02);
  EXPECT_NEAR(path.back().pose.y(), R * (1 - std::cos(th)), 0.02);
  EXPECT_NEAR(mrpt::math::wrapToPi(path.back().pose.phi() - th), 0.0, 0.01);
}

TEST(WheelOdometry, InterpolatesOnShortestArc) {
  std::vector<odometry::TimedPose> tr = {{0.0, {0, 0, 3.0}}, {1.0, {1, 2, -3.0}}};
  const auto p = odometry::interpolate(tr, 0.5);
  EXPECT_NEAR(p.x(), 0.5, 1e-12);
  EXPECT_NEAR(p.y(), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(p.phi()), M_PI, 1e-9);
  EXPECT_EQ(odometry::interpolate(tr, -5).x(), 0.0);
  EXPECT_EQ(odometry::interpolate(tr, 5).y(), 2.0);
}

class RealDeadReckoning : public ::testing::TestWithParam<int> {};

TEST_P(RealDeadReckoning, MatchesIndependentComputation) {
  const std::string data = test::data_dir();
  if (data.empty()) GTEST_SKIP() << "real data folder " << SLAM_DATA_DIR << " is absent";
  io::Ece276aOptions lo;
  lo.folder = data + "/ucsd-ece276a-pr2";
  lo.dataset = GetParam();
  lo.lidar = false;
  const auto log = io::load_ece276a(lo);
  odometry::OdometryOptions o;
  o.imu_cutoff_hz = 0;  // the independent computation below does not filter
  const auto steps = odometry::motion_steps(log, o);
  if (GetParam() == 20) {
    // 95.86 m of net travel; wheel jitter backwards adds 0.018 m of path.
    EXPECT_NEAR(odometry::path_length(steps), 95.86, 0.02);
  }
  const auto path = odometry::dead_reckoning(steps);

  // Independent: Euler-integrate the yaw from the raw IMU samples (trapezoid),
  // then step with midpoint headings; the wheels' yaw rate outside the IMU span.
  std::vector<double> it, iw;
  for (const auto& m : log.imu) {
    it.push_back(io::to_seconds(m->timestamp));
    iw.push_back(m->get(mrpt::obs::IMU_WZ));
  }
  double x = 0, y = 0, th = 0, prev = log.encoders[0].t - (log.encoders[1].t - log.encoders[0].t);
  std::size_t k = 0;
  for (const auto& e : log.encoders) {
    const double d = 0.0022 * (e.fr + e.rr + e.fl + e.rl) / 4.0;
    double dth;
    if (prev >= it.front() && e.t <= it.back()) {
      // Fine sampling of the linear interpolant of the gyro.
      dth = 0;
      const int n = 50;
      for (int s = 0; s < n; ++s) {
        const double tm = prev + (s + 0.5) * (e.t - prev) / n;
        while (k + 1 < it.size() && it[k + 1] < tm) ++k;
        const double f = (tm - it[k]) / (it[k + 1] - it[k]);
        dth += (iw[k] + f * (iw[k + 1] - iw[k])) * (e.t - prev) / n;
      }
    } else {
      dth = 0.0022 * ((e.fr + e.rr) - (e.fl + e.rl)) / 2.0 / o.track_width;
    }
    x += d * std::cos(th + dth / 2);
    y += d * std::sin(th + dth / 2);
    th += dth;
    prev = e.t;
  }
  const auto& end = path.back().pose;
  // sinc(w tau / 2) differs from 1 by < 1e-4 at these rates.
  EXPECT_NEAR(end.x(), x, 0.02);
  EXPECT_NEAR(end.y(), y, 0.02);
  EXPECT_NEAR(mrpt::math::wrapToPi(end.phi() - th), 0.0, 1e-3);
  std::cout << "set " << GetParam() << " dead-reckoning end pose " << end << "\n";
}

INSTANTIATE_TEST_SUITE_P(Sets, RealDeadReckoning, ::testing::Values(20, 21));

TEST(WheelOdometry, RepairsIncrementsThatLostTheReverseSign) {
  // Driving backwards along -x at 0.5 m/s, reported by an integrator that lost the
  // sign: the poses advance along +x while the velocity says -0.5 m/s.
  io::SensorLog log;
  for (int i = 0; i < 5; ++i) {
    auto o = mrpt::obs::CObservationOdometry::Create();
    o->timestamp = io::from_seconds(10.0 + i);
    o->odometry = mrpt::poses::CPose2D(0.5 * i, 0, 0);
    o->hasVelocities = true;
    o->velocityLocal = mrpt::math::TTwist2D(i == 0 ? 0.0 : -0.5, 0, 0);
    log.odometry.push_back(o);
  }
  std::size_t repaired = 0;
  const auto fixed = odometry::from_odometry_observations(log, true, &repaired);
  EXPECT_EQ(repaired, 4u);
  EXPECT_NEAR(fixed.back().pose.x(), -2.0, 1e-12);
  // Off, or with a velocity that agrees with the motion, nothing changes.
  EXPECT_NEAR(odometry::from_odometry_observations(log).back().pose.x(), 2.0, 1e-12);
  for (auto& o : log.odometry) o->velocityLocal.vx = 0.5;
  EXPECT_NEAR(odometry::from_odometry_observations(log, true, &repaired).back().pose.x(), 2.0, 1e-12);
  EXPECT_EQ(repaired, 0u);
}

TEST(WheelOdometry, ImpossibleIncrementsKeepThePreviousSpeeds) {
  const double v = 0.5, w = 0.0;
  auto log = synthetic_log(v, w, 10.0, 0.0, 0.0);
  log.encoders[200].fr = 1 << 30;  // a million ticks in 25 ms
  log.encoders[300].rl = -(1 << 22);
  odometry::OdometryOptions o;
  odometry::MotionStats stats;
  const auto steps = odometry::motion_steps(log, o, &stats);
  EXPECT_EQ(stats.clipped_steps, 2u);
  EXPECT_GT(stats.max_clipped_speed, 1e6);
  EXPECT_DOUBLE_EQ(stats.first_clipped_t, log.encoders[200].t);
  EXPECT_NEAR(odometry::path_length(steps), v * 10.0, 0.01);  // as if the samples were whole
  std::vector<std::string> warnings;
  odometry::check_motion(stats, steps.size(), o, "/data/Encoders20.npz", warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("Encoders20.npz: 2 of 400 encoder intervals imply a wheel speed above [odometry] "
                             "max_speed = 10 m/s"),
            std::string::npos)
      << warnings[0];
  // Wrong units everywhere: an error, not a run on made-up speeds.
  o.meters_per_tick = 2.2;
  odometry::motion_steps(log, o, &stats);
  EXPECT_EQ(stats.clipped_steps, 400u);
  try {
    odometry::check_motion(stats, 400, o, "/data/Encoders20.npz", warnings);
    FAIL() << "no error for 400 impossible intervals";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/data/Encoders20.npz: 400 of 400"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("meters_per_tick = 2.2 is wrong"), std::string::npos) << e.what();
  }
}

TEST(WheelOdometry, LimitSpeedDropsJumpsAndReintegrates) {
  std::vector<odometry::TimedPose> tr;
  for (int i = 0; i <= 10; ++i) tr.push_back({0.1 * i, {0.05 * i, 0.0, 0.0}});
  for (int i = 6; i <= 10; ++i) tr[i].pose.x_incr(1e6);  // an odometry reset (or corruption) at 6
  double fastest = 0;
  EXPECT_EQ(odometry::limit_speed(tr, 10.0, &fastest), 1u);
  EXPECT_GT(fastest, 1e6);
  EXPECT_NEAR(tr[6].pose.x(), 0.25, 1e-9);  // the jump became no motion
  EXPECT_NEAR(tr[10].pose.x(), 0.45, 1e-9);  // the steps after it kept their motion
  // Nothing too fast: every pose stays bit for bit (the filter is chaotic:
  // a rounding difference in its input changes the whole run).
  std::vector<odometry::TimedPose> calm;
  for (int i = 0; i <= 50; ++i) calm.push_back({0.1 * i, {std::sqrt(0.03 * i), std::cbrt(0.07 * i), 0.01 * i}});
  const auto copy = calm;
  EXPECT_EQ(odometry::limit_speed(calm, 10.0), 0u);
  for (std::size_t i = 0; i < calm.size(); ++i) {
    EXPECT_EQ(calm[i].pose.x(), copy[i].pose.x());
    EXPECT_EQ(calm[i].pose.y(), copy[i].pose.y());
    EXPECT_EQ(calm[i].pose.phi(), copy[i].pose.phi());
  }
  // Equal stamps cannot judge a speed: nothing changes.
  std::vector<odometry::TimedPose> same = {{5.0, {0, 0, 0}}, {5.0, {100, 0, 0}}, {5.0, {200, 0, 0}}};
  EXPECT_EQ(odometry::limit_speed(same, 10.0), 0u);
  EXPECT_EQ(same[2].pose.x(), 200.0);
}
