#include "slam/io/map_image.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_support.hpp"

using namespace slam;

TEST(MapImage, GeoRefCoversPathsAndBoundsItsSize) {
  io::Polyline l;
  l.xy = {{0, 0}, {10, 5}};
  const auto g = io::fit_georef({l}, 0.05, 1.0);
  EXPECT_DOUBLE_EQ(g.resolution, 0.05);
  EXPECT_DOUBLE_EQ(g.origin_x, -1.0);
  EXPECT_DOUBLE_EQ(g.origin_y, -1.0);
  EXPECT_EQ(g.width, 240);
  EXPECT_EQ(g.height, 140);
  // A path kilometres long gets a coarser canvas, never a giant one.
  l.xy = {{0, 0}, {5000, 100}};
  const auto big = io::fit_georef({l}, 0.02, 1.0, 4096);
  EXPECT_LE(big.width, 4096);
  EXPECT_GT(big.resolution, 1.2);
}

TEST(MapImage, DrawsWhereTheWorldPointIs) {
  io::GeoRef g;
  g.resolution = 0.1;
  g.origin_x = 0;
  g.origin_y = 0;
  g.width = 100;
  g.height = 50;
  io::ColorImage img;
  img.width = g.width;
  img.height = g.height;
  img.rgb.assign(static_cast<std::size_t>(g.width) * g.height * 3, 255);
  io::draw_points(img, g, {{2.05, 1.05}}, {255, 0, 0}, 1);
  // x = 2.05 m -> column 20; y = 1.05 m -> 10 cells up from the bottom -> row 39.
  EXPECT_LT(img.at(20, 39)[1], 128);  // anti-aliased dot, mostly red
  EXPECT_EQ(img.at(80, 10)[1], 255);
  const auto dir = test::temp_dir("map");
  io::write_map_yaml(dir + "/m.yaml", "m.pgm", g);
  std::ifstream f(dir + "/m.yaml");
  const std::string yaml((std::istreambuf_iterator<char>(f)), {});
  EXPECT_NE(yaml.find("image: m.pgm"), std::string::npos);
  EXPECT_NE(yaml.find("origin: [0.000000, 0.000000, 0.0]"), std::string::npos);
}

TEST(MapYaml, OneWriterForOccupancyAndColourMaps) {
  io::GeoRef g;
  g.resolution = 0.05;
  g.origin_x = -1.25;
  g.origin_y = 2.5;
  const auto dir = test::temp_dir("map_yaml");
  auto read = [](const std::string& p) {
    std::ifstream f(p);
    return std::string((std::istreambuf_iterator<char>(f)), {});
  };
  io::write_map_yaml(dir + "/map.yaml", "map.pgm", g);
  EXPECT_EQ(read(dir + "/map.yaml"),
            "image: map.pgm\nresolution: 0.050000\norigin: [-1.250000, 2.500000, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.650\nfree_thresh: 0.196\n");
  io::write_map_yaml(dir + "/t.yaml", "t.png", g, {"colour, alpha 0 = unseen", false});
  EXPECT_EQ(read(dir + "/t.yaml"), "# colour, alpha 0 = unseen\nimage: t.png\nresolution: 0.050000\n"
                                   "origin: [-1.250000, 2.500000, 0.0]\n");
}
