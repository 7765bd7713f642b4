// texture_error: compares a texture map (texture.yaml + RGBA texture.png, as
// slam_app writes it) with the simulator's true floor colour
// (ground_truth/floor_texture.yaml + .png) over the cells the texture covers.
// Reports the mean absolute colour error per channel at the map's own
// placement and at the best-aligning shift within +-max_shift metres (a
// systematic offset shows up as a non-zero best shift).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct MapFile {
  cv::Mat image;  // BGR or BGRA
  double resolution = 0, origin_x = 0, origin_y = 0;
};

[[noreturn]] void die(const std::string& msg) {
  std::fprintf(stderr, "texture_error: %s\n", msg.c_str());
  std::exit(1);
}

MapFile read_map(const std::string& yaml) {
  std::ifstream f(yaml);
  if (!f) die(yaml + ": cannot open");
  MapFile m;
  std::string line, image;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, colon);
    std::string value = line.substr(colon + 1);
    if (key == "image") {
      std::istringstream(value) >> image;
    } else if (key == "resolution") {
      m.resolution = std::stod(value);
    } else if (key == "origin") {
      for (auto& c : value)
        if (c == '[' || c == ']' || c == ',') c = ' ';
      std::istringstream(value) >> m.origin_x >> m.origin_y;
    }
  }
  if (image.empty() || !(m.resolution > 0)) die(yaml + ": needs image and resolution");
  const auto dir = yaml.find('/') == std::string::npos ? std::string() : yaml.substr(0, yaml.rfind('/') + 1);
  m.image = cv::imread(image[0] == '/' ? image : dir + image, cv::IMREAD_UNCHANGED);
  if (m.image.empty()) die(dir + image + ": cannot read the image");
  if (m.image.depth() != CV_8U || (m.image.channels() != 3 && m.image.channels() != 4))
    die(dir + image + ": expected an 8-bit colour image");
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7 && argc != 11) {
    std::fprintf(stderr,
                 "usage: texture_error TEXTURE.yaml TRUTH.yaml MAX_SHIFT_M X Y YAW [x0 y0 x1 y1]\n"
                 "  X Y YAW: pose of the texture's frame in the truth's frame (0 0 0 for a texture\n"
                 "  made with ground-truth poses; the true start pose for one made with the estimate)\n"
                 "  x0 y0 x1 y1: compare only cells whose centre lies in this rectangle (truth frame),\n"
                 "  and report the fraction of its cells the texture covers\n");
    return 2;
  }
  const MapFile tex = read_map(argv[1]);
  const MapFile truth = read_map(argv[2]);
  const double max_shift = std::stod(argv[3]);
  const double fx = std::stod(argv[4]), fy = std::stod(argv[5]), fyaw = std::stod(argv[6]);
  const double cs = std::cos(fyaw), sn = std::sin(fyaw);
  const bool region = argc == 11;
  const double rx0 = region ? std::stod(argv[7]) : 0, ry0 = region ? std::stod(argv[8]) : 0;
  const double rx1 = region ? std::stod(argv[9]) : 0, ry1 = region ? std::stod(argv[10]) : 0;
  std::size_t region_cells = 0;
  // Integral image of the truth: its mean over any texture cell in O(1).
  cv::Mat truth_bgr;
  if (truth.image.channels() == 4) {
    cv::Mat ch[4];
    cv::split(truth.image, ch);
    cv::merge(ch, 3, truth_bgr);
  } else {
    truth_bgr = truth.image;
  }
  cv::Mat integral;
  cv::integral(truth_bgr, integral, CV_64F);
  const int tw = truth_bgr.cols, th = truth_bgr.rows;

  struct Cell {
    double x, y;  // centre, truth frame
    double bgr[3];
  };
  std::vector<Cell> cells;
  const bool has_alpha = tex.image.channels() == 4;
  for (int r = 0; r < tex.image.rows; ++r)
    for (int c = 0; c < tex.image.cols; ++c) {
      const auto* p = tex.image.ptr<std::uint8_t>(r) + c * tex.image.channels();
      const double mx = tex.origin_x + (c + 0.5) * tex.resolution;
      const double my = tex.origin_y + (tex.image.rows - r - 0.5) * tex.resolution;
      const double x = fx + cs * mx - sn * my, y = fy + sn * mx + cs * my;
      if (region) {
        if (x < rx0 || x > rx1 || y < ry0 || y > ry1) continue;
        ++region_cells;
      }
      if (has_alpha && p[3] == 0) continue;
      cells.push_back({x, y, {double(p[0]), double(p[1]), double(p[2])}});
    }

  // Error at shift (sx, sy) metres: the truth window (a texture cell, axis-aligned
  // in the truth frame) is moved by the shift.
  const double half = 0.5 * tex.resolution;
  auto error = [&](double sx, double sy, double out[3], std::size_t& n) {
    out[0] = out[1] = out[2] = 0;
    n = 0;
    for (const auto& cell : cells) {
      const int c0 = static_cast<int>(std::lround((cell.x + sx - half - truth.origin_x) / truth.resolution));
      const int c1 = static_cast<int>(std::lround((cell.x + sx + half - truth.origin_x) / truth.resolution));
      const int top = static_cast<int>(std::lround(th - (cell.y + sy + half - truth.origin_y) / truth.resolution));
      const int bottom = static_cast<int>(std::lround(th - (cell.y + sy - half - truth.origin_y) / truth.resolution));
      if (c0 < 0 || top < 0 || c1 > tw || bottom > th || c1 <= c0 || bottom <= top) continue;
      const double area = double(c1 - c0) * (bottom - top);
      const auto& a = integral.at<cv::Vec3d>(top, c0);
      const auto& b = integral.at<cv::Vec3d>(top, c1);
      const auto& c = integral.at<cv::Vec3d>(bottom, c0);
      const auto& d = integral.at<cv::Vec3d>(bottom, c1);
      for (int k = 0; k < 3; ++k) out[k] += std::abs(cell.bgr[k] - (d[k] - b[k] - c[k] + a[k]) / area);
      ++n;
    }
    for (int k = 0; k < 3; ++k) out[k] = n ? out[k] / n : NAN;
  };

  double e0[3];
  std::size_t n0 = 0;
  error(0, 0, e0, n0);
  double best[3] = {e0[0], e0[1], e0[2]}, best_sx = 0, best_sy = 0;
  const int steps = static_cast<int>(std::floor(max_shift / truth.resolution + 1e-9));
  for (int i = -steps; i <= steps; ++i)
    for (int j = -steps; j <= steps; ++j) {
      double e[3];
      std::size_t n = 0;
      error(i * truth.resolution, j * truth.resolution, e, n);
      if (n * 10 < n0 * 9) continue;  // the shift must not drop many cells
      if (e[0] + e[1] + e[2] < best[0] + best[1] + best[2]) {
        best[0] = e[0], best[1] = e[1], best[2] = e[2];
        best_sx = i * truth.resolution;
        best_sy = j * truth.resolution;
      }
    }
  // JSON, channels reported R G B.
  std::printf(
      "{\"cells\":%zu,\"cells_compared\":%zu,\"mae_rgb\":[%.2f,%.2f,%.2f],\"mae\":%.2f,"
      "\"best_shift_m\":[%.3f,%.3f],\"best_shift_cells\":%.2f,\"mae_at_best_shift\":%.2f",
      cells.size(), n0, e0[2], e0[1], e0[0], (e0[0] + e0[1] + e0[2]) / 3, best_sx, best_sy,
      std::hypot(best_sx, best_sy) / tex.resolution, (best[0] + best[1] + best[2]) / 3);
  if (region) std::printf(",\"coverage\":%.3f", region_cells ? double(cells.size()) / double(region_cells) : 0.0);
  std::printf("}\n");
  return 0;
}
