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
