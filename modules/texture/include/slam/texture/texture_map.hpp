#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "slam/io/images.hpp"
#include "slam/io/map_image.hpp"

namespace slam::texture {

/// Floor colour per cell, aligned cell for cell with an occupancy map
/// (same GeoRef: resolution, origin, size). Each cell keeps the weighted
/// running mean of every colour sample that fell into it.
class TextureMap {
 public:
  explicit TextureMap(const io::GeoRef& geo);

  const io::GeoRef& geo() const { return geo_; }
  /// Cell index (row-major, image row 0 at the top) of world (x, y); -1 outside.
  long cell_of(double x, double y) const;
  void add(long cell, std::uint8_t r, std::uint8_t g, std::uint8_t b, float weight);
  /// Cells with at least one sample.
  std::size_t observed_cells() const;
  bool observed(long cell) const { return weight_[static_cast<std::size_t>(cell)] > 0; }

  /// Mean colours; `alpha` gets 255 for observed cells, 0 for cells never seen.
  io::ColorImage image(std::vector<std::uint8_t>* alpha = nullptr) const;
  /// texture.png (RGBA, never-seen cells transparent) and its map_server-style yaml.
  void write(const std::string& png_path, const std::string& yaml_path) const;

 private:
  io::GeoRef geo_;
  std::vector<double> sum_;     ///< r, g, b per cell, weighted
  std::vector<double> weight_;  ///< per cell
};

}  // namespace slam::texture
