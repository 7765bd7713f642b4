#include "slam/texture/texture_builder.hpp"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/parallel/parallel.hpp"
#include "slam/io/png_decoder.hpp"

namespace slam::texture {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// CPU time of the calling thread (s).
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Sample {
  long cell;
  std::uint8_t r, g, b;
  float weight;
};

struct FrameResult {
  std::vector<Sample> samples;
  CloudStats cloud;
  std::size_t masked = 0;
  bool floor_found = false;
  std::vector<ColorPoint> floor_world, cloud_world;  // export_3d only
  CameraRays rays;                                   // export_3d only
  double cpu_seconds = 0;                            // of process_frame on its worker
};

/// Body to world in place, with the pose's rotation applied by hand (hot path).
void to_world_in_place(std::vector<ColorPoint>& points, const mrpt::poses::CPose3D& pose) {
  const auto& R = pose.getRotationMatrix();
  const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2),
               r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  const double tx = pose.x(), ty = pose.y(), tz = pose.z();
  for (auto& p : points) {
    const double x = p.x, y = p.y, z = p.z;
    p.x = static_cast<float>(r00 * x + r01 * y + r02 * z + tx);
    p.y = static_cast<float>(r10 * x + r11 * y + r12 * z + ty);
    p.z = static_cast<float>(r20 * x + r21 * y + r22 * z + tz);
  }
}

std::vector<ColorPoint> to_world(std::vector<ColorPoint> body, const mrpt::poses::CPose3D& pose) {
  to_world_in_place(body, pose);
  return body;
}

/// The frame's two images, into the caller's (reused) buffers; a disparity
/// image of another size than the camera's is an error naming the file.
void read_frame_images(const FrameJob& job, const TextureOptions& o, io::DepthImage16& disparity, io::ColorImage& rgb) {
  io::read_depth_frame(job.disparity_path, disparity);
  if (disparity.width != o.kinect.width || disparity.height != o.kinect.height)
    io::fail(job.disparity_path, "disparity image is " + std::to_string(disparity.width) + "x" +
                                     std::to_string(disparity.height) + ", expected " +
                                     std::to_string(o.kinect.width) + "x" + std::to_string(o.kinect.height));
  io::read_color_frame(job.rgb_path, rgb);
}

/// The fused fast path of the RANSAC floor: classify, project onto the plane,
/// go to world and pick the cell in one pass, with the same arithmetic as
/// select_floor + to_world_in_place (so the same samples). Calls
/// add_sample(point, world x, world y) per inlier; returns how many there were.
template <class AddSample>
std::size_t paint_plane_inliers(const std::vector<ColorPoint>& body, const mrpt::poses::CPose3D& body_in_world,
                                const FloorOptions& fo, AddSample&& add_sample) {
  const FloorPlane plane = fit_floor_plane(body, fo);
  if (!plane.found) return 0;
  const auto& R = body_in_world.getRotationMatrix();
  const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
  const double tx = body_in_world.x(), ty = body_in_world.y();
  std::size_t inliers = 0;
  for (const auto& p : body) {
    const double dist = plane.nx * p.x + plane.ny * p.y + plane.nz * p.z + plane.d;
    if (std::abs(dist) >= fo.distance) continue;
    ++inliers;
    const double x = static_cast<float>(p.x - dist * plane.nx);
    const double y = static_cast<float>(p.y - dist * plane.ny);
    const double z = static_cast<float>(p.z - dist * plane.nz);
    const float wx = static_cast<float>(r00 * x + r01 * y + r02 * z + tx);
    const float wy = static_cast<float>(r10 * x + r11 * y + r12 * z + ty);
    add_sample(p, wx, wy);
  }
  return inliers;
}

FrameResult process_frame(const FrameJob& job, const TextureOptions& o, const TextureMap& map,
                          const std::vector<std::uint8_t>& paintable) {
  const double cpu0 = thread_cpu_seconds();
  // Per-thread images: their buffers are reused from frame to frame.
  thread_local io::DepthImage16 disparity;
  thread_local io::ColorImage rgb;
  read_frame_images(job, o, disparity, rgb);
  FrameResult r;
  thread_local std::vector<ColorPoint> body, floor;
  body_cloud(disparity, rgb, o.kinect, o.cloud, body, &r.cloud, o.rgb_motion_compensation ? &job.rgb_motion : nullptr);
  auto add_sample = [&](const ColorPoint& p, double wx, double wy) {
    const long cell = map.cell_of(wx, wy);
    if (cell < 0) return;
    if (!paintable.empty() && !paintable[static_cast<std::size_t>(cell)]) {
      ++r.masked;
      return;
    }
    const float w = o.weight_by_distance ? 1.0f / std::max(0.25f, p.depth * p.depth) : 1.0f;
    r.samples.push_back({cell, p.r, p.g, p.b, w});
  };
  if (o.floor.method == "ransac" && !o.export_3d) {
    r.samples.reserve(body.size());
    const std::size_t inliers = paint_plane_inliers(body, job.body_in_world, o.floor, add_sample);
    r.floor_found = inliers > 0 && inliers >= static_cast<std::size_t>(o.floor.min_inliers);
    if (!r.floor_found) {
      r.samples.clear();
      r.masked = 0;
    }
    r.cpu_seconds = thread_cpu_seconds() - cpu0;
    return r;
  }
  select_floor(body, job.body_in_world, o.floor, floor);
  to_world_in_place(floor, job.body_in_world);
  r.floor_found = !floor.empty();
  r.samples.reserve(floor.size());
  for (const auto& p : floor) add_sample(p, p.x, p.y);
  if (o.export_3d) {
    r.floor_world = voxel_downsample(floor, o.voxel_leaf);
    r.cloud_world = voxel_downsample(to_world(body, job.body_in_world), o.voxel_leaf);
    // One ray per octree voxel is enough, and ray casting is the costly part of the 3-D export.
    const auto cam = (job.body_in_world + o.kinect.optical_in_body());
    r.rays = cast_camera_rays(voxel_downsample(r.cloud_world, o.octomap.resolution), {cam.x(), cam.y(), cam.z()},
                              o.octomap);
  }
  r.cpu_seconds = thread_cpu_seconds() - cpu0;
  return r;
}

}  // namespace

struct TextureBuilder::Scene3d {
  explicit Scene3d(const TextureOptions& o) : floor(o.voxel_leaf), cloud(o.voxel_leaf), octomap(o.octomap) {}
  VoxelCloud floor, cloud;
  OctomapBuilder octomap;
};

TextureBuilder::TextureBuilder(const io::GeoRef& geo, const TextureOptions& options)
    : options_(options), map_(geo) {
  if (options_.floor.method != "ransac" && options_.floor.method != "height")
    throw std::invalid_argument("floor method must be ransac or height, not " + options_.floor.method);
  if (options_.export_3d) scene_ = std::make_unique<Scene3d>(options_);
}

TextureBuilder::~TextureBuilder() = default;

void TextureBuilder::set_paint_mask(std::vector<std::uint8_t> paintable) {
  const auto& g = map_.geo();
  if (!paintable.empty() && paintable.size() != static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height))
    throw std::invalid_argument("paint mask has " + std::to_string(paintable.size()) + " cells, the texture map " +
                                std::to_string(static_cast<std::size_t>(g.width) * g.height));
  paintable_ = std::move(paintable);
}

void TextureBuilder::add_frames(const std::vector<FrameJob>& jobs, const std::function<void(std::size_t)>& progress,
                                const std::atomic<bool>* stop) {
  const auto t0 = Clock::now();
  std::size_t done = 0;
  auto merge = [&](const FrameResult& r) {
    const double cpu0 = thread_cpu_seconds();
    for (const auto& s : r.samples) map_.add(s.cell, s.r, s.g, s.b, s.weight);
    ++stats_.frames;
    stats_.frames_without_floor += !r.floor_found;
    stats_.floor_points += r.samples.size();
    stats_.masked_samples += r.masked;
    stats_.cloud.add(r.cloud);
    if (scene_) {
      const auto t3 = Clock::now();
      scene_->floor.add(r.floor_world);
      scene_->cloud.add(r.cloud_world);
      scene_->octomap.insert(r.rays);
      stats_.export_3d_seconds += seconds_since(t3);
    }
    stats_.frames_cpu_seconds += r.cpu_seconds + (thread_cpu_seconds() - cpu0);
    if (progress) progress(++done);
  };
  // Frames are processed in parallel and merged one at a time in frame order,
  // so the map does not depend on the thread count; a few frames per thread
  // in flight bound the memory.
  const auto in_flight = 4 * static_cast<std::size_t>(parallel::current_threads());
  parallel::ordered(jobs.size(), in_flight, [&](std::size_t i) -> parallel::Merge {
    auto r = std::make_shared<const FrameResult>(process_frame(jobs[i], options_, map_, paintable_));
    return [&merge, r] { merge(*r); };
  }, stop);
  stats_.frames_seconds += seconds_since(t0);
}

void TextureBuilder::add_lidar(const std::vector<mrpt::obs::CObservation2DRangeScan::Ptr>& scans,
                               const std::vector<io::TumPose>& trajectory) {
  if (!scene_) return;
  const auto t0 = Clock::now();
  const auto step = static_cast<std::size_t>(std::max(1, options_.lidar_scan_step));
  for (std::size_t k = 0; k < scans.size(); k += step) {
    const auto& s = *scans[k];
    mrpt::poses::CPose3D robot;
    if (!pose_at(trajectory, io::to_seconds(s.timestamp), robot)) continue;
    const auto lidar = robot + s.sensorPose;
    std::vector<mrpt::math::TPoint3D> ends;
    for (std::size_t b = 0; b < s.getScanSize(); ++b) {
      if (!s.getScanRangeValidity(b)) continue;
      const double r = s.getScanRange(b), a = s.getScanAngle(b);
      ends.push_back(lidar.composePoint(mrpt::math::TPoint3D(r * std::cos(a), r * std::sin(a), 0)));
    }
    scene_->octomap.insert_lidar(ends, {lidar.x(), lidar.y(), lidar.z()});
    ++stats_.lidar_scans;
  }
  stats_.export_3d_seconds += seconds_since(t0);
}

void TextureBuilder::write_3d(const std::string& dir) {
  if (!scene_) return;
  const auto t0 = Clock::now();
  const auto d = std::filesystem::path(dir);
  write_pcd((d / "floor.pcd").string(), scene_->floor.points());
  write_pcd((d / "cloud.pcd").string(), scene_->cloud.points());
  scene_->octomap.write((d / "map.bt").string(), (d / "map_color.ot").string());
  write_3d_seconds_ = seconds_since(t0);
}

}  // namespace slam::texture
