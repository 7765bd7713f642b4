#pragma once
// Test helper: map and scan points of two small scenes, robot at the origin.
#include <cmath>
#include <vector>

#include "slam/scan_matching/point.hpp"

namespace slam::scan_matching::test {

/// Points every `step` along the segment (x0, y0) - (x1, y1).
inline void add_wall(std::vector<Point2>& pts, double x0, double y0, double x1, double y1, double step) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int n = static_cast<int>(len / step);
  for (int i = 0; i <= n; ++i) pts.push_back({x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n});
}

/// A featureless corridor along x, 2 m wide: the scan fixes y and the heading, not x.
struct Corridor {
  std::vector<Point2> map, scan;
  Corridor() {
    add_wall(map, -10, -1, 10, -1, 0.01), add_wall(map, -10, 1, 10, 1, 0.01);
    add_wall(scan, -3, -1, 3, -1, 0.05), add_wall(scan, -3, 1, 3, 1, 0.05);
  }
};

/// A 4 x 3 m room with a pillar: every direction is constrained.
struct Room {
  std::vector<Point2> map, scan;
  Room() {
    for (auto* v : {&map, &scan}) {
      const double s = v == &map ? 0.01 : 0.05;
      add_wall(*v, -2, -1.5, 2, -1.5, s), add_wall(*v, 2, -1.5, 2, 1.5, s);
      add_wall(*v, 2, 1.5, -2, 1.5, s), add_wall(*v, -2, 1.5, -2, -1.5, s);
      add_wall(*v, 0.5, 0.5, 0.8, 0.5, s), add_wall(*v, 0.8, 0.5, 0.8, 0.8, s);
    }
  }
};

}  // namespace slam::scan_matching::test
