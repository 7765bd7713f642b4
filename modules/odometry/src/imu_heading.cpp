#include "slam/odometry/imu_heading.hpp"

#include <algorithm>

namespace slam::odometry {

std::vector<TimedPose> with_imu_heading(const std::vector<TimedPose>& reports,
                                        const std::vector<mrpt::obs::CObservationIMU::Ptr>& imu, double cutoff_hz,
                                        std::size_t* fallback) {
  std::vector<std::pair<double, double>> samples;  // (t, wz)
  for (const auto& m : imu)
    if (m->has(mrpt::obs::IMU_WZ)) samples.emplace_back(io::to_seconds(m->timestamp), m->get(mrpt::obs::IMU_WZ));
  std::stable_sort(samples.begin(), samples.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> t, w;
  for (const auto& [ti, wi] : samples) {
    if (!t.empty() && ti <= t.back()) continue;  // one sample per stamp
    t.push_back(ti);
    w.push_back(wi);
  }
  std::size_t kept = 0;
  if (fallback) *fallback = 0;
  if (t.size() < 2 || reports.empty()) {
    if (fallback) *fallback = reports.empty() ? 0 : reports.size() - 1;
    return reports;
  }
  w = lowpass(t, w, cutoff_hz);
  // Cumulative trapezoid integral, so any interval's integral is two look-ups.
  std::vector<double> cumulative(t.size(), 0.0);
  for (std::size_t i = 1; i < t.size(); ++i) cumulative[i] = cumulative[i - 1] + 0.5 * (w[i] + w[i - 1]) * (t[i] - t[i - 1]);
  auto angle_at = [&](double s) {
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), s) - t.begin());
    const std::size_t a = std::min(std::max<std::size_t>(i, 1), t.size() - 1) - 1;
    const double dt = s - t[a];
    const double slope = (w[a + 1] - w[a]) / (t[a + 1] - t[a]);
    return cumulative[a] + w[a] * dt + 0.5 * slope * dt * dt;
  };
  std::vector<TimedPose> out;
  out.reserve(reports.size());
  out.push_back(reports.front());
  for (std::size_t i = 1; i < reports.size(); ++i) {
    const auto& a = reports[i - 1];
    const auto& b = reports[i];
    mrpt::poses::CPose2D step = b.pose - a.pose;  // in a's frame
    if (a.t >= t.front() && b.t <= t.back() && b.t >= a.t) {
      step = mrpt::poses::CPose2D(step.x(), step.y(), angle_at(b.t) - angle_at(a.t));
      ++kept;
    }
    mrpt::poses::CPose2D p = out.back().pose + step;
    p.normalizePhi();
    out.push_back({b.t, p});
  }
  if (fallback) *fallback = reports.size() - 1 - kept;
  return out;
}

}  // namespace slam::odometry
