#include "map_outputs.hpp"

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>

#include <cmath>
#include <filesystem>

#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "trajectory_output.hpp"

namespace slam::pipeline {
namespace {

namespace fs = std::filesystem;


// Log-odds of the cell under image pixel (col, row); row 0 is the top.
int cell_at(const rbpf_slam::GridMap& map, const io::GeoRef& g, int col, int row) {
  const int cx = static_cast<int>(std::lround(g.origin_x / g.resolution)) + col;
  const int cy = static_cast<int>(std::lround(g.origin_y / g.resolution)) + (g.height - 1 - row);
  return map.at(cx, cy);
}

// map_server trinary image: 0 occupied, 254 free, 205 unknown.
std::vector<std::uint8_t> trinary(const rbpf_slam::GridMap& map, const io::GeoRef& g) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(g.width) * g.height, 205);
  constexpr double po = io::kOccupiedThreshold, pf = io::kFreeThreshold;
  const double occ = std::log(po / (1 - po)) * rbpf_slam::GridMap::kScale, fre = std::log(pf / (1 - pf)) * rbpf_slam::GridMap::kScale;
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      const int v = cell_at(map, g, c, r);
      px[static_cast<std::size_t>(r) * g.width + c] = v > occ ? 0 : (v < fre ? 254 : 205);
    }
  return px;
}

// Continuous grey (white free, black occupied, mid-grey unknown) as RGB.
io::ColorImage grey_map(const rbpf_slam::GridMap& map, const io::GeoRef& g) {
  io::ColorImage img;
  img.width = g.width;
  img.height = g.height;
  img.rgb.resize(static_cast<std::size_t>(g.width) * g.height * 3);
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      const int v = cell_at(map, g, c, r);
      const double p_occ = 1.0 / (1.0 + std::exp(-v / rbpf_slam::GridMap::kScale));
      const auto grey = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - p_occ)));
      std::uint8_t* px = &img.rgb[(static_cast<std::size_t>(r) * g.width + c) * 3];
      px[0] = px[1] = px[2] = grey;
    }
  return img;
}

// Serialised in memory and written by io::write_gzip_file, which checks every
// write and the close (MRPT's gzip file stream does not check the close).
void write_gridmap(const std::string& path, const rbpf_slam::GridMap& map) {
  mrpt::io::CMemoryStream buffer;
  const auto grid = map.to_mrpt();
  mrpt::serialization::archiveFrom(buffer) << grid;
  io::write_gzip_file(path, std::string_view(static_cast<const char*>(buffer.getRawBufferData()),
                                             static_cast<std::size_t>(buffer.getTotalBytesCount())));
}

}  // namespace

io::GeoRef map_georef(const rbpf_slam::GridMap& map) {
  io::GeoRef g;
  g.resolution = map.resolution();
  int x0 = 0, y0 = 0, x1 = 1, y1 = 1;
  map.bounds(x0, y0, x1, y1);
  g.origin_x = x0 * g.resolution;
  g.origin_y = y0 * g.resolution;
  g.width = x1 - x0;
  g.height = y1 - y0;
  return g;
}

void write_snapshot(const std::string& dir, std::size_t scan, const rbpf_slam::RbpfSlam& slam,
                    const std::vector<odometry::TimedPose>& dead_reckoning) {
  const auto& map = slam.best_map();
  const io::GeoRef g = map_georef(map);
  io::ColorImage img = grey_map(map, g);
  std::vector<std::pair<double, double>> cloud;
  for (const auto& p : slam.particle_poses()) cloud.emplace_back(p.x(), p.y());
  io::draw_polylines(img, g, {polyline(dead_reckoning, {0, 90, 255}), polyline(slam.best_trajectory(), {220, 0, 0})});
  io::draw_points(img, g, cloud, {0, 170, 0}, 1);
  fs::create_directories(dir + "snapshots");
  io::write_color_png(dir + "snapshots/snapshot_" + std::to_string(scan) + ".png", img);
}

io::GeoRef write_map_outputs(const std::string& dir_in, const rbpf_slam::GridMap& map,
                             const std::vector<odometry::TimedPose>& dead_reckoning,
                             const std::vector<odometry::TimedPose>& estimate, std::vector<std::uint8_t>* cells) {
  const std::string dir = dir_in + "/";
  const io::GeoRef g = map_georef(map);
  auto pgm = trinary(map, g);
  io::write_gray_image(dir + "map.pgm", g.width, g.height, pgm);
  if (cells) *cells = std::move(pgm);
  io::write_map_yaml(dir + "map.yaml", "map.pgm", g);
  // map.png is for people: enlarged to read on a screen, the paths drawn at that scale, with a scale bar.
  const int scale = io::view_scale(g);
  const io::GeoRef view = io::scaled(g, scale);
  io::ColorImage img = io::upscale(grey_map(map, g), scale);
  io::draw_polylines(img, view, {polyline(dead_reckoning, {0, 90, 255}, 2), polyline(estimate, {220, 0, 0}, 2)});
  io::draw_scale_bar(img, view);
  io::write_color_png(dir + "map.png", img);
  write_gridmap(dir + "map.gridmap", map);
  return g;
}

void write_path_image(const std::string& path, const std::vector<odometry::TimedPose>& dead_reckoning,
                      const std::vector<odometry::TimedPose>& estimate) {
  std::vector<io::Polyline> lines = {polyline(dead_reckoning, {0, 90, 255}, 2), polyline(estimate, {220, 0, 0}, 2)};
  // About 1 600 pixels on the long side whatever the run's extent (at most 5 mm per pixel).
  const io::GeoRef geo = io::fit_georef(lines, 0.005, 1.0, 1600);
  io::ColorImage img;
  img.width = geo.width;
  img.height = geo.height;
  img.rgb.assign(static_cast<std::size_t>(geo.width) * geo.height * 3, 255);
  io::draw_polylines(img, geo, lines);
  io::draw_scale_bar(img, geo);
  io::write_color_png(path, img);
}

}  // namespace slam::pipeline
