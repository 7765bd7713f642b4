#include "slam/io/images.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "slam/io/error.hpp"
#include "test_support.hpp"

using namespace slam;

namespace {

std::string error_of(const std::string& path) {
  try {
    io::read_color_png(path);
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Images, WritesAndReadsBack) {
  const auto dir = test::temp_dir("images");
  io::ColorImage c;
  c.width = 3;
  c.height = 2;
  c.rgb = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18};
  io::write_color_png(dir + "/c.png", c);
  const auto back = io::read_color_png(dir + "/c.png");
  EXPECT_EQ(back.rgb, c.rgb);
  io::write_gray_image(dir + "/g.pgm", 2, 2, {0, 100, 200, 255});
  EXPECT_EQ(io::read_color_png(dir + "/g.pgm").width, 2);
}

TEST(Images, ADirectoryOrAnImpossibleHeaderIsAnError) {
  const auto dir = test::temp_dir("images");
  std::filesystem::create_directory(dir + "/frame.png");
  EXPECT_NE(error_of(dir + "/frame.png").find("frame.png: is a directory, not an image"), std::string::npos);
  EXPECT_NE(error_of(dir + "/absent.png").find("absent.png: image not found"), std::string::npos);
  // A real PNG whose header then claims 30000 x 30000 pixels.
  io::ColorImage c;
  c.width = c.height = 4;
  c.rgb.assign(48, 7);
  io::write_color_png(dir + "/small.png", c);
  std::ifstream in(dir + "/small.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const unsigned char big[4] = {0, 0, 0x75, 0x30};
  for (int k = 0; k < 4; ++k) bytes[16 + k] = bytes[20 + k] = static_cast<char>(big[k]);
  test::write_file(dir + "/bomb.png", bytes);
  EXPECT_NE(error_of(dir + "/bomb.png").find("bomb.png: corrupt PNG: its header declares 30000 x 30000 pixels"),
            std::string::npos)
      << error_of(dir + "/bomb.png");
}
