#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "slam/io/map_image.hpp"
#include "slam/io/tum.hpp"
#include "slam/odometry/wheel_odometry.hpp"

namespace slam::pipeline {

/// A planar trajectory as TUM rows (z, roll and pitch zero).
inline std::vector<io::TumPose> to_tum(const std::vector<odometry::TimedPose>& path) {
  std::vector<io::TumPose> out;
  out.reserve(path.size());
  for (const auto& p : path) out.push_back({p.t, mrpt::poses::CPose3D(p.pose)});
  return out;
}

/// A trajectory as a polyline to draw over a map.
inline io::Polyline polyline(const std::vector<odometry::TimedPose>& path, std::array<std::uint8_t, 3> rgb,
                             int thickness = 1) {
  io::Polyline l;
  l.rgb = rgb;
  l.thickness = thickness;
  l.xy.reserve(path.size());
  for (const auto& p : path) l.xy.emplace_back(p.pose.x(), p.pose.y());
  return l;
}

}  // namespace slam::pipeline
