#pragma once
#include <mrpt/math/TPoint3D.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "slam/texture/rgbd_cloud.hpp"

namespace slam::texture {

struct OctomapOptions {
  double resolution = 0.05;
  double max_range = 5.0, lidar_max_range = 10.0;
};

/// OctomapOptions' ini keys ([texture]), each with its one line of doc.
template <class Keys>
void declare_options(Keys& k, OctomapOptions& o) {
  k.add("octomap_resolution", o.resolution, "Leaf size (m) of map.bt and map_color.ot.");
  k.add("octomap_max_range", o.max_range, "Camera rays are cut at this range (m; their end is then free space, not occupied).");
  k.add("octomap_lidar_max_range", o.lidar_max_range, "Lidar rays are cut at this range (m).");
}

/// One camera frame's ray casting (the costly part of an octree update), done
/// on any thread by cast_camera_rays and applied in frame order by insert().
class CameraRays {
 public:
  CameraRays();
  ~CameraRays();
  CameraRays(CameraRays&&) noexcept;
  CameraRays& operator=(CameraRays&&) noexcept;

 private:
  friend class OctomapBuilder;
  friend CameraRays cast_camera_rays(const std::vector<ColorPoint>&, const mrpt::math::TPoint3D&,
                                     const OctomapOptions&);
  struct Keys;
  std::unique_ptr<Keys> keys_;
};

/// Free and occupied cells of camera points seen from `origin` (world frame), cut at max_range.
CameraRays cast_camera_rays(const std::vector<ColorPoint>& world, const mrpt::math::TPoint3D& origin,
                            const OctomapOptions& options);

/// Two octrees built from world-frame measurements: `map.bt` (occupancy, from
/// camera rays and lidar rays) and `map_color.ot` (occupancy from camera rays,
/// with the colours of the points in each occupied leaf averaged).
class OctomapBuilder {
 public:
  explicit OctomapBuilder(const OctomapOptions& options);
  ~OctomapBuilder();
  OctomapBuilder(const OctomapBuilder&) = delete;
  OctomapBuilder& operator=(const OctomapBuilder&) = delete;

  /// Camera points as rays from the camera origin, into both trees.
  void insert_camera(const std::vector<ColorPoint>& world, const mrpt::math::TPoint3D& origin);
  /// The same with the rays already cast (by cast_camera_rays with the same options).
  void insert(const CameraRays& rays);
  /// Lidar endpoints as rays from the lidar, into the occupancy tree.
  void insert_lidar(const std::vector<mrpt::math::TPoint3D>& world, const mrpt::math::TPoint3D& origin);
  std::size_t occupancy_leaves() const;
  /// Writes both trees (temporary file, then rename).
  void write(const std::string& bt_path, const std::string& color_ot_path);

 private:
  struct Trees;
  OctomapOptions options_;
  std::unique_ptr<Trees> trees_;
};

}  // namespace slam::texture
