#include "texture_score.hpp"

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace slam::bench {

MapImage read_map_image(const std::string& yaml) {
  std::ifstream f(yaml);
  if (!f) throw std::runtime_error(yaml + ": cannot open");
  MapImage m;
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
  if (image.empty() || !(m.resolution > 0)) throw std::runtime_error(yaml + ": needs image and resolution");
  const auto slash = yaml.rfind('/');
  const std::string dir = slash == std::string::npos ? std::string() : yaml.substr(0, slash + 1);
  const std::string path = image[0] == '/' ? image : dir + image;
  const cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (img.empty()) throw std::runtime_error(path + ": cannot read the image");
  if (img.depth() != CV_8U || (img.channels() != 1 && img.channels() != 3 && img.channels() != 4))
    throw std::runtime_error(path + ": expected an 8-bit grey or colour image");
  if (img.channels() == 1) {
    cv::cvtColor(img, m.bgr, cv::COLOR_GRAY2BGR);
    m.seen = cv::Mat(img.rows, img.cols, CV_8U, cv::Scalar(255));
  } else if (img.channels() == 4) {
    cv::Mat ch[4];
    cv::split(img, ch);
    cv::merge(ch, 3, m.bgr);
    m.seen = ch[3];
  } else {
    m.bgr = img;
    m.seen = cv::Mat(img.rows, img.cols, CV_8U, cv::Scalar(255));
  }
  return m;
}

namespace {

struct Cell {
  double x, y;  // centre, truth frame
  double bgr[3];
  int row, col;  // in the texture
};

bool on_floor(const MapImage& f, double x, double y) {
  const int c = static_cast<int>(std::floor((x - f.origin_x) / f.resolution));
  const int r = f.bgr.rows - 1 - static_cast<int>(std::floor((y - f.origin_y) / f.resolution));
  return c >= 0 && r >= 0 && c < f.bgr.cols && r < f.bgr.rows && f.bgr.at<cv::Vec3b>(r, c)[0] == 254;
}

/// The painted texture cells to compare, placed in the truth frame by `frame`;
/// counts the region's cells and the painted cells off the true floor.
std::vector<Cell> cells_to_compare(const MapImage& tex, const mrpt::poses::CPose2D& frame, const ScoreOptions& o,
                                   std::size_t& region_cells, std::size_t& off_floor) {
  const double cs = std::cos(frame.phi()), sn = std::sin(frame.phi());
  std::vector<Cell> cells;
  for (int r = 0; r < tex.bgr.rows; ++r)
    for (int c = 0; c < tex.bgr.cols; ++c) {
      const double mx = tex.origin_x + (c + 0.5) * tex.resolution;
      const double my = tex.origin_y + (tex.bgr.rows - r - 0.5) * tex.resolution;
      const double x = frame.x() + cs * mx - sn * my, y = frame.y() + sn * mx + cs * my;
      if (o.region) {
        if (x < o.x0 || x > o.x1 || y < o.y0 || y > o.y1) continue;
        ++region_cells;
      }
      if (o.floor && !on_floor(*o.floor, x, y)) {
        off_floor += tex.seen.at<std::uint8_t>(r, c) != 0;
        continue;
      }
      if (!tex.seen.at<std::uint8_t>(r, c)) continue;
      const auto& p = tex.bgr.at<cv::Vec3b>(r, c);
      cells.push_back({x, y, {double(p[0]), double(p[1]), double(p[2])}, r, c});
    }
  return cells;
}

/// Mean absolute error per channel (BGR) at shift (sx, sy) metres: the truth
/// window (a texture cell, axis-aligned in the truth frame) moved by the
/// shift, its mean from the truth's integral image; `n` cells compared.
void shifted_error(const std::vector<Cell>& cells, const MapImage& truth, const cv::Mat& integral, double half, double sx,
                   double sy, double out[3], std::size_t& n, cv::Mat* per_cell = nullptr) {
  const int tw = truth.bgr.cols, th = truth.bgr.rows;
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
    double sum = 0;
    for (int k = 0; k < 3; ++k) {
      const double e = std::abs(cell.bgr[k] - (d[k] - b[k] - c[k] + a[k]) / area);
      out[k] += e;
      sum += e;
    }
    if (per_cell) per_cell->at<float>(cell.row, cell.col) = static_cast<float>(sum / 3);
    ++n;
  }
  for (int k = 0; k < 3; ++k) out[k] = n ? out[k] / double(n) : NAN;
}

}  // namespace

Score score_texture(const MapImage& tex, const MapImage& truth, const mrpt::poses::CPose2D& frame,
                    const ScoreOptions& o, cv::Mat* error_image) {
  // Integral image of the truth: its mean over any window in O(1).
  cv::Mat integral;
  cv::integral(truth.bgr, integral, CV_64F);
  std::size_t region_cells = 0, off_floor = 0;
  const std::vector<Cell> cells = cells_to_compare(tex, frame, o, region_cells, off_floor);
  const double half = 0.5 * tex.resolution;
  auto error = [&](double sx, double sy, double out[3], std::size_t& n, cv::Mat* per_cell = nullptr) {
    shifted_error(cells, truth, integral, half, sx, sy, out, n, per_cell);
  };

  Score s;
  s.cells = cells.size();
  s.off_floor = off_floor;
  double e0[3];
  if (error_image) *error_image = cv::Mat(tex.bgr.rows, tex.bgr.cols, CV_32F, cv::Scalar(NAN));
  error(0, 0, e0, s.compared, error_image);
  s.mae_rgb[0] = e0[2], s.mae_rgb[1] = e0[1], s.mae_rgb[2] = e0[0];
  s.mae = (e0[0] + e0[1] + e0[2]) / 3;
  double best = e0[0] + e0[1] + e0[2];
  const int steps = static_cast<int>(std::floor(o.max_shift / truth.resolution + 1e-9));
  for (int i = -steps; i <= steps; ++i)
    for (int j = -steps; j <= steps; ++j) {
      double e[3];
      std::size_t n = 0;
      error(i * truth.resolution, j * truth.resolution, e, n);
      if (n * 10 < s.compared * 9) continue;  // the shift must not drop many cells
      if (e[0] + e[1] + e[2] < best) {
        best = e[0] + e[1] + e[2];
        s.best_shift_x = i * truth.resolution;
        s.best_shift_y = j * truth.resolution;
      }
    }
  s.mae_at_best_shift = std::isnan(best) ? NAN : best / 3;
  if (o.region) s.coverage = region_cells ? double(cells.size()) / double(region_cells) : 0.0;
  return s;
}

}  // namespace slam::bench
