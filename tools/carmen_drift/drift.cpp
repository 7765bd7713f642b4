#include "drift.hpp"

#include <mrpt/math/wrap2pi.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace slam::drift {

using mrpt::poses::CPose2D;

std::vector<CPose2D> drift_odometry(const std::vector<CPose2D>& reference, const DriftModel& m) {
  std::vector<CPose2D> out;
  if (reference.empty()) return out;
  out.reserve(reference.size());
  out.push_back(reference.front());
  std::mt19937_64 rng(m.seed);
  std::normal_distribution<double> N(0, 1);
  for (std::size_t i = 1; i < reference.size(); ++i) {
    const CPose2D d = reference[i] - reference[i - 1];
    const double len = std::hypot(d.x(), d.y()), root = std::sqrt(len);
    // Draw all three every step, so a zero-noise setting does not shift the other streams.
    const double nx = N(rng), ny = N(rng), nt = N(rng);
    const CPose2D booked((1 + m.scale) * d.x() + m.noise_xy * root * nx, (1 + m.scale) * d.y() + m.noise_xy * root * ny,
                         (1 + m.rotation_scale) * d.phi() + m.heading_bias * len + m.noise_theta * root * nt);
    out.push_back(out.back() + booked);
  }
  return out;
}

RestampResult restamp(const std::vector<double>& t, Restamp mode, double period) {
  if (!(period > 0)) throw std::invalid_argument("restamp: the period must be positive");
  RestampResult r;
  r.stamps = t;
  r.how = "kept";
  if (t.size() < 2 || mode == Restamp::Never) return r;
  std::size_t bad = 0;
  for (std::size_t i = 1; i < t.size(); ++i) bad += t[i] <= t[i - 1];
  if (mode == Restamp::Auto && bad == 0) return r;
  if (mode == Restamp::Auto && bad < 0.05 * static_cast<double>(t.size() - 1)) {
    for (std::size_t i = 1; i < t.size(); ++i) r.stamps[i] = std::max(r.stamps[i], r.stamps[i - 1] + 1e-3);
    r.how = "repaired " + std::to_string(bad);
    return r;
  }
  // A broken clock may start anywhere, even before the epoch (which MRPT's
  // clock cannot hold: it reads back as ~1.8e12 s): count from its first
  // stamp when that is a plausible time, else from 0.
  const double first = std::isfinite(t.front()) && t.front() > 0 && t.front() < 1e10 ? t.front() : 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) r.stamps[i] = first + static_cast<double>(i) * period;
  r.how = "synthesized";
  return r;
}

DriftSummary summarize(const std::vector<CPose2D>& ref, const std::vector<CPose2D>& odo) {
  if (ref.size() != odo.size()) throw std::invalid_argument("summarize: sizes differ");
  DriftSummary s;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (i) s.path_length += ref[i].distanceTo(ref[i - 1]);
    const double e = ref[i].distanceTo(odo[i]);
    s.max_error = std::max(s.max_error, e);
  }
  if (!ref.empty()) {
    s.final_error = ref.back().distanceTo(odo.back());
    s.final_heading_error = std::abs(mrpt::math::wrapToPi(odo.back().phi() - ref.back().phi()));
  }
  return s;
}

}  // namespace slam::drift
