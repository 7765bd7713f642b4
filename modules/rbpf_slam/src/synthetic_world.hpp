#pragma once
// Test helper: a room of wall segments and analytic ray casting, so filter
// tests need no data files.
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>

#include <cmath>
#include <vector>

namespace slam::rbpf_slam::test {

struct Segment {
  double x0, y0, x1, y1;
};

/// A 12 m x 8 m room with a few boxes and a partition, so scans constrain all three pose axes.
inline std::vector<Segment> synthetic_room() {
  std::vector<Segment> w = {{0, 0, 12, 0}, {12, 0, 12, 8}, {12, 8, 0, 8}, {0, 8, 0, 0}, {4, 3, 8, 3}};
  auto box = [&](double x, double y, double sx, double sy) {
    w.push_back({x, y, x + sx, y});
    w.push_back({x + sx, y, x + sx, y + sy});
    w.push_back({x + sx, y + sy, x, y + sy});
    w.push_back({x, y + sy, x, y});
  };
  box(2.0, 5.5, 0.6, 0.4);
  box(9.5, 1.2, 0.5, 0.8);
  box(6.3, 6.0, 1.0, 0.3);
  box(1.0, 1.0, 0.3, 0.3);
  w.push_back({10.5, 5.0, 11.2, 6.5});  // a slanted wall
  return w;
}

/// Range along a ray to the nearest segment, or max_range if none.
inline double cast(const std::vector<Segment>& world, double ox, double oy, double angle, double max_range) {
  const double dx = std::cos(angle), dy = std::sin(angle);
  double best = max_range;
  for (const auto& s : world) {
    const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
    const double den = dx * ey - dy * ex;
    if (std::abs(den) < 1e-12) continue;
    const double t = ((s.x0 - ox) * ey - (s.y0 - oy) * ex) / den;
    const double u = ((s.x0 - ox) * dy - (s.y0 - oy) * dx) / den;
    if (t > 0 && u >= 0 && u <= 1 && t < best) best = t;
  }
  return best;
}

/// A scan from body pose `pose` with the lidar `lidar_x` ahead of the body centre.
inline mrpt::obs::CObservation2DRangeScan::Ptr synthetic_scan(const std::vector<Segment>& world,
                                                              const mrpt::poses::CPose2D& pose, int beams = 541,
                                                              double aperture = 4.71238898, double lidar_x = 0.3,
                                                              double max_range = 30.0) {
  auto scan = mrpt::obs::CObservation2DRangeScan::Create();
  scan->aperture = static_cast<float>(aperture);
  scan->rightToLeft = true;
  scan->maxRange = static_cast<float>(max_range);
  scan->sensorPose = mrpt::poses::CPose3D(lidar_x, 0, 0.5, 0, 0, 0);
  scan->resizeScan(static_cast<std::size_t>(beams));
  const mrpt::poses::CPose2D lidar = pose + mrpt::poses::CPose2D(lidar_x, 0, 0);
  for (int i = 0; i < beams; ++i) {
    const double a = lidar.phi() - aperture / 2 + i * aperture / (beams - 1);
    const double r = cast(world, lidar.x(), lidar.y(), a, max_range);
    const bool valid = r < max_range;
    scan->setScanRange(static_cast<std::size_t>(i), valid ? static_cast<float>(r) : 0.f);
    scan->setScanRangeValidity(static_cast<std::size_t>(i), valid);
  }
  return scan;
}

/// A closed loop around the partition: poses every `step` metres.
inline std::vector<mrpt::poses::CPose2D> loop_path(double step = 0.03) {
  const std::vector<std::pair<double, double>> corners = {{2.5, 1.8}, {9.0, 1.8}, {10.2, 4.2}, {9.0, 6.0},
                                                          {3.0, 6.0}, {1.8, 4.0}, {2.5, 1.8}};
  std::vector<mrpt::poses::CPose2D> out;
  for (std::size_t k = 0; k + 1 < corners.size(); ++k) {
    const auto [x0, y0] = corners[k];
    const auto [x1, y1] = corners[k + 1];
    const double len = std::hypot(x1 - x0, y1 - y0), heading = std::atan2(y1 - y0, x1 - x0);
    const int n = static_cast<int>(len / step);
    // Turn in place towards the next leg first, in small steps.
    if (!out.empty()) {
      const double from = out.back().phi();
      const double turn = std::remainder(heading - from, 2 * M_PI);
      const int m = static_cast<int>(std::abs(turn) / 0.04) + 1;
      for (int i = 1; i <= m; ++i) out.emplace_back(x0, y0, from + turn * i / m);
    }
    for (int i = 0; i < n; ++i) out.emplace_back(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n, heading);
  }
  return out;
}

}  // namespace slam::rbpf_slam::test
