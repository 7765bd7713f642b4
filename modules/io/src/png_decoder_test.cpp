#include "slam/io/png_decoder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

#include "slam/io/error.hpp"

namespace slam::io {
namespace {

// One scratch folder per test process, removed when the tests end.
struct ScratchDir {
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("png_decoder_test_" + std::to_string(::getpid()));
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

std::string temp_file(const std::string& name) {
  static ScratchDir scratch;
  std::filesystem::create_directories(scratch.dir);
  return (scratch.dir / name).string();
}

// Smooth gradients, flat areas and noise, so the encoder uses every row filter.
io::DepthImage16 test_depth(int w, int h) {
  std::mt19937 rng(7);
  io::DepthImage16 d;
  d.width = w;
  d.height = h;
  d.pixels.resize(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint16_t v = static_cast<std::uint16_t>(300 * x + 7 * y);
      if (y % 5 == 1) v = static_cast<std::uint16_t>(rng());
      if (y % 7 == 3) v = 1234;
      d.pixels[static_cast<std::size_t>(y) * w + x] = v;
    }
  return d;
}

io::ColorImage test_color(int w, int h) {
  std::mt19937 rng(11);
  io::ColorImage c;
  c.width = w;
  c.height = h;
  c.rgb.resize(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k) {
        int v = (x * (k + 1) + y * 3) & 255;
        if (y % 6 == 2) v = static_cast<int>(rng() & 255);
        if (y % 9 == 4) v = 40 * k;
        c.rgb[(static_cast<std::size_t>(y) * w + x) * 3 + k] = static_cast<std::uint8_t>(v);
      }
  return c;
}

TEST(PngDecoder, DepthMatchesOpenCvReader) {
  const auto path = temp_file("depth.png");
  const auto src = test_depth(161, 97);
  io::write_depth_png(path, src);
  io::DepthImage16 fast;
  ASSERT_TRUE(fast_read_depth_png(path, fast));
  const auto ref = io::read_depth_png(path);
  EXPECT_EQ(fast.width, ref.width);
  EXPECT_EQ(fast.height, ref.height);
  EXPECT_EQ(fast.pixels, ref.pixels);
  EXPECT_EQ(fast.pixels, src.pixels);
}

TEST(PngDecoder, ColorMatchesOpenCvReader) {
  const auto path = temp_file("color.png");
  const auto src = test_color(203, 64);
  io::write_color_png(path, src);
  io::ColorImage fast;
  ASSERT_TRUE(fast_read_color_png(path, fast));
  const auto ref = io::read_color_png(path);
  EXPECT_EQ(fast.width, ref.width);
  EXPECT_EQ(fast.height, ref.height);
  EXPECT_EQ(fast.rgb, ref.rgb);
  EXPECT_EQ(fast.rgb, src.rgb);
}

TEST(PngDecoder, OtherFormatsFallBackToOpenCv) {
  const auto src = test_color(50, 40);
  const std::vector<std::uint8_t> alpha(50 * 40, 200);
  const auto rgba = temp_file("rgba.png");
  io::write_color_png(rgba, src, &alpha);
  io::ColorImage c;
  EXPECT_FALSE(fast_read_color_png(rgba, c));
  EXPECT_EQ(c.width, 0);  // untouched
  read_color_frame(rgba, c);
  EXPECT_EQ(c.rgb, io::read_color_png(rgba).rgb);
  // A colour image is no disparity image, and vice versa.
  const auto color = temp_file("c8.png");
  io::write_color_png(color, src);
  io::DepthImage16 d;
  EXPECT_FALSE(fast_read_depth_png(color, d));
  EXPECT_THROW(read_depth_frame(color, d), std::exception);
  const auto depth = temp_file("d16.png");
  io::write_depth_png(depth, test_depth(20, 10));
  EXPECT_FALSE(fast_read_color_png(depth, c));
}

TEST(PngDecoder, CorruptFilesAreRejected) {
  const auto path = temp_file("corrupt.png");
  io::write_depth_png(path, test_depth(64, 64));
  std::vector<char> bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 200u);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);  // inside IDAT: CRC mismatch
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  io::DepthImage16 d;
  EXPECT_FALSE(fast_read_depth_png(path, d));
  EXPECT_FALSE(fast_read_depth_png(temp_file("missing.png"), d));
  EXPECT_THROW(read_depth_frame(temp_file("missing.png"), d), std::exception);
}

TEST(PngDecoder, ADirectoryNamedLikeAFrameIsAnErrorNotABadAlloc) {
  const auto dir = temp_file("frame_dir.png");
  std::filesystem::create_directories(dir);
  io::DepthImage16 d;
  io::ColorImage c;
  EXPECT_FALSE(fast_read_depth_png(dir, d));
  EXPECT_FALSE(fast_read_color_png(dir, c));
  try {
    read_color_frame(dir, c);
    FAIL() << "read a directory as a frame";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame_dir.png: is a directory, not an image"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slam::io
