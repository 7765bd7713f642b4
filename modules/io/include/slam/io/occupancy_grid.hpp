#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace slam::io {

/// A saved 2-D occupancy map, whatever file it came from. Cell (i, j) covers
/// x in [origin_x + i res, origin_x + (i+1) res) and likewise y, j counting
/// up from origin_y.
struct OccupancyGrid {
  double resolution = 0.05;  ///< m per cell
  double origin_x = 0, origin_y = 0;
  int width = 0, height = 0;
  std::vector<float> occupied;  ///< p(occupied) per cell, row-major from (0, 0); 0.5 = never seen
  std::string source;           ///< the file, for messages

  float at(int i, int j) const { return occupied[static_cast<std::size_t>(j) * width + i]; }
};

/// Reads a map by its file name: an MRPT COccupancyGridMap2D (`.gridmap`, as
/// slam_app writes it, gzip or plain), or a ROS map_server map (the `.yaml`
/// beside its image; trinary or scale mode, no rotation). Throws InputError
/// naming the file for a missing, truncated or corrupt file, a file of
/// another kind, or an implausible map (empty, > 400 M cells, resolution
/// outside 1 mm .. 10 m).
OccupancyGrid read_occupancy_grid(const std::string& path);
OccupancyGrid read_gridmap(const std::string& path);
OccupancyGrid read_map_server_yaml(const std::string& path);

}  // namespace slam::io
