#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>

#include <memory>
#include <random>
#include <vector>

#include "slam/io/occupancy_grid.hpp"
#include "slam/localization/models.hpp"
#include "slam/localization/field_options.hpp"
#include "slam/scan_matching/likelihood_grid.hpp"
#include "slam/scan_matching/point.hpp"

namespace slam::localization {

/// The map as the filter reads it: a likelihood field of the occupied cells
/// (scan_matching::LikelihoodGrid) and the free space a robot can stand in.
class FieldMap : public FreeSpace {
 public:
  /// Throws std::invalid_argument for bad options, io::InputError (naming
  /// the map) when the map has no obstacle or no free space.
  FieldMap(const io::OccupancyGrid& grid, const FieldOptions& options);

  enum class Place { Outside, Unknown, Occupied, Free };
  /// What the map says of the cell holding (x, y).
  Place place(double x, double y) const;
  /// Distance from (x, y) to the nearest obstacle cell, m (capped at 10 m).
  double clearance(double x, double y) const;

  mrpt::poses::CPose2D sample(std::mt19937_64& rng) const override;
  /// m^2 of free space particles may start in.
  double free_area() const { return static_cast<double>(free_cells_.size()) * res_ * res_; }
  std::size_t obstacle_cells() const { return obstacles_; }
  const io::OccupancyGrid& grid() const { return grid_; }
  const FieldOptions& options() const { return options_; }

  /// The end points the filter uses of one scan, in the robot frame.
  std::vector<scan_matching::Point2> points(const mrpt::obs::CObservation2DRangeScan& scan) const;
  /// The scan model for end points in the robot frame (`this` must outlive it).
  std::unique_ptr<ScanModel> scan_model(std::vector<scan_matching::Point2> points) const;
  /// The field value (0..1) at a world point, nearest node.
  double field(double x, double y) const;

 private:
  friend class FieldScan;
  std::size_t node(double x, double y, bool& inside) const;

  io::OccupancyGrid grid_;
  FieldOptions options_;
  double res_;
  scan_matching::LikelihoodGrid likelihood_;
  int i0_ = 0, j0_ = 0, w_ = 0, h_ = 0;  // field nodes: (i, j) at (i res, j res)
  std::vector<float> value_, log_;       // field and log(z_hit field + z_rand) per node
  float log_floor_ = 0;                  // log(z_rand): points outside the field
  std::vector<float> distance_;          // per map cell, m to the nearest obstacle cell
  std::vector<std::uint32_t> free_cells_;
  std::size_t obstacles_ = 0;
};

}  // namespace slam::localization
