#include "slam/texture/cloud_export.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"

namespace slam::texture {
namespace {

pcl::PointCloud<pcl::PointXYZRGB>::Ptr to_pcl(const std::vector<ColorPoint>& points) {
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZRGB>);
  cloud->reserve(points.size());
  for (const auto& p : points) {
    pcl::PointXYZRGB q(p.r, p.g, p.b);
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    cloud->push_back(q);
  }
  return cloud;
}

}  // namespace

std::vector<ColorPoint> voxel_downsample(const std::vector<ColorPoint>& points, double leaf) {
  if (points.empty() || !(leaf > 0)) return points;
  const auto cloud = to_pcl(points);
  pcl::VoxelGrid<pcl::PointXYZRGB> grid;
  grid.setInputCloud(cloud);
  const auto l = static_cast<float>(leaf);
  grid.setLeafSize(l, l, l);
  pcl::PointCloud<pcl::PointXYZRGB> out;
  grid.filter(out);
  std::vector<ColorPoint> result;
  result.reserve(out.size());
  for (const auto& q : out) {
    ColorPoint p;
    p.x = q.x;
    p.y = q.y;
    p.z = q.z;
    p.r = q.r;
    p.g = q.g;
    p.b = q.b;
    result.push_back(p);
  }
  return result;
}

void VoxelCloud::add(const std::vector<ColorPoint>& points) {
  points_.insert(points_.end(), points.begin(), points.end());
  if (points_.size() > 2 * compact_size_ + 1'000'000) {
    points_ = voxel_downsample(points_, leaf_);
    compact_size_ = points_.size();
  }
}

const std::vector<ColorPoint>& VoxelCloud::points() {
  if (points_.size() != compact_size_) {
    points_ = voxel_downsample(points_, leaf_);
    compact_size_ = points_.size();
  }
  return points_;
}

void write_pcd(const std::string& path, const std::vector<ColorPoint>& points) {
  const auto cloud = to_pcl(points);
  cloud->width = static_cast<std::uint32_t>(cloud->size());
  cloud->height = 1;
  io::AtomicFile file(path);
  // PCL refuses to write an empty cloud; an empty map is still a valid result.
  if (cloud->empty()) {
    io::write_text_file(file.temp_path(),
                        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\n"
                        "TYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA binary\n");
  } else if (pcl::io::savePCDFileBinary(file.temp_path(), *cloud) != 0) {
    io::fail(path, "cannot write the point cloud");
  }
  file.commit();
}

}  // namespace slam::texture
