#pragma once
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "slam/io/images.hpp"

namespace slam::io {

/// Where an image lies in the world, map_server style: `origin` is the world
/// position of the lower-left corner of the lower-left pixel; image row 0 is
/// the top (largest y).
struct GeoRef {
  double resolution = 0.05;  ///< metres per pixel
  double origin_x = 0, origin_y = 0;
  int width = 0, height = 0;
};

struct Polyline {
  std::vector<std::pair<double, double>> xy;  ///< world metres
  std::array<std::uint8_t, 3> rgb{255, 0, 0};
  int thickness = 1;
};

/// A blank canvas covering `paths` with `margin` metres around them, at
/// `resolution` or coarser so that neither side exceeds `max_side` pixels
/// (raw odometry can wander kilometres).
GeoRef fit_georef(const std::vector<Polyline>& paths, double resolution, double margin, int max_side = 4096);
/// Draws the polylines onto `image` (anti-aliased).
void draw_polylines(ColorImage& image, const GeoRef& geo, const std::vector<Polyline>& paths);
/// Draws filled dots (e.g. a particle cloud) of `radius` pixels.
void draw_points(ColorImage& image, const GeoRef& geo, const std::vector<std::pair<double, double>>& xy,
                 std::array<std::uint8_t, 3> rgb, int radius);

/// map_server's trinary interpretation: a cell is occupied above this
/// probability of occupancy and free below kFreeThreshold (the occupancy
/// PGMs and every map YAML use the same pair).
constexpr double kOccupiedThreshold = 0.65, kFreeThreshold = 0.196;

struct MapYaml {
  std::string comment;    ///< a first line "# comment" when not empty
  bool thresholds = true;  ///< negate / occupied_thresh / free_thresh (false for colour images)
};

/// The one ROS map_server YAML writer: beside an image (`image_file` is
/// written as a bare file name), atomically.
void write_map_yaml(const std::string& yaml_path, const std::string& image_file, const GeoRef& geo,
                    const MapYaml& options = {});

}  // namespace slam::io
