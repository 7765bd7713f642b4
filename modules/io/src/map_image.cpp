#include "slam/io/map_image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "slam/io/atomic_file.hpp"

namespace slam::io {
namespace {

cv::Point to_pixel(const GeoRef& g, double x, double y) {
  // Fixed-point (4 fractional bits) so lines are placed with sub-pixel accuracy.
  const double px = (x - g.origin_x) / g.resolution;
  const double py = g.height - (y - g.origin_y) / g.resolution;
  return {static_cast<int>(std::lround(px * 16)), static_cast<int>(std::lround(py * 16))};
}

cv::Mat wrap(ColorImage& img) { return cv::Mat(img.height, img.width, CV_8UC3, img.rgb.data()); }

}  // namespace

GeoRef fit_georef(const std::vector<Polyline>& paths, double resolution, double margin, int max_side) {
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const auto& p : paths)
    for (const auto& [x, y] : p.xy) {
      x0 = std::min(x0, x);
      y0 = std::min(y0, y);
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
  if (x0 > x1) x0 = y0 = x1 = y1 = 0;
  GeoRef g;
  const double extent = std::max(x1 - x0, y1 - y0) + 2 * margin;
  g.resolution = std::max(resolution, extent / std::max(max_side, 1));
  g.origin_x = x0 - margin;
  g.origin_y = y0 - margin;
  g.width = static_cast<int>(std::ceil((x1 - x0 + 2 * margin) / g.resolution));
  g.height = static_cast<int>(std::ceil((y1 - y0 + 2 * margin) / g.resolution));
  return g;
}

void draw_polylines(ColorImage& image, const GeoRef& geo, const std::vector<Polyline>& paths) {
  cv::Mat m = wrap(image);
  for (const auto& p : paths) {
    if (p.xy.size() < 2) continue;
    std::vector<cv::Point> pts;
    pts.reserve(p.xy.size());
    for (const auto& [x, y] : p.xy) pts.push_back(to_pixel(geo, x, y));
    cv::polylines(m, pts, false, cv::Scalar(p.rgb[0], p.rgb[1], p.rgb[2]), p.thickness, cv::LINE_AA, 4);
  }
}

void draw_points(ColorImage& image, const GeoRef& geo, const std::vector<std::pair<double, double>>& xy,
                 std::array<std::uint8_t, 3> rgb, int radius) {
  cv::Mat m = wrap(image);
  for (const auto& [x, y] : xy)
    cv::circle(m, to_pixel(geo, x, y), radius * 16, cv::Scalar(rgb[0], rgb[1], rgb[2]), cv::FILLED, cv::LINE_AA, 4);
}

int view_scale(const GeoRef& g, int min_long_side, int max_long_side) {
  const int long_side = std::max(1, std::max(g.width, g.height));
  int s = (min_long_side + long_side - 1) / long_side;
  while (s > 1 && static_cast<long>(s) * long_side > max_long_side) --s;
  return std::max(1, s);
}

GeoRef scaled(const GeoRef& g, int scale) {
  GeoRef out = g;
  out.resolution = g.resolution / scale;
  out.width = g.width * scale;
  out.height = g.height * scale;
  return out;
}

ColorImage upscale(const ColorImage& img, int scale) {
  if (scale <= 1) return img;
  ColorImage out;
  out.width = img.width * scale;
  out.height = img.height * scale;
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  cv::Mat src(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data()));
  cv::Mat dst = wrap(out);
  cv::resize(src, dst, dst.size(), 0, 0, cv::INTER_NEAREST);
  return out;
}

void draw_scale_bar(ColorImage& image, const GeoRef& geo) {
  if (image.width < 40 || image.height < 30 || !(geo.resolution > 0)) return;
  // The longest 1-2-5 length that fits in a fifth of the width.
  const double target = 0.2 * image.width * geo.resolution;
  double length = 1e-3;
  for (double decade = 1e-3; decade < 1e6; decade *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (m * decade <= target) length = m * decade;
  const int bar = static_cast<int>(std::lround(length / geo.resolution));
  const double font = std::clamp(image.width / 1600.0, 0.4, 1.5);
  const int thick = std::max(1, static_cast<int>(std::lround(2 * font)));
  char label[32];
  if (length >= 1)
    std::snprintf(label, sizeof label, "%g m", length);
  else
    std::snprintf(label, sizeof label, "%g cm", length * 100);
  int baseline = 0;
  const cv::Size text = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, font, thick, &baseline);
  const int pad = std::max(4, image.width / 200), x0 = pad * 2, y1 = image.height - pad * 2;
  const int tick = std::max(4, text.height / 2);
  cv::Mat m = wrap(image);
  cv::rectangle(m, cv::Point(x0 - pad, y1 - tick - text.height - 3 * pad),
                cv::Point(x0 + std::max(bar, text.width) + pad, y1 + pad), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::line(m, cv::Point(x0, y1), cv::Point(x0 + bar, y1), cv::Scalar(0, 0, 0), thick);
  cv::line(m, cv::Point(x0, y1), cv::Point(x0, y1 - tick), cv::Scalar(0, 0, 0), thick);
  cv::line(m, cv::Point(x0 + bar, y1), cv::Point(x0 + bar, y1 - tick), cv::Scalar(0, 0, 0), thick);
  cv::putText(m, label, cv::Point(x0, y1 - tick - pad), cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(0, 0, 0), thick,
              cv::LINE_AA);
}

void write_map_yaml(const std::string& yaml_path, const std::string& image_file, const GeoRef& geo,
                    const MapYaml& o) {
  std::string text = o.comment.empty() ? "" : "# " + o.comment + "\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "image: %s\nresolution: %.6f\norigin: [%.6f, %.6f, 0.0]\n", image_file.c_str(),
                geo.resolution, geo.origin_x, geo.origin_y);
  text += buf;
  if (o.thresholds) {
    std::snprintf(buf, sizeof buf, "negate: 0\noccupied_thresh: %.3f\nfree_thresh: %.3f\n", kOccupiedThreshold,
                  kFreeThreshold);
    text += buf;
  }
  write_text_file(yaml_path, text);
}

}  // namespace slam::io
