#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "slam/io/map_image.hpp"
#include "slam/io/tum.hpp"
#include "slam/texture/cloud_export.hpp"
#include "slam/texture/floor_filter.hpp"
#include "slam/texture/frame_jobs.hpp"
#include "slam/kinect/kinect_model.hpp"
#include "slam/texture/octomap_export.hpp"
#include "slam/texture/rgbd_cloud.hpp"
#include "slam/texture/texture_map.hpp"

namespace slam::texture {

struct TextureOptions {
  kinect::KinectModel kinect;
  CloudOptions cloud;
  FloorOptions floor;
  bool weight_by_distance = true;
  /// Register each colour pixel where the camera stood at the RGB stamp
  /// (rgbd_cloud.hpp); false: as if both images were taken at the disparity stamp.
  bool rgb_motion_compensation = true;
  bool export_3d = false;  ///< off costs nothing
  double voxel_leaf = 0.02;
  OctomapOptions octomap;
  int lidar_scan_step = 5;
};

/// TextureOptions' ini keys ([texture]), each with its one line of doc.
template <class Keys>
void declare_options(Keys& k, TextureOptions& o) {
  declare_options(k, o.cloud);
  declare_options(k, o.floor);
  k.add("weight_by_distance", o.weight_by_distance, "Weigh colour samples by 1/depth^2 (near views are sharper, pose errors move them less); false = plain mean.");
  k.add("rgb_motion_compensation", o.rgb_motion_compensation, "Register colours where the camera stood at the RGB frame's own stamp (the robot moves between the disparity and RGB stamps); false = as if both were taken at the disparity stamp.");
  k.add("export_3d", o.export_3d, "Also write floor.pcd, cloud.pcd, map.bt and map_color.ot.");
  k.add("voxel_leaf", o.voxel_leaf, "VoxelGrid leaf (m) of floor.pcd and cloud.pcd.");
  declare_options(k, o.octomap);
  k.add("lidar_scan_step", o.lidar_scan_step, "Every n-th lidar scan goes into map.bt (ray casting is costly).");
}

struct TextureStats {
  std::size_t frames = 0;               ///< frames textured
  std::size_t frames_without_floor = 0;
  std::size_t floor_points = 0;         ///< floor samples painted into the map
  std::size_t masked_samples = 0;       ///< floor samples dropped in cells outside the paint mask
  CloudStats cloud;
  std::size_t lidar_scans = 0;          ///< scans inserted into map.bt
  double frames_seconds = 0;            ///< wall time of add_frames, including the 3-D share
  double export_3d_seconds = 0;         ///< of which the 3-D gathering (clouds, octrees) on the merging thread
  double frames_cpu_seconds = 0;        ///< CPU time of add_frames summed over its threads (decode, fit, merge)
};

/// Textures the floor from RGB-D frames: per frame (in parallel, on the
/// caller's slam::parallel arena) load the images, back-project, pick the
/// floor, move it to the world; then merge frame by frame in order into the
/// texture map (and the 3-D exports), so the result does not depend on the
/// thread count.
class TextureBuilder {
 public:
  TextureBuilder(const io::GeoRef& geo, const TextureOptions& options);
  ~TextureBuilder();

  /// Paint only cells whose entry is non-zero (row-major like TextureMap's cells,
  /// geo.width * geo.height entries), e.g. the cells an occupancy map calls
  /// free: a floor sample that a pose error throws into a wall or beyond it is
  /// dropped instead of streaking there. Call before add_frames.
  void set_paint_mask(std::vector<std::uint8_t> paintable);

  /// Throws io::InputError naming the image for unreadable or mis-sized images.
  /// `progress(done)` runs with the in-order merge, one call at a time; a set `stop` ends early.
  void add_frames(const std::vector<FrameJob>& jobs, const std::function<void(std::size_t)>& progress = {},
                  const std::atomic<bool>* stop = nullptr);
  /// Lidar endpoints at each scan's own pose (trajectory + scan sensorPose) into map.bt.
  void add_lidar(const std::vector<mrpt::obs::CObservation2DRangeScan::Ptr>& scans,
                 const std::vector<io::TumPose>& trajectory);

  const TextureMap& map() const { return map_; }
  const TextureStats& stats() const { return stats_; }
  /// floor.pcd, cloud.pcd, map.bt, map_color.ot into `dir` (export_3d only).
  void write_3d(const std::string& dir);
  double write_3d_seconds() const { return write_3d_seconds_; }

 private:
  struct Scene3d;
  TextureOptions options_;
  TextureMap map_;
  TextureStats stats_;
  std::unique_ptr<Scene3d> scene_;
  std::vector<std::uint8_t> paintable_;  ///< empty: every cell
  double write_3d_seconds_ = 0;
};

}  // namespace slam::texture
