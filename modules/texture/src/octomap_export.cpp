#include "slam/texture/octomap_export.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <sstream>
#include <tuple>

#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"

namespace slam::texture {

struct OctomapBuilder::Trees {
  explicit Trees(double res) : occupancy(res), color(res) {}
  octomap::OcTree occupancy;
  octomap::ColorOcTree color;
};

OctomapBuilder::OctomapBuilder(const OctomapOptions& options)
    : options_(options), trees_(std::make_unique<Trees>(options.resolution)) {}
OctomapBuilder::~OctomapBuilder() = default;

struct CameraRays::Keys {
  std::vector<octomap::OcTreeKey> free_cells, occupied_cells;
  struct Colour {
    octomap::OcTreeKey key;
    std::uint8_t r, g, b;
  };
  std::vector<Colour> colours;  ///< in point order
};

CameraRays::CameraRays() = default;
CameraRays::~CameraRays() = default;
CameraRays::CameraRays(CameraRays&&) noexcept = default;
CameraRays& CameraRays::operator=(CameraRays&&) noexcept = default;

namespace {

std::vector<octomap::OcTreeKey> sorted(const octomap::KeySet& set) {
  std::vector<octomap::OcTreeKey> v(set.begin(), set.end());
  // A fixed order, whatever order the hash set (or OctoMap's OpenMP ray casting) produced.
  std::sort(v.begin(), v.end(), [](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
    return std::tie(a[0], a[1], a[2]) < std::tie(b[0], b[1], b[2]);
  });
  return v;
}

}  // namespace

CameraRays cast_camera_rays(const std::vector<ColorPoint>& world, const mrpt::math::TPoint3D& origin,
                            const OctomapOptions& options) {
  CameraRays rays;
  rays.keys_ = std::make_unique<CameraRays::Keys>();
  if (world.empty()) return rays;
  // computeUpdate keeps scratch space in the tree, so each thread casts with its own
  // (empty) tree; keys depend only on the resolution.
  thread_local std::unique_ptr<octomap::OcTree> caster;
  if (!caster || caster->getResolution() != options.resolution)
    caster = std::make_unique<octomap::OcTree>(options.resolution);
  octomap::Pointcloud scan;
  scan.reserve(world.size());
  for (const auto& p : world) scan.push_back(p.x, p.y, p.z);
  const octomap::point3d o(static_cast<float>(origin.x), static_cast<float>(origin.y), static_cast<float>(origin.z));
  octomap::KeySet free_cells, occupied_cells;
  caster->computeUpdate(scan, o, free_cells, occupied_cells, options.max_range);
  rays.keys_->free_cells = sorted(free_cells);
  rays.keys_->occupied_cells = sorted(occupied_cells);
  for (const auto& p : world) {
    const octomap::point3d q(p.x, p.y, p.z);
    octomap::OcTreeKey key;
    if ((q - o).norm() > options.max_range || !caster->coordToKeyChecked(q, key)) continue;
    rays.keys_->colours.push_back({key, p.r, p.g, p.b});
  }
  return rays;
}

void OctomapBuilder::insert(const CameraRays& rays) {
  if (!rays.keys_) return;
  // Lazy updates: inner nodes are brought up to date once, in write().
  for (const auto& k : rays.keys_->free_cells) {
    trees_->occupancy.updateNode(k, false, true);
    trees_->color.updateNode(k, false, true);
  }
  for (const auto& k : rays.keys_->occupied_cells) {
    trees_->occupancy.updateNode(k, true, true);
    trees_->color.updateNode(k, true, true);
  }
  for (const auto& c : rays.keys_->colours) trees_->color.integrateNodeColor(c.key, c.r, c.g, c.b);
}

void OctomapBuilder::insert_camera(const std::vector<ColorPoint>& world, const mrpt::math::TPoint3D& origin) {
  insert(cast_camera_rays(world, origin, options_));
}

void OctomapBuilder::insert_lidar(const std::vector<mrpt::math::TPoint3D>& world, const mrpt::math::TPoint3D& origin) {
  if (world.empty()) return;
  octomap::Pointcloud scan;
  scan.reserve(world.size());
  for (const auto& p : world) scan.push_back(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
  const octomap::point3d o(static_cast<float>(origin.x), static_cast<float>(origin.y), static_cast<float>(origin.z));
  trees_->occupancy.insertPointCloud(scan, o, options_.lidar_max_range, true, true);
}

std::size_t OctomapBuilder::occupancy_leaves() const { return trees_->occupancy.getNumLeafNodes(); }

void OctomapBuilder::write(const std::string& bt_path, const std::string& color_ot_path) {
  trees_->occupancy.updateInnerOccupancy();
  trees_->occupancy.prune();
  trees_->color.updateInnerOccupancy();
  trees_->color.prune();
  // Serialised in memory and written by io::write_file, which checks every
  // write and the close (OctoMap's file writers do not).
  std::ostringstream bt, ot;
  if (!trees_->occupancy.writeBinary(bt)) io::fail(bt_path, "cannot serialise the octree");
  if (!trees_->color.write(ot)) io::fail(color_ot_path, "cannot serialise the colour octree");
  io::write_file(bt_path, bt.str());
  io::write_file(color_ot_path, ot.str());
}

}  // namespace slam::texture
