#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>

#include <memory>
#include <random>
#include <vector>

#include "slam/io/occupancy_grid.hpp"
#include "slam/localization/models.hpp"
#include "slam/scan_matching/likelihood_grid.hpp"
#include "slam/scan_matching/point.hpp"

namespace slam::localization {

/// The map as the filter reads it: a likelihood field of the occupied cells
/// (scan_matching::LikelihoodGrid) and the free space a robot can stand in.
struct FieldOptions {
  double occupied_threshold = 0.65;  ///< p(occupied) above: an obstacle
  double free_threshold = 0.35;      ///< p(occupied) below: seen free
  double clearance = 0.15;           ///< m; free cells closer to an obstacle hold no particles
  double sigma = 0.1;                ///< m; spread of an end point around the nearest obstacle
  double z_hit = 0.9;                ///< weight of the field in a point's likelihood...
  double z_rand = 0.1;               ///< ...and of a flat floor (points the map does not explain)
  /// The scan counts as this many independent beams: log-likelihood = beams x
  /// the mean per-point log-likelihood (neighbouring beams are correlated).
  double beams = 20;
  double point_spacing = 0.1;  ///< m; end points closer than this to a kept one are dropped...
  int max_points = 120;        ///< ...and at most this many are used, evenly over the scan
  double min_range = 0.1;      ///< m; shorter returns are not used
  double max_range = 20.0;     ///< m; longer returns are not used (far points are noisy)
  bool refine = true;          ///< a converged estimate is refined on the field (Gauss-Newton)
  int refine_iterations = 8;
  double refine_sigma = 0.3;   ///< std of (1 - field) per point in the refinement
};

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
