#include "slam/io/images.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"

namespace slam::io {
namespace {

// Encoded in memory and written by write_file, so a full disk is an error
// (cv::imwrite does not check every write of its encoders).
void write_mat(const std::string& path, const cv::Mat& m) {
  std::vector<std::uint8_t> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(std::filesystem::path(path).extension().string(), m, bytes);
  } catch (const cv::Exception& e) {
    fail(path, std::string("cannot encode image: ") + e.what());
  }
  if (!ok) fail(path, "cannot encode image");
  write_file(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

// cv::imread picks its decoder by sniffing the content, so a damaged frame
// can reach a reader for another format (a fuzzed file went to GDCM's DICOM
// reader, which asserts and aborts): anything without PNG's signature and
// IHDR is refused here. OpenCV also sizes its buffer from the header before
// it reads any data, so a header declaring more pixels than the file can hold
// at deflate's best ratio is refused first.
void check_png_header(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(path, "cannot open image");
  unsigned char h[26] = {};
  const bool whole = std::fread(h, 1, sizeof h, f) == sizeof h;
  std::fseek(f, 0, SEEK_END);
  const long file_size = std::ftell(f);
  std::fclose(f);
  static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  if (!whole || std::memcmp(h, sig, 8) != 0) fail(path, "not a PNG file (no PNG signature)");
  if (std::memcmp(h + 12, "IHDR", 4) != 0) fail(path, "corrupt PNG: no IHDR header chunk");
  auto be32 = [&](int at) {
    return (std::uint64_t{h[at]} << 24) | (std::uint64_t{h[at + 1]} << 16) | (std::uint64_t{h[at + 2]} << 8) | h[at + 3];
  };
  const std::uint64_t w = be32(16), rows = be32(20), depth = h[24], color = h[25];
  const std::uint64_t channels = color == 0 ? 1 : color == 2 ? 3 : color == 3 ? 1 : color == 4 ? 2 : 4;
  const std::uint64_t decoded = rows * (1 + (w * channels * depth + 7) / 8);
  if (decoded > kMaxDeflateRatio * static_cast<std::uint64_t>(std::max(file_size, 0L)) + 4096)
    fail(path, "corrupt PNG: its header declares " + std::to_string(w) + " x " + std::to_string(rows) +
                   " pixels, more than its " + std::to_string(file_size) + " bytes can hold");
}

cv::Mat read_mat(const std::string& path, int flags) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) fail(path, "image not found");
  if (std::filesystem::is_directory(status)) fail(path, "is a directory, not an image");
  if (!std::filesystem::is_regular_file(status)) fail(path, "is not a regular file, not an image");
  check_png_header(path);
  cv::Mat m;
  try {
    m = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    fail(path, std::string("unreadable image: ") + e.what());
  } catch (const std::bad_alloc&) {
    fail(path, "unreadable image: its header declares more pixels than memory holds");
  }
  if (m.empty()) fail(path, "unreadable or corrupt image");
  return m;
}

}  // namespace

DepthImage16 read_depth_png(const std::string& path) {
  const cv::Mat m = read_mat(path, cv::IMREAD_UNCHANGED);
  if (m.type() != CV_16UC1) fail(path, "expected a 16-bit single-channel disparity image");
  DepthImage16 img;
  img.width = m.cols;
  img.height = m.rows;
  img.pixels.resize(static_cast<std::size_t>(m.cols) * m.rows);
  for (int r = 0; r < m.rows; ++r) {
    const auto* row = m.ptr<std::uint16_t>(r);
    std::copy(row, row + m.cols, img.pixels.begin() + static_cast<std::ptrdiff_t>(r) * m.cols);
  }
  return img;
}

ColorImage read_color_png(const std::string& path) {
  const cv::Mat m = read_mat(path, cv::IMREAD_COLOR);
  if (m.depth() != CV_8U) fail(path, "expected an 8-bit colour image");
  cv::Mat rgb;
  cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
  ColorImage img;
  img.width = rgb.cols;
  img.height = rgb.rows;
  img.rgb.resize(static_cast<std::size_t>(rgb.cols) * rgb.rows * 3);
  for (int r = 0; r < rgb.rows; ++r) {
    const auto* row = rgb.ptr<std::uint8_t>(r);
    std::copy(row, row + rgb.cols * 3, img.rgb.begin() + static_cast<std::ptrdiff_t>(r) * rgb.cols * 3);
  }
  return img;
}

void write_depth_png(const std::string& path, const DepthImage16& img) {
  cv::Mat m(img.height, img.width, CV_16UC1, const_cast<std::uint16_t*>(img.pixels.data()));
  write_mat(path, m);
}

void write_color_png(const std::string& path, const ColorImage& img, const std::vector<std::uint8_t>* alpha) {
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data()));
  cv::Mat out;
  if (alpha) {
    cv::Mat a(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(alpha->data()));
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    std::vector<cv::Mat> ch;
    cv::split(bgr, ch);
    ch.push_back(a);
    cv::merge(ch, out);
  } else {
    cv::cvtColor(rgb, out, cv::COLOR_RGB2BGR);
  }
  write_mat(path, out);
}

void write_gray_image(const std::string& path, int width, int height, const std::vector<std::uint8_t>& gray) {
  cv::Mat m(height, width, CV_8UC1, const_cast<std::uint8_t*>(gray.data()));
  write_mat(path, m);
}

}  // namespace slam::io
