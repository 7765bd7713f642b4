#pragma once

namespace slam::scan_matching {

/// A point in the plane, metres: a scan end point in the robot frame, or a map point.
struct Point2 {
  double x = 0, y = 0;
};

}  // namespace slam::scan_matching
