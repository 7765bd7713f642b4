#pragma once
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDFParticles.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "slam/odometry/motion_model.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/rbpf_slam/grid_map.hpp"
#include "slam/rbpf_slam/options.hpp"
#include "slam/rbpf_slam/scan_geometry.hpp"
#include "slam/rbpf_slam/proposal.hpp"

namespace slam::rbpf_slam {

/// One lidar stamp: the odometry pose at the scan stamp and the scan.
struct ScanInput {
  double t = 0;
  mrpt::poses::CPose2D odometry;
  mrpt::obs::CObservation2DRangeScan::ConstPtr scan;
};

struct StageSeconds {
  double predict = 0, match = 0, weight = 0, resample = 0, map_update = 0;
};

struct FilterStats {
  std::size_t scans = 0;    ///< scans processed
  std::size_t updates = 0;  ///< filter updates (scans after enough motion, plus the first)
  std::vector<double> ess;  ///< effective sample size after each update's weighting
  std::vector<std::size_t> resample_scans;  ///< scan indices where the particles were resampled
  std::size_t matches = 0;              ///< scan matches run (particles x updates)
  std::size_t match_points = 0;         ///< end points used by the matcher, summed over updates
  std::size_t refine_evaluations = 0;   ///< refinement cost evaluations, summed over all matches
  std::size_t failed_matches = 0;       ///< proposal = sampled: matches that fell back on the motion model
  StageSeconds seconds;
};

/// Rao-Blackwellised particle filter SLAM (GMapping-style): each particle is
/// a pose, a log-weight and its own copy-on-write map. Between updates the
/// particles follow odometry; at an update each particle scan-matches against
/// its own map, samples from a Gaussian fitted to the local score surface
/// (improved proposal), is weighted by that surface's normaliser, the set is
/// resampled when the ESS drops, and every particle's map integrates the scan.
/// Particles run in parallel (slam::parallel, the caller's arena); results
/// do not depend on the thread count.
class RbpfSlam {
 public:
  RbpfSlam(const RbpfOptions& options, const odometry::MotionNoise& noise);

  /// Continues a saved map: every particle starts with `map`, and the first
  /// scan is taken at `pose` in the map's frame (instead of at its odometry
  /// pose in a new map). Call before the first process().
  void start_from(const GridMap& map, const mrpt::poses::CPose2D& pose);

  /// Processes one lidar stamp (stamps in increasing order).
  void process(const ScanInput& input);

  std::size_t particle_count() const { return particles_.size(); }
  std::size_t best_particle() const;
  const GridMap& best_map() const;
  /// The best particle's trajectory at every lidar stamp processed so far.
  std::vector<odometry::TimedPose> best_trajectory() const;
  /// The estimate as known at each stamp (best particle or weighted mean, per options).
  const std::vector<odometry::TimedPose>& online_trajectory() const { return online_; }
  std::vector<mrpt::poses::CPose2D> particle_poses() const;
  /// The particle set as an MRPT pose PDF (poses and log-weights).
  mrpt::poses::CPosePDFParticles particles() const;
  const FilterStats& stats() const { return stats_; }
  /// For each lag: how many distinct poses the particles' histories hold that many updates back
  /// (1 = the set has collapsed onto one ancestor there; the particle count = no resampling since).
  std::vector<std::size_t> distinct_ancestors(const std::vector<std::size_t>& lags) const;
  /// Memory of all particles' maps now: distinct tiles (shared ones counted
  /// once) plus every map's tile-pointer table.
  std::size_t map_memory_bytes() const;
  const RbpfOptions& options() const { return options_; }

  /// Bytes a filter with these options needs at least for a map spanning
  /// `width` x `height` metres (the particles and every map's tile table; the
  /// tiles come on top), so a caller can refuse options no machine can run.
  static double memory_lower_bound(const RbpfOptions& options, double width, double height);

 private:
  struct PathNode {
    std::size_t scan;
    mrpt::poses::CPose2D pose;
    std::shared_ptr<const PathNode> parent;
  };
  struct Particle {
    mrpt::poses::CPose2D pose;
    double log_weight = 0;
    GridMap map;        // unused in single_map mode
    GridMap hit_means;  // MapOptions::hit_means; empty otherwise
    std::shared_ptr<const PathNode> path;
  };

  void initialise(const ScanInput& input, const ScanGeometry& scan);
  void update(const ScanGeometry& scan, const mrpt::poses::CPose2D& motion);
  /// Moves every particle by its scan-matched proposal and adds its weight.
  void propose(const std::vector<Point2>& points, double sigma_xy, double sigma_th, std::uint64_t update_index);
  void resample_particles(const std::vector<double>& weights, std::uint64_t update_index);
  /// Every particle's map (or the shared one) takes the scan; paths grow by one node.
  void integrate(const ScanGeometry& scan, std::size_t scan_index);
  void record_online(double t);

  RbpfOptions options_;
  odometry::MotionNoise noise_;
  ProposalMatcher matcher_;
  std::vector<Particle> particles_;
  GridMap shared_map_;  // single_map mode
  GridMap shared_hit_means_;
  std::shared_ptr<const GridMap> initial_map_;  // start_from
  mrpt::poses::CPose2D initial_pose_;
  std::vector<double> stamps_;
  std::vector<mrpt::poses::CPose2D> odometry_;
  mrpt::poses::CPose2D odometry_at_update_;
  std::vector<odometry::TimedPose> online_;
  FilterStats stats_;
  std::vector<int> evaluations_;  // per particle, this update
  std::vector<char> failed_;      // per particle, this update: the match failed
};

}  // namespace slam::rbpf_slam
