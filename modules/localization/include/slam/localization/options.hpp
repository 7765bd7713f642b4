#pragma once

namespace slam::localization {

/// KLD-sampling (Fox 2003): after each resampling the particle count is the
/// smallest that keeps the Kullback-Leibler distance between the particle
/// set and the true posterior below `epsilon` with probability 1 - `delta`,
/// counted over bins of the pose space, within [min_particles, max_particles].
struct KldOptions {
  int min_particles = 500;
  int max_particles = 100000;  ///< the ceiling
  double epsilon = 0.02;
  double delta = 0.01;
  double bin_xy = 0.25;   ///< m
  double bin_theta = 0.175;  ///< rad (10 degrees)
};

/// Augmented MCL (Thrun et al., Probabilistic Robotics, table 8.3): short-
/// and long-term averages of the measurement quality; when the short one
/// falls below the long one, a share 1 - fast/slow of the resampled
/// particles is drawn uniformly over the map's free space instead.
struct RecoveryOptions {
  bool enabled = true;
  double alpha_slow = 0.01;   ///< per update (0.2 m): a memory of ~20 m of travel
  double alpha_fast = 0.2;    ///< per update: ~1 m
  double max_share = 0.5;     ///< at most this share of a resampling is random
  /// Inject only once fast < threshold * slow: the quality's ordinary noise
  /// (clutter, glass, people) then injects nothing.
  double threshold = 0.8;
};

/// When the particle cloud counts as converged, and when as ambiguous.
struct ConvergenceOptions {
  double cluster_xy = 0.5;       ///< m; cluster bins (particles in touching bins form one cluster)
  double cluster_theta = 0.35;   ///< rad
  double min_weight = 0.9;       ///< the main cluster holds at least this share of the weight...
  double max_xy_std = 0.25;      ///< m; ...is this compact in position...
  double max_theta_std = 0.1;    ///< rad; ...and heading...
  double min_quality = 0.45;     ///< ...and explains the scan this well (0..1)...
  int updates = 3;               ///< ...for this many updates in a row
  /// A second cluster with at least this share of the weight makes the cloud ambiguous.
  double ambiguous_weight = 0.1;
  /// Such a cluster also becomes a component of its own (a rival, with
  /// rival_particles), resampled within itself and weighted by its evidence
  /// (a mixture particle filter, Vermaak et al. 2003): chance cannot make
  /// the filter drop one of two places that fit alike, only the scans can.
  /// A component whose share of the belief falls below rival_min_share ends.
  /// Places with at least rival_spawn_share of the belief, or whose best
  /// particle fits within rival_fit_margin of the main place's best, split
  /// off while the search goes on (at most max_rivals at a time).
  int rival_particles = 300;
  int max_rivals = 8;
  double rival_spawn_share = 0.02;
  double rival_fit_margin = 0.3;
  double rival_min_share = 1e-3;
  /// Per update, the log-shares of the places move this part of the way
  /// back towards even (a memory of about 1 / share_forgetting updates).
  double share_forgetting = 0.05;
};

/// Monte-Carlo localization on a known map.
struct LocalizerOptions {
  unsigned long long seed = 1;    ///< same seed, same result
  double update_distance = 0.2;   ///< m of odometry travel between filter updates
  double update_angle = 0.1;      ///< rad of odometry rotation between filter updates
  double resample_threshold = 0.5;  ///< resample when ESS < this share of the particles
  /// Likelihood tempering: an update whose weights would leave fewer than
  /// this share of the particles effective (ESS) takes its likelihood to the
  /// power 1 / T, T chosen so they do not. A first scan against 30 000
  /// scattered particles otherwise keeps one of them and with it one of two
  /// equally good places; several scans then decide, as they should.
  double min_ess_share = 0.05;
  /// Global localization: particles spread over the free space. Dense
  /// enough that each of two look-alike places gets particles that fit it.
  int global_particles = 100000;
  int tracking_particles = 2000;  ///< tracking from a given pose
  KldOptions kld;
  RecoveryOptions recovery;
  ConvergenceOptions convergence;
};

/// Throws std::invalid_argument naming the first bad field.
void check(const LocalizerOptions& o);

}  // namespace slam::localization
