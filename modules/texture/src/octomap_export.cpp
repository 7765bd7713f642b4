#include "slam/texture/octomap_export.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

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

void OctomapBuilder::insert_camera(const std::vector<ColorPoint>& world, const mrpt::math::TPoint3D& origin) {
  if (world.empty()) return;
  octomap::Pointcloud scan;
  scan.reserve(world.size());
  for (const auto& p : world) scan.push_back(p.x, p.y, p.z);
  const octomap::point3d o(static_cast<float>(origin.x), static_cast<float>(origin.y), static_cast<float>(origin.z));
  // Ray casting is the costly part: do it once, apply the same keys to both trees
  // (same resolution, so the same keys). Each key is updated once, so order does not matter.
  octomap::KeySet free_cells, occupied_cells;
  trees_->occupancy.computeUpdate(scan, o, free_cells, occupied_cells, options_.max_range);
  for (const auto& k : free_cells) {
    trees_->occupancy.updateNode(k, false);
    trees_->color.updateNode(k, false);
  }
  for (const auto& k : occupied_cells) {
    trees_->occupancy.updateNode(k, true);
    trees_->color.updateNode(k, true);
  }
  // Colours in frame and point order: deterministic running averages.
  for (const auto& p : world) {
    const octomap::point3d q(p.x, p.y, p.z);
    if ((q - o).norm() > options_.max_range) continue;
    trees_->color.integrateNodeColor(p.x, p.y, p.z, p.r, p.g, p.b);
  }
}

void OctomapBuilder::insert_lidar(const std::vector<mrpt::math::TPoint3D>& world, const mrpt::math::TPoint3D& origin) {
  if (world.empty()) return;
  octomap::Pointcloud scan;
  scan.reserve(world.size());
  for (const auto& p : world) scan.push_back(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
  const octomap::point3d o(static_cast<float>(origin.x), static_cast<float>(origin.y), static_cast<float>(origin.z));
  trees_->occupancy.insertPointCloud(scan, o, options_.lidar_max_range, false, true);
}

std::size_t OctomapBuilder::occupancy_leaves() const { return trees_->occupancy.getNumLeafNodes(); }

void OctomapBuilder::write(const std::string& bt_path, const std::string& color_ot_path) {
  trees_->occupancy.updateInnerOccupancy();
  trees_->color.updateInnerOccupancy();
  {
    io::AtomicFile f(bt_path);
    if (!trees_->occupancy.writeBinary(f.temp_path())) io::fail(bt_path, "cannot write the octree");
    f.commit();
  }
  {
    io::AtomicFile f(color_ot_path);
    if (!trees_->color.write(f.temp_path())) io::fail(color_ot_path, "cannot write the colour octree");
    f.commit();
  }
}

}  // namespace slam::texture
