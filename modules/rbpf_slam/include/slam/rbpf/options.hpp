#pragma once
#include <string>

namespace slam::rbpf {

/// Occupancy grid: log-odds per cell, updated by ray casting each scan.
struct MapOptions {
  double resolution = 0.05;     ///< m per cell
  double hit_logodds = 0.9;     ///< added to a cell holding a beam end point
  double miss_logodds = -0.4;   ///< added to cells a beam passes through
  double min_logodds = -2.0;    ///< clamp: how free a cell can get (keeps the map able to change)
  double max_logodds = 3.5;     ///< clamp: how occupied a cell can get
  double min_range = 0.1;       ///< m; shorter returns are treated as invalid
  double max_range = 30.0;      ///< m; longer returns clear free space up to here but add no hit
  double invalid_clear_range = 0.0;  ///< m; invalid / no-return beams clear free space this far (0 = not at all)
  /// m; no beam clears free space farther than this (0 = up to max_range). The
  /// matcher reads only occupied evidence, so far free space only shapes the
  /// map image; the fill cost grows with the square of this range.
  double max_clear_range = 0.0;
};

/// Correlation scan matcher over a grid of (dx, dy, dtheta) offsets.
struct MatchOptions {
  double beam_min_spacing = 0.1;  ///< m; beams whose end points are closer than this to the last kept one are skipped
  int beam_stride = 1;            ///< use at most every n-th beam
  double max_range = 20.0;        ///< m; longer beams are not used for matching (far points are noisy)
  double search_xy = 0.1;         ///< m; translation window (+-), searched in whole cells
  double search_theta = 0.03;     ///< rad; rotation window (+-)
  double theta_step = 0.015;      ///< rad; rotation step of the window (the refinement resolves finer)
  bool blur = true;               ///< correlate with a 3x3-blurred map so near misses still count
  double beam_gain = 1.0;         ///< grid stage: log-likelihood of one beam ending in a fully occupied cell
  int refine_iterations = 3;      ///< Gauss-Newton steps (scan_matching::refine_pose) refining the best grid node below one cell
  double beam_sigma = 0.3;        ///< refinement: std of (1 - evidence) per end point; smaller = sharper likelihood
};

struct RbpfOptions {
  int particles = 100;          ///< number of particles
  unsigned long long seed = 1;  ///< random seed: same seed, same result (for any thread count)
  int threads = 0;              ///< worker threads over particles; 0 = all cores
  bool single_map = false;      ///< the source report's method: one shared map, updated from the best particle
  double update_distance = 0.1;   ///< m of odometry travel before a filter update (pure odometry in between)
  double update_angle = 0.05;     ///< rad of odometry rotation before a filter update
  bool improved_proposal = true;  ///< sample from a Gaussian fitted to the score surface (else jump to its best offset)
  double temperature = 10.0;      ///< weights use log-likelihood / temperature (the proposal the full one): one bad scan cannot collapse the filter
  double resample_threshold = 0.5;   ///< resample when ESS < this fraction of the particle count
  std::string resampling = "systematic";  ///< systematic | stratified
  std::string online_estimate = "best";   ///< trajectory_online: best particle or weighted mean at each stamp
  MapOptions map;
  MatchOptions match;
};

}  // namespace slam::rbpf
