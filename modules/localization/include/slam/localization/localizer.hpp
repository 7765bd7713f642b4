#pragma once
#include <mrpt/poses/CPose2D.h>

#include <cstddef>
#include <random>
#include <vector>

#include "slam/localization/clusters.hpp"
#include "slam/localization/estimate.hpp"
#include "slam/localization/models.hpp"
#include "slam/localization/options.hpp"
#include "slam/odometry/motion_model.hpp"

namespace slam::localization {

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
  // The steps of update(), in order.
  void move_particles(const mrpt::poses::CPose2D& odometry, const mrpt::poses::CPose2D& motion);
  void leave_rivals_places();
  /// Scores every component's particles; returns the shared temperature, adds the mean quality to w_avg.
  double score_components(const ScanModel& scan, std::vector<std::vector<Score>>& scores, double& w_avg) const;
  /// Whether this update only coasts on the odometry (then its likelihoods are zeroed).
  bool coasting(std::vector<std::vector<Score>>& scores, const mrpt::poses::CPose2D& motion);
  /// Reweights the particles; returns each component's log share times its evidence.
  std::vector<double> weigh_components(const std::vector<std::vector<Score>>& scores, double temperature);
  void update_shares(std::vector<double> log_share);
  void summarise_rivals(const std::vector<std::vector<Score>>& scores);
  /// Drops faded components; returns, for each left, the index of its scores.
  std::vector<std::size_t> drop_faded_components();
  void merge_rivals(const std::vector<Cluster>& clusters);
  Estimate heaviest_place(const std::vector<Cluster>& clusters) const;
  void resample(bool coast, UpdateRecord& record);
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
