#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "slam/sim/geometry.hpp"

namespace slam::sim {

/// A vertical wall from the floor (z = 0) up to `height`.
struct Wall {
  V2 a, b;
  double height = 2.5;
  Rgb color{200, 200, 200};
  Material material = Material::Normal;
};

/// An upright box standing on the floor, rotated by `yaw` about its centre.
struct Box {
  V2 center, size;  ///< size: full extent along its own x and y
  double yaw = 0, height = 0.8;
  Rgb color{140, 100, 60};
  Material material = Material::Normal;
};

struct Cylinder {
  V2 center;
  double radius = 0.2, height = 0.8;
  Rgb color{60, 120, 160};
  Material material = Material::Normal;
};

/// A hump in the floor: along its axis (direction `yaw`) it rises linearly
/// from 0 to `rise` over (length - flat) / 2, stays flat for `flat`, and falls
/// back to 0; across the axis it spans `width`. The solid under it is convex,
/// so rays test it exactly by clipping against its planes. Its top surfaces
/// carry the floor texture (seen from above, in world x-y), its sides `side_color`.
struct Ramp {
  V2 center;
  double length = 4, width = 2, yaw = 0, rise = 0.2, flat = 1;
  Rgb side_color{120, 120, 120};
  /// Floor height of the ramp surface at p; 0 outside the footprint.
  double height_at(V2 p) const;
};

/// The procedural floor: tiles with grout, two octaves of value noise, and
/// randomly placed coloured patches (discs and rectangles), all deterministic
/// from `seed`. Rendered once into a raster that is the ground truth.
struct FloorStyle {
  std::uint64_t seed = 1;
  double resolution = 0.01;  ///< m per texel of the ground-truth raster
  double tile_size = 0.5;
  double grout_width = 0.012;
  Rgb tile_a{196, 186, 168}, tile_b{150, 160, 170}, grout{70, 66, 60};
  double tile_tint = 18;         ///< +- per-tile brightness variation
  double noise_amplitude = 30;   ///< grey levels of value noise
  double noise_scale = 0.03;     ///< m, finest noise cell
  int patches_per_m2 = 2;        ///< coloured patches per square metre
  double patch_min = 0.04, patch_max = 0.25;  ///< patch radius range, m
};

struct World {
  std::vector<Wall> walls;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Ramp> ramps;
  FloorStyle floor;
  double margin = 1.0;              ///< m of floor around the geometry's bounding box
  double occupancy_resolution = 0.05;
  /// Bounding box of all geometry, grown by `margin`.
  V2 lo, hi;
  void compute_bounds();
  /// Floor height (ramps) at p.
  double floor_height(V2 p) const;
};

}  // namespace slam::sim
