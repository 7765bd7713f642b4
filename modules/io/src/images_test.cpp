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
  std::ifstream pgm(dir + "/g.pgm", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(pgm)), {});
  EXPECT_EQ(bytes.substr(0, 2), "P5");
  EXPECT_EQ(bytes.substr(bytes.size() - 4), std::string("\x00\x64\xc8\xff", 4));
}

// cv::imread sniffs the format from the content: a frame that is not a PNG
// must be refused by name, never handed to another format's reader (the fuzz
// finding below reached GDCM's DICOM reader, which aborts the process).
TEST(Images, AFileThatIsNotAPngIsRefusedBeforeOpenCvSniffsIt) {
  const auto dir = test::temp_dir("images");
  io::write_gray_image(dir + "/g.pgm", 2, 2, {0, 100, 200, 255});
  EXPECT_NE(error_of(dir + "/g.pgm").find("g.pgm: not a PNG file"), std::string::npos) << error_of(dir + "/g.pgm");
  // tools/fuzz/findings/png-abort-c2c3641: PNG's signature cut after 6 bytes.
  std::string damaged("\x89PNG\r\n\x71\xb3\x65", 9);
  damaged.append(200, static_cast<char>(0xec));
  test::write_file(dir + "/damaged.png", damaged);
  EXPECT_NE(error_of(dir + "/damaged.png").find("damaged.png: not a PNG file"), std::string::npos);
  std::string no_ihdr("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDX", 16);
  no_ihdr.append(64, '\0');
  test::write_file(dir + "/no_ihdr.png", no_ihdr);
  EXPECT_NE(error_of(dir + "/no_ihdr.png").find("no_ihdr.png: corrupt PNG: no IHDR"), std::string::npos);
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
