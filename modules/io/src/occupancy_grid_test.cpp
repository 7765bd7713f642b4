#include "slam/io/occupancy_grid.hpp"

#include <gtest/gtest.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/io/CFileOutputStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/serialization/CArchive.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/io/map_image.hpp"
#include "test_support.hpp"

namespace slam::io {
namespace {

namespace fs = std::filesystem;

// A 4 x 3 m map at 5 cm from (-1, -0.5): a wall along y = 1 m, free below it.
mrpt::maps::COccupancyGridMap2D sample_map() {
  mrpt::maps::COccupancyGridMap2D m(-1.0f, 3.0f, -0.5f, 2.5f, 0.05f);
  for (unsigned i = 0; i < m.getSizeX(); ++i) {
    m.setCell(static_cast<int>(i), m.y2idx(1.02f), 0.05f);  // p(free) 0.05: occupied
    for (int j = 0; j < m.y2idx(1.02f); ++j) m.setCell(static_cast<int>(i), j, 0.9f);
  }
  return m;
}

void save(const std::string& path, const mrpt::maps::COccupancyGridMap2D& m, bool gz) {
  if (gz) {
    mrpt::io::CFileGZOutputStream out(path);
    mrpt::serialization::archiveFrom(out) << m;
  } else {
    mrpt::io::CFileOutputStream out(path);
    mrpt::serialization::archiveFrom(out) << m;
  }
}

std::string error_of(const std::string& path) {
  try {
    read_occupancy_grid(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OccupancyGrid, ReadsAnMrptGridmapGzipOrPlain) {
  const std::string dir = test::temp_dir("gridmap");
  for (const bool gz : {true, false}) {
    const std::string path = dir + (gz ? "/map.gridmap" : "/plain.gridmap");
    save(path, sample_map(), gz);
    const OccupancyGrid g = read_occupancy_grid(path);
    EXPECT_EQ(g.source, path);
    EXPECT_NEAR(g.resolution, 0.05, 1e-6);
    EXPECT_NEAR(g.origin_x, -1.0, 1e-6);
    EXPECT_NEAR(g.origin_y, -0.5, 1e-6);
    EXPECT_EQ(g.width, 80);
    EXPECT_EQ(g.height, 60);
    const int wall = static_cast<int>((1.02 - g.origin_y) / g.resolution);
    EXPECT_NEAR(g.at(10, wall), 0.95, 0.01);      // occupied
    EXPECT_NEAR(g.at(10, wall - 5), 0.1, 0.01);   // free
    EXPECT_NEAR(g.at(10, wall + 5), 0.5, 0.01);   // never seen
  }
}

TEST(OccupancyGrid, ReadsAMapServerMap) {
  const std::string dir = test::temp_dir("mapserver");
  // 0 occupied, 254 free, 205 unknown; row 0 is the top.
  std::vector<std::uint8_t> px(4 * 3, 205);
  px[0] = 0;                // top-left: occupied
  px[4 * 2 + 3] = 254;      // bottom-right: free
  write_gray_image(dir + "/map.pgm", 4, 3, px);
  GeoRef geo;
  geo.resolution = 0.1;
  geo.origin_x = 2;
  geo.origin_y = -1;
  geo.width = 4;
  geo.height = 3;
  write_map_yaml(dir + "/map.yaml", "map.pgm", geo);
  const OccupancyGrid g = read_occupancy_grid(dir + "/map.yaml");
  EXPECT_EQ(g.width, 4);
  EXPECT_EQ(g.height, 3);
  EXPECT_NEAR(g.resolution, 0.1, 1e-9);
  EXPECT_NEAR(g.origin_x, 2, 1e-9);
  EXPECT_EQ(g.at(0, 2), 1.0f);  // the top row is j = height - 1
  EXPECT_EQ(g.at(3, 0), 0.0f);
  EXPECT_EQ(g.at(1, 1), 0.5f);
  // A rotated map is refused, a missing image named.
  test::write_file(dir + "/rot.yaml", "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 0.5]\n");
  EXPECT_NE(error_of(dir + "/rot.yaml").find("rotated maps"), std::string::npos);
  test::write_file(dir + "/noimg.yaml", "image: gone.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_NE(error_of(dir + "/noimg.yaml").find("gone.pgm' is missing"), std::string::npos);
  // An image in a format OpenCV would sniff for another reader (here a DICOM
  // preamble) is refused by name before cv::imread sees it.
  std::string dicom(128, '\0');
  dicom += "DICM";
  dicom.append(64, '\x01');
  test::write_file(dir + "/scan.dcm", dicom);
  test::write_file(dir + "/dicom.yaml", "image: scan.dcm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_NE(error_of(dir + "/dicom.yaml").find("scan.dcm: map image is not a PGM/PPM, PNG, BMP or JPEG file"),
            std::string::npos)
      << error_of(dir + "/dicom.yaml");
}

TEST(OccupancyGrid, BadFilesNameTheFileAndTheProblem) {
  const std::string dir = test::temp_dir("badmap");
  EXPECT_NE(error_of(dir + "/none.gridmap").find("none.gridmap: map file not found"), std::string::npos);
  test::write_file(dir + "/empty.gridmap", "");
  EXPECT_NE(error_of(dir + "/empty.gridmap").find("map file is empty"), std::string::npos);
  test::write_file(dir + "/text.gridmap", "this is not a map\n");
  EXPECT_NE(error_of(dir + "/text.gridmap").find("text.gridmap: not an MRPT gridmap"), std::string::npos);
  // Another MRPT object is not a map.
  {
    mrpt::io::CFileGZOutputStream out(dir + "/odo.gridmap");
    mrpt::obs::CObservationOdometry odo;
    mrpt::serialization::archiveFrom(out) << odo;
  }
  EXPECT_NE(error_of(dir + "/odo.gridmap").find("not an MRPT COccupancyGridMap2D"), std::string::npos)
      << error_of(dir + "/odo.gridmap");
  // A gridmap cut short.
  save(dir + "/whole.gridmap", sample_map(), false);
  {
    std::ifstream in(dir + "/whole.gridmap", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir + "/cut.gridmap", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_NE(error_of(dir + "/cut.gridmap").find("cut.gridmap: not an MRPT gridmap"), std::string::npos)
      << error_of(dir + "/cut.gridmap");
  // A header that asks for a huge grid is refused before anything is allocated.
  {
    std::ifstream in(dir + "/whole.gridmap", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    const std::size_t floats = 1 + 31 + 1 + 1 + 8;  // name, version, bits, sizes
    const float huge = 1e5f;
    std::memcpy(&bytes[floats + 4], &huge, 4);  // x_max
    std::memcpy(&bytes[floats + 12], &huge, 4);  // y_max
    std::ofstream(dir + "/huge.gridmap", std::ios::binary) << bytes;
  }
  EXPECT_NE(error_of(dir + "/huge.gridmap").find("more than 400 million cells"), std::string::npos)
      << error_of(dir + "/huge.gridmap");
  // A cut gzip stream.
  save(dir + "/whole.gz.gridmap", sample_map(), true);
  {
    std::ifstream in(dir + "/whole.gz.gridmap", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir + "/cutgz.gridmap", std::ios::binary) << bytes.substr(0, bytes.size() - 20);
  }
  EXPECT_NE(error_of(dir + "/cutgz.gridmap").find("truncated or corrupt gzip"), std::string::npos)
      << error_of(dir + "/cutgz.gridmap");
  // Neither extension.
  test::write_file(dir + "/map.png", "x");
  EXPECT_NE(error_of(dir + "/map.png").find("not a map file this program reads"), std::string::npos);
  EXPECT_NE(error_of(dir).find("is a folder"), std::string::npos);
}

}  // namespace
}  // namespace slam::io
