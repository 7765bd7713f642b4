#pragma once
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <random>
#include <vector>

#include "slam/localization/clusters.hpp"
#include "slam/localization/models.hpp"
#include "slam/localization/options.hpp"
#include "slam/odometry/motion_model.hpp"

namespace slam::localization {

/// The filter's answer at one stamp.
struct Estimate {
  mrpt::poses::CPose2D pose;  ///< the main cluster's mean (refined on the map once converged)
  double xy_std = 0, theta_std = 0;  ///< the main cluster's spread
  double weight = 0;        ///< the main cluster's share of the weight
  double quality = 0;       ///< how well the scan fits the map at the main cluster (0..1), weighted mean
  double best_quality = 0;  ///< ... at its best particle
  std::size_t clusters = 0;
  mrpt::poses::CPose2D second;  ///< the next heaviest place (cluster or rival), if any
  double second_weight = 0;     ///< its share of the weight
  double second_quality = 0;    ///< how well the scan fits the map there (0..1)
  std::size_t rivals = 0;       ///< places followed on their own besides the main cloud
  bool converged = false;
  /// The next heaviest place holds at least ConvergenceOptions::ambiguous_weight.
  bool ambiguous = false;
};

/// One filter update, for the summary.
struct UpdateRecord {
  double t = 0;
  double distance = 0;         ///< odometry travel since the first stamp, m
  std::size_t particles = 0;   ///< particles weighted at this update
  std::size_t resampled_to = 0;  ///< particles after it (= particles when not resampled)
  std::size_t injected = 0;    ///< random particles among those (augmented MCL)
  double ess = 0;
  double temperature = 1;      ///< likelihood tempering (1 = none)
  double quality = 0;          ///< the prior-weighted mean quality of all particles
  bool coasting = false;       ///< converged, but the scan fit the map nowhere near: motion only
  double w_slow = 0, w_fast = 0;
  Estimate estimate;
};

/// A change of the converged state; `update` indexes history(), and t /
/// distance are those of the first update of the streak that decided it.
struct ConvergenceEvent {
  bool converged = false;  ///< true: converged; false: lost
  std::size_t update = 0;
  double t = 0, distance = 0;
};

/// Monte-Carlo localization on a known map (Dellaert, Fox, Burgard, Thrun
/// 1999) with KLD-sampling and augmented-MCL recovery. Particles move at
/// filter updates only (every update_distance / update_angle of odometry),
/// by the odometry increment through the filter's motion model
/// (odometry::MotionNoise); in between, the estimate follows the odometry.
/// All randomness comes from one generator seeded by options.seed.
class Localizer {
 public:
  /// `free_space` must outlive the localizer.
  Localizer(const LocalizerOptions& options, const odometry::MotionNoise& noise, const FreeSpace& free_space);

  /// Global localization: global_particles poses uniform over the free space.
  void start_global();
  /// Tracking: tracking_particles poses ~ N(pose, diag(sigma_xy^2, sigma_xy^2, sigma_theta^2)).
  void start_at(const mrpt::poses::CPose2D& pose, double sigma_xy, double sigma_theta);

  /// Whether the scan at `odometry` should update the filter (the first one after a start always does).
  bool due(const mrpt::poses::CPose2D& odometry) const;
  /// A stamp without an update: the estimate follows the odometry.
  void follow(double t, const mrpt::poses::CPose2D& odometry);
  /// A filter update with this stamp's scan.
  void update(double t, const mrpt::poses::CPose2D& odometry, const ScanModel& scan);

  const Estimate& estimate() const { return estimate_; }
  bool converged() const { return converged_; }
  /// Every particle as of the last update (the cloud's, then the rivals'),
  /// and their weights in the whole belief (summing to one).
  std::vector<mrpt::poses::CPose2D> particles() const;
  std::vector<double> weights() const;
  std::size_t particle_count() const;
  const std::vector<UpdateRecord>& history() const { return history_; }
  const std::vector<ConvergenceEvent>& events() const { return events_; }
  double distance() const { return distance_; }
  const LocalizerOptions& options() const { return options_; }

 private:
  // One place the robot may be: its particles, their weights within it, and
  // its share of the belief. components_[0] is the cloud: it starts the
  // search, takes the injected particles and adapts its size (KLD); the
  // others are rivals split off it.
  struct Component {
    std::vector<mrpt::poses::CPose2D> poses;
    std::vector<double> log_weights;
    double share = 1;
    int age = 0;      // updates since it split off the cloud
    Cluster summary;  // the rival's single place (rivals only)
  };
  void start(std::vector<mrpt::poses::CPose2D> poses);
  void resample_cloud(const std::vector<double>& weights, double inject_share, UpdateRecord& record);
  void resample_rival(Component& r, const std::vector<double>& weights);
  void spawn_rivals(const std::vector<Cluster>& clusters, const std::vector<std::size_t>& labels,
                    const std::vector<double>& weights);
  bool distinct(const mrpt::poses::CPose2D& a, const mrpt::poses::CPose2D& b) const;
  void judge(const Estimate& e, double w_avg, double t);
  /// The temperature (>= 1) that keeps the ESS of `log_weights` plus the
  /// scores at min_ess_share after weighting.
  double tempering(const std::vector<double>& log_weights, const std::vector<Score>& scores) const;

  LocalizerOptions options_;
  odometry::MotionNoise noise_;
  const FreeSpace& free_space_;
  std::mt19937_64 rng_;
  std::vector<Component> components_;
  bool started_ = false, updated_ = false;
  mrpt::poses::CPose2D odometry_last_, odometry_at_update_, estimate_at_update_;
  double distance_ = 0;
  double coasted_ = 0;  // m travelled in the current stretch of coasting updates
  Estimate estimate_;
  double w_slow_ = 0, w_fast_ = 0;
  bool converged_ = false;
  int good_run_ = 0, bad_run_ = 0;
  std::vector<UpdateRecord> history_;
  std::vector<ConvergenceEvent> events_;
};

}  // namespace slam::localization
