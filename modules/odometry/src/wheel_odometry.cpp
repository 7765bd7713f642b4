#include "slam/odometry/wheel_odometry.hpp"

#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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

std::vector<MotionStep> motion_steps(const io::SensorLog& log, const OdometryOptions& o,
                                     std::size_t* imu_fallback_steps) {
  const auto& enc = log.encoders;
  std::vector<MotionStep> steps;
  if (enc.empty()) return steps;
  if (!(o.track_width > 0)) throw std::invalid_argument("odometry: track_width must be positive");
  std::vector<double> it, iw;
  if (o.use_imu) {
    for (const auto& m : log.imu) {
      it.push_back(io::to_seconds(m->timestamp));
      iw.push_back(m->get(mrpt::obs::IMU_WZ));
    }
    iw = lowpass(it, iw, o.imu_cutoff_hz);
  }
  std::size_t fallback = 0;
  steps.reserve(enc.size());
  const double nominal_dt = enc.size() > 1 ? enc[1].t - enc[0].t : 0.025;
  for (std::size_t i = 0; i < enc.size(); ++i) {
    MotionStep s;
    s.t = enc[i].t;
    s.dt = i == 0 ? nominal_dt : enc[i].t - enc[i - 1].t;
    const double right = 0.5 * (enc[i].fr + enc[i].rr) * o.meters_per_tick;
    const double left = 0.5 * (enc[i].fl + enc[i].rl) * o.meters_per_tick;
    if (s.dt <= 0) {
      // Two samples with one stamp: keep the travel, as a zero-length step cannot.
      s.dt = 1e-6;
    }
    s.v = 0.5 * (right + left) / s.dt;
    const double a = s.t - s.dt;
    if (it.size() >= 2 && a >= it.front() && s.t <= it.back()) {
      s.w = integral(it, iw, a, s.t) / s.dt;
      s.yaw_from_imu = true;
    } else {
      s.w = (right - left) / o.track_width / s.dt;
      fallback += o.use_imu ? 1 : 0;
    }
    steps.push_back(s);
  }
  if (imu_fallback_steps) *imu_fallback_steps = fallback;
  return steps;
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
