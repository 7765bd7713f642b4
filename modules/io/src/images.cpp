#include "slam/io/images.hpp"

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

cv::Mat read_mat(const std::string& path, int flags) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) fail(path, "image not found");
  if (std::filesystem::is_directory(status)) fail(path, "is a directory, not an image");
  if (!std::filesystem::is_regular_file(status)) fail(path, "is not a regular file, not an image");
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
