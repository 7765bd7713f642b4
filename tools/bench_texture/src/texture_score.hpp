#pragma once
// Colour error of a texture map (slam_app's texture.yaml + RGBA texture.png)
// against the simulator's true floor colour (ground_truth/floor_texture.*),
// with the texture placed in the truth's frame by a given SE(2) pose.
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <opencv2/core.hpp>
#include <string>

namespace slam::bench {

/// A map_server-style image: BGR pixels (grey images are expanded), which pixels are valid (alpha != 0),
/// and where it lies (origin = lower-left corner of the lower-left pixel).
struct MapImage {
  cv::Mat bgr;   ///< CV_8UC3
  cv::Mat seen;  ///< CV_8U, non-zero where the pixel holds a colour
  double resolution = 0, origin_x = 0, origin_y = 0;
};

/// Reads YAML + image; throws std::runtime_error naming the file.
MapImage read_map_image(const std::string& yaml_path);

struct ScoreOptions {
  double max_shift = 0.15;  ///< m; also search the best-aligning shift within +-this
  bool region = false;      ///< compare only cells whose centre (truth frame) lies in [x0,x1]x[y0,y1]
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  /// The true occupancy map (map_server trinary, 254 = free): compare only cells whose centre lies
  /// on its free floor, and count the painted cells that do not (on walls, obstacles, beyond walls).
  const MapImage* floor = nullptr;
};

struct Score {
  std::size_t cells = 0;     ///< texture cells with a colour (in the region, on the true floor)
  std::size_t off_floor = 0;  ///< with a floor map: painted cells whose centre is not on the free floor
  std::size_t compared = 0;  ///< of which the truth covers
  double mae_rgb[3] = {0, 0, 0};
  double mae = 0;  ///< mean over channels of the mean absolute error (0-255)
  double best_shift_x = 0, best_shift_y = 0;  ///< m, truth frame
  double mae_at_best_shift = 0;
  double coverage = -1;  ///< with a region: fraction of its cells the texture covers
};

/// The texture's cells placed in the truth's frame by `texture_in_truth`
/// (pose of the texture's frame in the truth's frame) and compared with the
/// truth's mean colour over a texture-cell-sized window at each.
/// `error_image`, if given, gets the mean absolute error of each texture cell at
/// the placement (CV_32F in the texture's grid, NaN where nothing was compared).
Score score_texture(const MapImage& texture, const MapImage& truth, const mrpt::poses::CPose2D& texture_in_truth,
                    const ScoreOptions& options, cv::Mat* error_image = nullptr);

}  // namespace slam::bench
