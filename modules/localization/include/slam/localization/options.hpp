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
  /// Once converged, a scan the map explains nowhere near the estimate (best
  /// particle's fit below converged_fit) only moves the particles, for at
  /// most this much travel (m); then such scans count again (lost, recovery).
  double coast_distance = 3.0;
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

/// The [localize] keys of the filter (the seed is the caller's).
template <class Keys>
void declare_options(Keys& k, LocalizerOptions& o) {
  k.add("update_distance", o.update_distance, "Odometry travel (m) between filter updates.");
  k.add("update_angle", o.update_angle, "Odometry rotation (rad) between filter updates.");
  k.add("resample_threshold", o.resample_threshold, "Resample when ESS < this share of the particles.");
  k.add("global_particles", o.global_particles, "Particles spread over the free space (global).");
  k.add("tracking_particles", o.tracking_particles, "Particles around the initial pose (tracking).");
  k.add("min_particles", o.kld.min_particles, "KLD-sampling: fewest particles.");
  k.add("max_particles", o.kld.max_particles, "KLD-sampling: the ceiling.");
  k.add("kld_epsilon", o.kld.epsilon, "KLD-sampling: bound on the KL distance to the posterior.");
  k.add("kld_delta", o.kld.delta, "KLD-sampling: the bound holds with probability 1 - kld_delta.");
  k.add("kld_bin_xy", o.kld.bin_xy, "KLD-sampling: bin size in x and y (m).");
  k.add("kld_bin_yaw", o.kld.bin_theta, "KLD-sampling: bin size in heading (rad).");
  k.add("recovery", o.recovery.enabled, "Augmented MCL: inject random particles when the scan fit collapses (kidnapping).");
  k.add("recovery_alpha_slow", o.recovery.alpha_slow, "Long-term average rate of the fit, per update.");
  k.add("recovery_alpha_fast", o.recovery.alpha_fast, "Short-term average rate of the fit, per update.");
  k.add("recovery_threshold", o.recovery.threshold, "Inject once the short-term fit falls below this share of the long-term one.");
  k.add("recovery_max_share", o.recovery.max_share, "At most this share of a resampling is random.");
  k.add("coast_distance", o.recovery.coast_distance, "Converged, scans that fit the map nowhere near only move the particles, for at most this travel (m); 0 = off.");
  k.add("converged_weight", o.convergence.min_weight, "Converged: the main cluster holds at least this share of the weight...");
  k.add("converged_xy_std", o.convergence.max_xy_std, "...its position spread is below this (m)...");
  k.add("converged_yaw_std", o.convergence.max_theta_std, "...its heading spread below this (rad)...");
  k.add("converged_fit", o.convergence.min_quality, "...and the map explains at least this share of the scan there (0..1)...");
  k.add("converged_updates", o.convergence.updates, "...for this many updates in a row.");
  k.add("cluster_xy", o.convergence.cluster_xy, "Cluster bins (m): particles in touching bins are one cluster.");
  k.add("cluster_yaw", o.convergence.cluster_theta, "Cluster bins in heading (rad).");
  k.add("ambiguous_weight", o.convergence.ambiguous_weight, "A second cluster with at least this share of the weight makes the estimate ambiguous.");
}

}  // namespace slam::localization
