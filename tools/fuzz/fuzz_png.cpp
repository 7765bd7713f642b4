// libFuzzer target: PNG decoding of RGB-D frames, both the libdeflate fast
// path (slam::io::fast_read_*_png) and the io readers it falls back to
// (OpenCV). The input is written to a file, as frames are read from files.
// Only InputError may escape; a decoded image must be self-consistent, and
// the fast path must agree with the io reader wherever it succeeds.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_files.hpp"
#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/io/png_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = slam::fuzz::input_file("png", ".png");
  slam::fuzz::write_input(path, data, size);
  slam::io::DepthImage16 depth;
  slam::io::ColorImage color;
  const bool fast_depth = slam::io::fast_read_depth_png(path, depth);
  if (fast_depth && (depth.width <= 0 || depth.height <= 0 ||
                     depth.pixels.size() != static_cast<std::size_t>(depth.width) * depth.height))
    std::abort();
  const bool fast_color = slam::io::fast_read_color_png(path, color);
  if (fast_color && (color.width <= 0 || color.height <= 0 ||
                     color.rgb.size() != static_cast<std::size_t>(color.width) * color.height * 3))
    std::abort();
  try {
    const auto ref = slam::io::read_depth_png(path);
    if (ref.pixels.size() != static_cast<std::size_t>(ref.width) * ref.height) std::abort();
    if (fast_depth && (ref.width != depth.width || ref.height != depth.height || ref.pixels != depth.pixels)) std::abort();
  } catch (const slam::io::InputError&) {
  }
  try {
    const auto ref = slam::io::read_color_png(path);
    if (ref.rgb.size() != static_cast<std::size_t>(ref.width) * ref.height * 3) std::abort();
    if (fast_color && (ref.width != color.width || ref.height != color.height || ref.rgb != color.rgb)) std::abort();
  } catch (const slam::io::InputError&) {
  }
  return 0;
}
