#include "slam/odometry/wheel_odometry.hpp"

#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "slam/io/error.hpp"
#include "slam/odometry/motion_model.hpp"

namespace slam::odometry {

std::vector<double> lowpass(const std::vector<double>& t, const std::vector<double>& x, double cutoff_hz) {
  if (cutoff_hz <= 0 || x.size() < 4) return x;
  std::vector<double> dts;
  for (std::size_t i = 1; i < t.size(); ++i) dts.push_back(t[i] - t[i - 1]);
  std::nth_element(dts.begin(), dts.begin() + static_cast<std::ptrdiff_t>(dts.size() / 2), dts.end());
  const double fs = 1.0 / std::max(dts[dts.size() / 2], 1e-6);
  if (cutoff_hz >= fs / 2) return x;
  // Bilinear-transform Butterworth biquad.
  const double k = std::tan(M_PI * cutoff_hz / fs);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
  const double b0 = k * k * norm, b1 = 2 * b0, b2 = b0;
  const double a1 = 2 * (k * k - 1) * norm, a2 = (1 - std::sqrt(2.0) * k + k * k) * norm;
  auto pass = [&](std::vector<double>& y) {
    // Start in steady state at the first value so the ends do not ring.
    double x1 = y[0], x2 = y[0], y1 = y[0], y2 = y[0];
    for (double& v : y) {
      const double out = b0 * v + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1;
      x1 = v;
      y2 = y1;
      y1 = out;
      v = out;
    }
  };
  std::vector<double> y = x;
  pass(y);
  std::reverse(y.begin(), y.end());
  pass(y);
  std::reverse(y.begin(), y.end());
  return y;
}

namespace {

// Integral of the piecewise-linear signal (t, w) over [a, b], with a, b inside t's span.
double integral(const std::vector<double>& t, const std::vector<double>& w, double a, double b) {
  auto value = [&](std::size_t i, double s) {
    const double span = t[i + 1] - t[i];
    const double f = span > 0 ? (s - t[i]) / span : 0.0;
    return w[i] + f * (w[i + 1] - w[i]);
  };
  std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), a) - t.begin());
  i = i == 0 ? 0 : i - 1;
  double sum = 0, s = a;
  while (s < b && i + 1 < t.size()) {
    const double e = std::min(b, t[i + 1]);
    sum += 0.5 * (value(i, s) + value(i, e)) * (e - s);
    s = e;
    ++i;
  }
  return sum;
}

}  // namespace

namespace {

double median_interval(const std::vector<double>& t) {
  std::vector<double> dts;
  dts.reserve(t.size());
  for (std::size_t i = 1; i < t.size(); ++i) dts.push_back(std::abs(t[i] - t[i - 1]));
  if (dts.empty()) return 0;
  std::nth_element(dts.begin(), dts.begin() + static_cast<std::ptrdiff_t>(dts.size() / 2), dts.end());
  return dts[dts.size() / 2];
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// The IMU's stamps and its yaw rate, low-passed at `cutoff_hz`.
void imu_yaw_rates(const io::SensorLog& log, double cutoff_hz, std::vector<double>& t, std::vector<double>& w) {
  for (const auto& m : log.imu) {
    t.push_back(io::to_seconds(m->timestamp));
    w.push_back(m->get(mrpt::obs::IMU_WZ));
  }
  w = lowpass(t, w, cutoff_hz);
}

}  // namespace

std::vector<MotionStep> motion_steps(const io::SensorLog& log, const OdometryOptions& o, MotionStats* stats) {
  const auto& enc = log.encoders;
  std::vector<MotionStep> steps;
  MotionStats st;
  if (enc.empty()) {
    if (stats) *stats = st;
    return steps;
  }
  if (!(o.track_width > 0)) throw std::invalid_argument("odometry: track_width must be positive");
  if (!(o.max_speed > 0)) throw std::invalid_argument("odometry: max_speed must be positive");
  std::vector<double> it, iw;
  if (o.use_imu) imu_yaw_rates(log, o.imu_cutoff_hz, it, iw);
  std::vector<double> et;
  et.reserve(enc.size());
  for (const auto& e : enc) et.push_back(e.t);
  const double median_dt = median_interval(et);
  steps.reserve(enc.size());
  const double nominal_dt = enc.size() > 1 ? enc[1].t - enc[0].t : 0.025;
  double right_speed = 0, left_speed = 0;  // of the last possible interval, m/s
  for (std::size_t i = 0; i < enc.size(); ++i) {
    MotionStep s;
    s.t = enc[i].t;
    s.dt = i == 0 ? nominal_dt : enc[i].t - enc[i - 1].t;
    double right = 0.5 * (double(enc[i].fr) + enc[i].rr) * o.meters_per_tick;
    double left = 0.5 * (double(enc[i].fl) + enc[i].rl) * o.meters_per_tick;
    if (s.dt <= 0) {
      // Two samples with one stamp: keep the travel, as a zero-length step cannot.
      s.dt = 1e-6;
    }
    // Bunched stamps make real ticks look fast: judge them over the median interval.
    const double judge_dt = std::max(s.dt, median_dt);
    const double fastest = std::max({std::abs(double(enc[i].fr)), std::abs(double(enc[i].fl)),
                                     std::abs(double(enc[i].rr)), std::abs(double(enc[i].rl))}) *
                           o.meters_per_tick / judge_dt;
    if (fastest > o.max_speed) {
      if (st.clipped_steps++ == 0) st.first_clipped_t = s.t;
      st.max_clipped_speed = std::max(st.max_clipped_speed, fastest);
      right = right_speed * s.dt;
      left = left_speed * s.dt;
    } else {
      right_speed = right / s.dt;
      left_speed = left / s.dt;
    }
    s.v = 0.5 * (right + left) / s.dt;
    const double a = s.t - s.dt;
    if (it.size() >= 2 && a >= it.front() && s.t <= it.back()) {
      s.w = integral(it, iw, a, s.t) / s.dt;
      s.yaw_from_imu = true;
    } else {
      s.w = (right - left) / o.track_width / s.dt;
      st.imu_fallback_steps += o.use_imu ? 1 : 0;
    }
    steps.push_back(s);
  }
  if (stats) *stats = st;
  return steps;
}

void check_motion(const MotionStats& st, std::size_t intervals, const OdometryOptions& o, const std::string& source,
                  std::vector<std::string>& warnings) {
  if (st.clipped_steps == 0) return;
  const std::string what = std::to_string(st.clipped_steps) + " of " + std::to_string(intervals) +
                           " encoder intervals imply a wheel speed above [odometry] max_speed = " + fmt(o.max_speed) +
                           " m/s (up to " + fmt(st.max_clipped_speed) + " m/s, first at t = " +
                           std::to_string(st.first_clipped_t) + " s)";
  if (st.clipped_steps * 20 > intervals)
    io::fail(source, what + ": the counts are corrupt or [odometry] meters_per_tick = " + fmt(o.meters_per_tick) +
                         " is wrong");
  warnings.push_back(std::filesystem::path(source).filename().string() + ": " + what +
                     "; they took the previous interval's wheel speeds");
}

std::size_t limit_speed(std::vector<TimedPose>& tr, double max_speed, double* max_seen) {
  std::vector<double> t;
  t.reserve(tr.size());
  for (const auto& p : tr) t.push_back(p.t);
  const double median_dt = median_interval(t);
  std::size_t replaced = 0;
  double fastest = 0;
  mrpt::poses::CPose2D prev_in = tr.empty() ? mrpt::poses::CPose2D() : tr.front().pose;
  for (std::size_t i = 1; i < tr.size(); ++i) {
    const mrpt::poses::CPose2D step = tr[i].pose - prev_in;
    prev_in = tr[i].pose;
    // Without advancing stamps time cannot judge a step: leave it.
    const double dt = std::max(std::abs(tr[i].t - tr[i - 1].t), median_dt);
    const double speed = dt > 0 ? std::hypot(step.x(), step.y()) / dt : 0.0;
    if (speed > max_speed) {
      ++replaced;
      fastest = std::max(fastest, speed);
      tr[i].pose = tr[i - 1].pose;
    } else if (replaced > 0) {
      // Poses before the first replaced step stay bit for bit as they came.
      tr[i].pose = tr[i - 1].pose + step;
    }
  }
  if (max_seen) *max_seen = fastest;
  return replaced;
}

std::vector<TimedPose> dead_reckoning(const std::vector<MotionStep>& steps, const mrpt::poses::CPose2D& start) {
  std::vector<TimedPose> out;
  if (steps.empty()) return out;
  out.reserve(steps.size() + 1);
  // The first step's ticks were counted before its stamp; the path starts there.
  out.push_back({steps.front().t - steps.front().dt, start});
  mrpt::poses::CPose2D p = start;
  for (const auto& s : steps) {
    p = integrate(p, s.v, s.w, s.dt);
    p.normalizePhi();
    out.push_back({s.t, p});
  }
  return out;
}

double path_length(const std::vector<MotionStep>& steps) {
  double d = 0;
  for (const auto& s : steps) d += std::abs(s.v * s.dt);
  return d;
}

mrpt::poses::CPose2D interpolate(const std::vector<TimedPose>& tr, double t) {
  if (tr.empty()) return {};
  if (t <= tr.front().t) return tr.front().pose;
  if (t >= tr.back().t) return tr.back().pose;
  const auto it = std::upper_bound(tr.begin(), tr.end(), t, [](double v, const TimedPose& p) { return v < p.t; });
  const TimedPose& b = *it;
  const TimedPose& a = *(it - 1);
  const double span = b.t - a.t;
  const double f = span > 0 ? (t - a.t) / span : 0.0;
  const double dphi = mrpt::math::wrapToPi(b.pose.phi() - a.pose.phi());
  return {a.pose.x() + f * (b.pose.x() - a.pose.x()), a.pose.y() + f * (b.pose.y() - a.pose.y()),
          mrpt::math::wrapToPi(a.pose.phi() + f * dphi)};
}

std::vector<TimedPose> from_odometry_observations(const io::SensorLog& log, bool repair_reversing,
                                                  std::size_t* repaired) {
  struct Report {
    TimedPose pose;
    double forward_velocity;  // NaN when the report has none
  };
  std::vector<Report> reports;
  reports.reserve(log.odometry.size());
  for (const auto& o : log.odometry)
    reports.push_back({{io::to_seconds(o->timestamp), o->odometry},
                       o->hasVelocities ? o->velocityLocal.vx : std::numeric_limits<double>::quiet_NaN()});
  std::stable_sort(reports.begin(), reports.end(),
                   [](const Report& a, const Report& b) { return a.pose.t < b.pose.t; });
  std::vector<TimedPose> out;
  out.reserve(reports.size());
  std::size_t changed = 0;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    if (i == 0 || !repair_reversing) {
      out.push_back(reports[i].pose);
      continue;
    }
    mrpt::poses::CPose2D step = reports[i].pose.pose - reports[i - 1].pose.pose;
    if (reports[i].forward_velocity < 0 && step.x() > 0) {
      step = mrpt::poses::CPose2D(-step.x(), -step.y(), step.phi());
      ++changed;
    }
    out.push_back({reports[i].pose.t, out.back().pose + step});
  }
  if (repaired) *repaired = changed;
  return out;
}

}  // namespace slam::odometry
