#pragma once
#include <string>
#include <vector>

#include "slam/texture/rgbd_cloud.hpp"

namespace slam::texture {

/// One point per occupied `leaf`-sized voxel: the centroid, colours averaged
/// (PCL's VoxelGrid; voxels are aligned to multiples of `leaf`, so
/// downsampling again merges the same voxels).
std::vector<ColorPoint> voxel_downsample(const std::vector<ColorPoint>& points, double leaf);

/// Points gathered over a whole run with bounded memory: the buffer is
/// voxel-downsampled again each time it has doubled since the last time.
class VoxelCloud {
 public:
  explicit VoxelCloud(double leaf) : leaf_(leaf) {}
  void add(const std::vector<ColorPoint>& points);
  /// The downsampled cloud.
  const std::vector<ColorPoint>& points();

 private:
  double leaf_;
  std::vector<ColorPoint> points_;
  std::size_t compact_size_ = 0;  ///< size after the last downsampling
};

/// Binary PCD of pcl::PointXYZRGB, written to a temporary file then renamed.
void write_pcd(const std::string& path, const std::vector<ColorPoint>& points);

}  // namespace slam::texture
