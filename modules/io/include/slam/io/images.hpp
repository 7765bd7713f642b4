#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace slam::io {

/// Plain row-major images, so public headers need no OpenCV.
struct DepthImage16 {
  int width = 0, height = 0;
  std::vector<std::uint16_t> pixels;
  std::uint16_t at(int col, int row) const { return pixels[static_cast<std::size_t>(row) * width + col]; }
};

struct ColorImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes per pixel, R G B
  const std::uint8_t* at(int col, int row) const { return &rgb[(static_cast<std::size_t>(row) * width + col) * 3]; }
};

/// Reads a 16-bit single-channel PNG; InputError naming the file otherwise.
DepthImage16 read_depth_png(const std::string& path);
/// Reads an 8-bit colour PNG (any channel count is converted to RGB).
ColorImage read_color_png(const std::string& path);
/// Writes PNGs atomically. `alpha` (optional, one byte per pixel) adds transparency.
void write_depth_png(const std::string& path, const DepthImage16& img);
void write_color_png(const std::string& path, const ColorImage& img, const std::vector<std::uint8_t>* alpha = nullptr);
/// Writes an 8-bit grey image as PNG or PGM (by extension).
void write_gray_image(const std::string& path, int width, int height, const std::vector<std::uint8_t>& gray);

}  // namespace slam::io
