#include "slam/sim/sensors.hpp"

#include <mrpt/math/CMatrixFixed.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "slam/parallel/parallel.hpp"

namespace slam::sim {
namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double clipped_gauss(std::mt19937_64& rng, double clip) {
  std::normal_distribution<double> N(0, 1);
  return std::clamp(N(rng), -clip, clip);
}

}  // namespace

std::uint64_t stream_seed(std::uint64_t seed, const std::string& stream) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the stream name
  for (const char c : stream) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return splitmix(splitmix(seed) ^ h);
}

Rigid to_rigid(const mrpt::poses::CPose3D& p) {
  Rigid r;
  const auto& m = p.getRotationMatrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.r[i * 3 + j] = m(i, j);
  r.t = {p.x(), p.y(), p.z()};
  return r;
}

std::vector<double> make_stamps(const ClockOptions& c, double duration, std::mt19937_64& rng) {
  std::vector<double> t;
  const double period = 1.0 / c.rate, end = duration - c.end_early;
  for (long k = 0;; ++k) {
    const double nominal = c.start_delay + (k + 0.5) * period;
    if (nominal > end) break;
    const double s = nominal + c.jitter * clipped_gauss(rng, 1.5);
    if (s >= 0 && s <= duration) t.push_back(s);
  }
  return t;
}

EncoderData simulate_encoders(const TrueMotion& motion, const EncoderOptions& o, const RobotOptions& robot,
                              std::uint64_t seed) {
  std::mt19937_64 clock_rng(stream_seed(seed, "encoders/clock")), rng(stream_seed(seed, "encoders"));
  std::normal_distribution<double> N(0, 1);
  EncoderData e;
  e.t = make_stamps(o.clock, motion.duration(), clock_rng);
  for (int w = 0; w < 4; ++w) e.scale[w] = o.scale[w] * (1 + o.scale_std * N(rng));
  const std::size_t n = e.t.size();
  e.counts.assign(4 * n, 0);
  double measured[4] = {0, 0, 0, 0};
  long long ticks[4] = {0, 0, 0, 0};
  double prev_r = 0, prev_l = 0;
  motion.wheel_travel(n ? e.t[0] - 1.0 / o.clock.rate : 0.0, prev_r, prev_l);
  for (std::size_t i = 0; i < n; ++i) {
    double r = 0, l = 0;
    motion.wheel_travel(e.t[i], r, l);
    const double travel[4] = {r - prev_r, l - prev_l, r - prev_r, l - prev_l};  // FR FL RR RL
    prev_r = r;
    prev_l = l;
    for (int w = 0; w < 4; ++w) {
      measured[w] += travel[w] * e.scale[w] * (1 + o.slip_std * N(rng));
      // An encoder reports whole ticks of its position; the remainder carries over.
      const long long now = static_cast<long long>(std::floor(measured[w] / robot.meters_per_tick + 1e-9));
      const long long c = std::clamp<long long>(now - ticks[w], std::numeric_limits<std::int16_t>::min(),
                                                std::numeric_limits<std::int16_t>::max());
      ticks[w] += c;
      e.counts[w * n + i] = static_cast<std::int16_t>(c);
    }
  }
  return e;
}

ImuData simulate_imu(const TrueMotion& motion, const ImuOptions& o, std::uint64_t seed) {
  std::mt19937_64 clock_rng(stream_seed(seed, "imu/clock")), rng(stream_seed(seed, "imu"));
  std::normal_distribution<double> N(0, 1);
  constexpr double g = 9.80665, h = 0.01;  // h: finite-difference half-window (smooths ramp kinks like a suspension)
  ImuData d;
  d.t = make_stamps(o.clock, motion.duration(), clock_rng);
  const std::size_t m = d.t.size();
  d.gyro.assign(3 * m, 0);
  d.accel.assign(3 * m, 0);
  double bias[3];
  for (int k = 0; k < 3; ++k) d.gyro_bias0[k] = bias[k] = o.gyro_bias * N(rng);
  for (int k = 0; k < 3; ++k) d.accel_bias[k] = o.accel_bias * N(rng);
  double prev_t = m ? d.t[0] : 0;
  for (std::size_t i = 0; i < m; ++i) {
    const double t = d.t[i];
    const auto pm = motion.pose3d(t - h), p0 = motion.pose3d(t), pp = motion.pose3d(t + h);
    // Body rates from the relative rotation over +-h (small-angle vee map).
    const auto rel = (pp - pm).getRotationMatrix();
    const double w[3] = {(rel(2, 1) - rel(1, 2)) / (4 * h), (rel(0, 2) - rel(2, 0)) / (4 * h),
                         (rel(1, 0) - rel(0, 1)) / (4 * h)};
    // Specific force: R^T (a + g z), in g.
    const double a[3] = {(pp.x() - 2 * p0.x() + pm.x()) / (h * h), (pp.y() - 2 * p0.y() + pm.y()) / (h * h),
                         (pp.z() - 2 * p0.z() + pm.z()) / (h * h) + g};
    const auto& R = p0.getRotationMatrix();
    const double dt = t - prev_t;
    prev_t = t;
    for (int k = 0; k < 3; ++k) {
      bias[k] += o.gyro_bias_walk * std::sqrt(std::max(dt, 0.0)) * N(rng);
      d.gyro[k * m + i] = w[k] + bias[k] + o.gyro_noise * N(rng);
      const double f = R(0, k) * a[0] + R(1, k) * a[1] + R(2, k) * a[2];
      d.accel[k * m + i] = f / g + d.accel_bias[k] + o.accel_noise * N(rng);
    }
  }
  return d;
}

mrpt::poses::CPose3D lidar_pose(const TrueMotion& motion, const RobotOptions& robot, double t) {
  return motion.pose3d(t) + mrpt::poses::CPose3D(robot.lidar_x, robot.lidar_y, robot.lidar_z, 0, 0, 0);
}

LidarData simulate_lidar(const Scene& scene, const TrueMotion& motion, const LidarOptions& o,
                         const RobotOptions& robot, std::uint64_t seed) {
  std::mt19937_64 clock_rng(stream_seed(seed, "lidar/clock"));
  LidarData d;
  d.t = make_stamps(o.clock, motion.duration(), clock_rng);
  const std::size_t k = d.t.size();
  d.ranges.assign(static_cast<std::size_t>(o.beams) * k, 0.0f);
  std::vector<V3> dirs(o.beams);
  for (int b = 0; b < o.beams; ++b) {
    const double a = o.angle_min + b * o.increment;
    dirs[b] = {std::cos(a), std::sin(a), 0};
  }
  const std::uint64_t base = stream_seed(seed, "lidar");
  parallel::for_each(k, [&](std::size_t j) {
    // One generator per scan: the same draws whatever the thread count, and
    // every beam draws the same numbers whatever the settings.
    std::mt19937_64 rng(splitmix(base ^ splitmix(j)));
    std::uniform_real_distribution<double> U(0, 1);
    std::normal_distribution<double> N(0, 1);
    const Rigid pose = to_rigid(lidar_pose(motion, robot, d.t[j]));
    for (int b = 0; b < o.beams; ++b) {
      const double u = U(rng), n = N(rng);
      const Hit hit = scene.cast(pose.t, pose.rotate(dirs[b]), o.range_max);
      double r;
      if (!hit) r = o.range_max;  // nothing within range: invalid (>= range_max)
      else if (u < (hit.material == Material::Dark ? o.dark_dropout : o.dropout)) r = 0.0;  // invalid (< range_min)
      else r = hit.t + o.range_noise * n;
      d.ranges[static_cast<std::size_t>(b) * k + j] = static_cast<float>(r);
    }
  });
  return d;
}

}  // namespace slam::sim
