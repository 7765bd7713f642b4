#pragma once
#include <cstdint>
#include <string>

namespace slam::rbpf_slam {

/// Occupancy grid: log-odds per cell, updated by ray casting each scan.
struct MapOptions {
  double resolution = 0.05;
  double hit_logodds = 0.9, miss_logodds = -0.4;
  double min_logodds = -2.0, max_logodds = 3.5;
  double min_range = 0.1, max_range = 30.0;
  double invalid_clear_range = 0.0, max_clear_range = 0.0;
  bool hit_means = false;
};

/// Correlation scan matcher over a grid of (dx, dy, dtheta) offsets, then refinement.
struct MatchOptions {
  double beam_min_spacing = 0.1;
  int beam_stride = 1;
  double max_range = 20.0;
  double search_xy = 0.1, search_theta = 0.03, theta_step = 0.015;
  bool blur = true;
  double beam_gain = 1.0;
  int refine_iterations = 3;
  double beam_sigma = 0.3;
  // proposal = sampled (GMapping's recipe), see RbpfOptions::proposal.
  double sample_xy = 0.01, sample_theta = 0.003;
  double min_score = 0.05;
  double proposal_scale = 1.0;
  double hit_sigma = 0.05;
};

struct RbpfOptions {
  int particles = 100;
  std::uint64_t seed = 1;
  bool single_map = false;
  double update_distance = 0.1, update_angle = 0.05;
  bool improved_proposal = true;
  std::string proposal = "laplace";
  double temperature = 10.0;
  double weight_beams = 0.0;  // > 0: weights count each scan as this many independent beams
  double prior_jitter = 0.0;  // > 0: the match's prior centre is drawn around the prediction
  double resample_threshold = 0.5;
  std::string resampling = "systematic";
  std::string online_estimate = "best";
  MapOptions map;
  MatchOptions match;
};

// The ini keys of the structs above ([slam]), each with its one line of doc;
// the defaults are the members' initialisers.
template <class Keys>
void declare_options(Keys& k, MapOptions& o) {
  k.add("resolution", o.resolution, "Map cell size (m).");
  k.add("hit_logodds", o.hit_logodds, "Log-odds added to a cell holding a beam end point.");
  k.add("miss_logodds", o.miss_logodds, "Log-odds added to cells a beam passes through.");
  k.add("min_logodds", o.min_logodds, "Lower clamp of a cell's log-odds (keeps the map able to change).");
  k.add("max_logodds", o.max_logodds, "Upper clamp of a cell's log-odds.");
  k.add("min_range", o.min_range, "Shorter returns are invalid (m).");
  k.add("max_range", o.max_range, "Longer returns clear free space up to here but add no hit (m).");
  k.add("invalid_clear_range", o.invalid_clear_range, "Invalid / no-return beams clear free space this far (m); 0 = not at all.");
  k.add("hit_means", o.hit_means, "Keep each occupied cell's mean beam end point (as GMapping does), in a second copy-on-write grid: the matcher's refinement measures end points to it rather than to blurred cell centres, which places walls finer than a cell.");
  k.add("max_clear_range", o.max_clear_range, "No beam clears free space farther than this (m); 0 = up to max_range. Scan matching reads only occupied cells, so this trades far free space in the map image for map-update time.");
}

template <class Keys>
void declare_options(Keys& k, MatchOptions& o) {
  k.add("match_beam_spacing", o.beam_min_spacing, "Scan matching: min spacing of used end points (m).");
  k.add("match_beam_stride", o.beam_stride, "Scan matching: use at most every n-th beam.");
  k.add("match_max_range", o.max_range, "Scan matching: ignore longer beams (m; far points are noisy).");
  k.add("search_xy", o.search_xy, "Scan matching: translation window +- (m), searched in whole cells.");
  k.add("search_theta", o.search_theta, "Scan matching: rotation window +- (rad).");
  k.add("theta_step", o.theta_step, "Scan matching: rotation step (rad; the refinement resolves finer).");
  k.add("blur", o.blur, "Scan matching: correlate with a 3x3-blurred map so near misses still count.");
  k.add("beam_gain", o.beam_gain, "Grid stage: log-likelihood of a beam ending in an occupied cell.");
  k.add("refine_iterations", o.refine_iterations, "Gauss-Newton refinement steps below one cell (0 = grid only).");
  k.add("beam_sigma", o.beam_sigma, "Refinement: std of (1 - evidence) per end point; smaller = sharper likelihood.");
  k.add("sample_xy", o.sample_xy, "proposal = sampled: spacing (m) of the 3x3x3 poses around the match where likelihood x motion prior is evaluated.");
  k.add("sample_theta", o.sample_theta, "proposal = sampled: their heading spacing (rad).");
  k.add("hit_sigma", o.hit_sigma, "With hit_means: evidence of an end point = occupancy x exp(-d^2 / 2 hit_sigma^2), d its distance to the nearest mean hit point of the 3x3 cells around it (m).");
  k.add("proposal_scale", o.proposal_scale, "The proposal's covariance times this: the beams are not independent, so the scan's curvature overstates what it knows; > 1 spreads the particles.");
  k.add("min_score", o.min_score, "proposal = sampled: a match whose mean evidence is below this failed; the particle follows the motion model.");
}

template <class Keys>
void declare_options(Keys& k, RbpfOptions& o) {
  k.add("particles", o.particles, "Number of particles.");
  k.add("seed", o.seed, "Random seed; the same seed gives the same result for any thread count.");
  k.add("single_map", o.single_map, "The source report's method: one shared map updated from the best particle (else one map per particle).");
  k.add("update_distance", o.update_distance, "Odometry travel (m) before a filter update (pure odometry in between).");
  k.add("update_angle", o.update_angle, "Odometry rotation (rad) before a filter update.");
  k.add("improved_proposal", o.improved_proposal, "Sample from the Gaussian fitted to the scan-match surface (else jump to its best offset).");
  k.choice("proposal", o.proposal, {"laplace", "sampled"},
           "With improved_proposal: laplace = match with the motion prior, Gaussian from the curvature at the optimum; "
           "sampled = Grisetti et al. 2007 (GMapping): match on the scan alone, Gaussian and weight from likelihood x "
           "motion prior at 27 poses around the match, motion model where the match fails.");
  k.add("temperature", o.temperature, "Weights use log-likelihood / temperature (the proposal the full one): one bad scan cannot collapse the filter.");
  k.add("weight_beams", o.weight_beams,
        "> 0: an update's log-likelihood weighs as this many independent beams (times weight_beams / end points "
        "matched) instead of / temperature: neighbouring beams see the same wall, so their errors are not "
        "independent, and the weights' sharpness no longer depends on how many end points a scan has. 0 = off.");
  k.add("prior_jitter", o.prior_jitter,
        "> 0 (laplace proposal): each particle's motion prior is centred on a draw from N(prediction, "
        "prior_jitter x motion noise), as GMapping matches from a sampled odometry pose: copies of one parent "
        "then search different basins where the scan is ambiguous (a corridor's axis). 0 = off.");
  k.add("resample_threshold", o.resample_threshold, "Resample when ESS < this fraction of the particles.");
  k.choice("resampling", o.resampling, {"systematic", "stratified"}, "Resampling scheme.");
  k.choice("online_estimate", o.online_estimate, {"best", "mean"}, "trajectory_online.tum: best particle or weighted mean at each stamp.");
  declare_options(k, o.map);
  declare_options(k, o.match);
}

}  // namespace slam::rbpf_slam
