#include "slam/texture/texture_map.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "slam/io/atomic_file.hpp"

namespace slam::texture {

TextureMap::TextureMap(const io::GeoRef& geo) : geo_(geo) {
  if (!(geo.resolution > 0) || geo.width <= 0 || geo.height <= 0)
    throw std::invalid_argument("texture map needs a positive resolution and size");
  const auto n = static_cast<std::size_t>(geo.width) * static_cast<std::size_t>(geo.height);
  sum_.assign(3 * n, 0.0);
  weight_.assign(n, 0.0);
}

long TextureMap::cell_of(double x, double y) const {
  const double cx = std::floor((x - geo_.origin_x) / geo_.resolution);
  const double cy = std::floor((y - geo_.origin_y) / geo_.resolution);
  if (!(cx >= 0 && cy >= 0 && cx < geo_.width && cy < geo_.height)) return -1;
  const long row = geo_.height - 1 - static_cast<long>(cy);  // image row 0 is the top (largest y)
  return row * geo_.width + static_cast<long>(cx);
}

void TextureMap::add(long cell, std::uint8_t r, std::uint8_t g, std::uint8_t b, float weight) {
  const auto c = static_cast<std::size_t>(cell);
  sum_[3 * c] += weight * r;
  sum_[3 * c + 1] += weight * g;
  sum_[3 * c + 2] += weight * b;
  weight_[c] += weight;
}

std::size_t TextureMap::observed_cells() const {
  std::size_t n = 0;
  for (double w : weight_) n += w > 0;
  return n;
}

io::ColorImage TextureMap::image(std::vector<std::uint8_t>* alpha) const {
  io::ColorImage img;
  img.width = geo_.width;
  img.height = geo_.height;
  img.rgb.assign(3 * weight_.size(), 0);
  if (alpha) alpha->assign(weight_.size(), 0);
  for (std::size_t c = 0; c < weight_.size(); ++c) {
    if (!(weight_[c] > 0)) continue;
    for (int k = 0; k < 3; ++k)
      img.rgb[3 * c + k] = static_cast<std::uint8_t>(std::lround(std::min(255.0, sum_[3 * c + k] / weight_[c])));
    if (alpha) (*alpha)[c] = 255;
  }
  return img;
}

void TextureMap::write(const std::string& png_path, const std::string& yaml_path) const {
  std::vector<std::uint8_t> alpha;
  const auto img = image(&alpha);
  io::write_color_png(png_path, img, &alpha);
  // map_server keys, so tools that overlay maps read it; the comment says what the alpha means.
  io::write_map_yaml(yaml_path, std::filesystem::path(png_path).filename().string(), geo_,
                     {"floor texture (RGBA): mean colour per cell, alpha 0 = never seen; same grid as the occupancy map"});
}

}  // namespace slam::texture
