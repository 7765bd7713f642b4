#pragma once
#include <cstdint>
#include <vector>

#include "slam/sim/world.hpp"

namespace slam::sim {

/// The true floor colour as a raster in world coordinates. Texel (c, r)
/// covers x in [origin.x + c res, origin.x + (c+1) res) and likewise for y,
/// r counting up from origin.y (the PNG written out is flipped so its first
/// row is the top, as ROS map_server expects). Rendering samples the nearest
/// texel, so this raster is exactly what the cameras see.
struct FloorTexture {
  V2 origin;
  double resolution = 0.01;
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes per texel, row r from origin.y upward

  Rgb at(double x, double y) const {
    int c = static_cast<int>(std::floor((x - origin.x) / resolution));
    int r = static_cast<int>(std::floor((y - origin.y) / resolution));
    c = c < 0 ? 0 : (c >= width ? width - 1 : c);
    r = r < 0 ? 0 : (r >= height ? height - 1 : r);
    const std::uint8_t* p = &rgb[(static_cast<std::size_t>(r) * width + c) * 3];
    return {p[0], p[1], p[2]};
  }
};

/// Renders the procedural floor of `world` (deterministic from its floor
/// seed, independent of the thread count) over the world's bounds.
FloorTexture make_floor_texture(const World& world);

}  // namespace slam::sim
