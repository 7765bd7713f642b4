#pragma once
#include <string>

#include "slam/io/images.hpp"

namespace slam::io {

/// PNG decoding is the largest fixed cost of a texture frame. These readers
/// decode the two formats the RGB-D frames come in (16-bit grey disparity,
/// 8-bit RGB colour; non-interlaced) with libdeflate, which inflates several
/// times faster than zlib, into caller-owned images whose buffers are reused.
/// They give exactly the pixels of read_depth_png / read_color_png and
/// return false, touching nothing else, for any other PNG (other formats,
/// transparency, EXIF orientation, bad CRC or data), so that callers fall back
/// to those readers and their error messages.
bool fast_read_depth_png(const std::string& path, DepthImage16& out);
bool fast_read_color_png(const std::string& path, ColorImage& out);

/// fast_read_*, falling back to read_depth_png / read_color_png.
void read_depth_frame(const std::string& path, DepthImage16& out);
void read_color_frame(const std::string& path, ColorImage& out);

}  // namespace slam::io
