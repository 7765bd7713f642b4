#pragma once
// Drift injection for logs whose poses are a reference (e.g. the Radish
// "corrected" CARMEN logs): the odometry is replaced by the reference's own
// increments, corrupted by a seeded model of wheel odometry errors.
#include <mrpt/poses/CPose2D.h>

#include <cstdint>
#include <string>
#include <vector>

namespace slam::drift {

/// Between consecutive poses the reference moves (dx, dy, dtheta) in its own
/// frame over L = |(dx, dy)|; the odometry books
///   ((1 + scale) dx + n_x, (1 + scale) dy + n_y, (1 + rotation_scale) dtheta + heading_bias L + n_theta)
/// with n_x, n_y ~ N(0, noise_xy^2 L) and n_theta ~ N(0, noise_theta^2 L):
/// a wrong wheel radius, a wrong track width, unequal wheels, and slip.
struct DriftModel {
  double scale = 0.02;            ///< translation booked 2 % long
  double rotation_scale = -0.03;  ///< turns booked 3 % short
  double heading_bias = 0.005;    ///< rad per m travelled (~0.3 deg/m)
  double noise_xy = 0.02;         ///< m per sqrt(m) travelled, each axis
  double noise_theta = 0.005;     ///< rad per sqrt(m) travelled
  std::uint64_t seed = 1;
};

/// The corrupted odometry, one pose per reference pose; it starts at the
/// reference's first pose. The same model and seed give the same result.
std::vector<mrpt::poses::CPose2D> drift_odometry(const std::vector<mrpt::poses::CPose2D>& reference,
                                                 const DriftModel& model);

/// How scan stamps are made usable for evaluation (which matches by stamp).
enum class Restamp { Auto, Never, Always };

struct RestampResult {
  std::vector<double> stamps;
  std::string how;  ///< "kept", "repaired N" or "synthesized"; for messages and headers
};

/// Auto: keeps strictly increasing stamps; repairs a clock that runs
/// backwards or stands still only at a few scans (under 5 % of the steps:
/// each such stamp becomes its predecessor's + 1 ms); replaces a broken clock
/// (more than that: logs whose stamps are all 0, or printed with too few
/// digits) with first + i * period (first: the first stamp, or 0 if that is
/// not a plausible time in (0, 1e10) s). Always: synthesizes. Never: keeps.
RestampResult restamp(const std::vector<double>& stamps, Restamp mode, double period);

/// Position error statistics of an odometry against its reference.
struct DriftSummary {
  double path_length = 0;   ///< m, of the reference
  double final_error = 0;   ///< m, at the last pose
  double max_error = 0;     ///< m, over all poses
  double final_heading_error = 0;  ///< rad
};
DriftSummary summarize(const std::vector<mrpt::poses::CPose2D>& reference,
                       const std::vector<mrpt::poses::CPose2D>& odometry);

}  // namespace slam::drift
