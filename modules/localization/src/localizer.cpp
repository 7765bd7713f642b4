#include "slam/localization/localizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "slam/localization/clusters.hpp"
#include "slam/localization/kld.hpp"

namespace slam::localization {
namespace {

std::vector<double> normalised(const std::vector<double>& log_w) {
  std::vector<double> w(log_w.size(), 0.0);
  if (w.empty()) return w;
  double top = -std::numeric_limits<double>::infinity();
  for (double l : log_w)
    if (std::isfinite(l)) top = std::max(top, l);
  if (!std::isfinite(top)) {
    std::fill(w.begin(), w.end(), 1.0 / static_cast<double>(w.size()));
    return w;
  }
  double sum = 0;
  for (std::size_t i = 0; i < w.size(); ++i) sum += w[i] = std::isfinite(log_w[i]) ? std::exp(log_w[i] - top) : 0.0;
  for (double& x : w) x /= sum;
  return w;
}

}  // namespace

void check(const LocalizerOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("[localize] " + what); };
  if (o.kld.min_particles < 1) bad("min_particles must be >= 1");
  if (o.kld.max_particles < o.kld.min_particles) bad("max_particles must be >= min_particles");
  if (o.global_particles < 1 || o.tracking_particles < 1) bad("global_particles and tracking_particles must be >= 1");
  if (!(o.kld.epsilon > 0) || !(o.kld.delta > 0 && o.kld.delta < 1)) bad("kld_epsilon must be > 0, kld_delta in (0, 1)");
  if (!(o.kld.bin_xy > 0) || !(o.kld.bin_theta > 0)) bad("kld_bin_xy and kld_bin_theta must be > 0");
  if (!(o.update_distance >= 0) || !(o.update_angle >= 0)) bad("update_distance and update_angle must be >= 0");
  if (!(o.resample_threshold >= 0 && o.resample_threshold <= 1)) bad("resample_threshold must lie in [0, 1]");
  const auto& r = o.recovery;
  if (!(r.alpha_slow > 0 && r.alpha_slow < r.alpha_fast && r.alpha_fast <= 1))
    bad("recovery needs 0 < alpha_slow < alpha_fast <= 1");
  if (!(r.max_share >= 0 && r.max_share < 1)) bad("recovery_max_share must lie in [0, 1)");
  if (!(r.threshold > 0 && r.threshold <= 1)) bad("recovery_threshold must lie in (0, 1]");
  const auto& c = o.convergence;
  if (!(c.cluster_xy > 0) || !(c.cluster_theta > 0)) bad("cluster_xy and cluster_theta must be > 0");
  if (!(c.min_weight > 0.5 && c.min_weight <= 1)) bad("converged_weight must lie in (0.5, 1]");
  if (c.updates < 1) bad("converged_updates must be >= 1");
}

Localizer::Localizer(const LocalizerOptions& options, const odometry::MotionNoise& noise, const FreeSpace& free_space)
    : options_(options), noise_(noise), free_space_(free_space), rng_(options.seed) {
  check(options_);
}

void Localizer::start_global() {
  poses_.resize(static_cast<std::size_t>(options_.global_particles));
  for (auto& p : poses_) p = free_space_.sample(rng_);
  log_weights_.assign(poses_.size(), 0.0);
  started_ = true;
  updated_ = false;
}

void Localizer::start_at(const mrpt::poses::CPose2D& pose, double sigma_xy, double sigma_theta) {
  if (!(sigma_xy >= 0) || !(sigma_theta >= 0)) throw std::invalid_argument("[localize] initial spreads must be >= 0");
  std::normal_distribution<double> n01(0.0, 1.0);
  poses_.resize(static_cast<std::size_t>(options_.tracking_particles));
  for (auto& p : poses_) {
    const double dx = sigma_xy * n01(rng_), dy = sigma_xy * n01(rng_), dt = sigma_theta * n01(rng_);
    p = mrpt::poses::CPose2D(pose.x() + dx, pose.y() + dy, pose.phi() + dt);
  }
  log_weights_.assign(poses_.size(), 0.0);
  started_ = true;
  updated_ = false;
}

bool Localizer::due(const mrpt::poses::CPose2D& odometry) const {
  if (!updated_) return true;
  const mrpt::poses::CPose2D d = odometry - odometry_at_update_;
  return std::hypot(d.x(), d.y()) >= options_.update_distance || std::abs(d.phi()) >= options_.update_angle;
}

void Localizer::follow(double t, const mrpt::poses::CPose2D& odometry) {
  (void)t;
  if (!updated_) throw std::logic_error("Localizer::follow before the first update");
  distance_ += odometry.distanceTo(odometry_last_);
  odometry_last_ = odometry;
  estimate_.pose = estimate_at_update_ + (odometry - odometry_at_update_);
}

std::vector<double> Localizer::weights() const { return normalised(log_weights_); }

void Localizer::update(double t, const mrpt::poses::CPose2D& odometry, const ScanModel& scan) {
  if (!started_) throw std::logic_error("Localizer::update before start_global / start_at");
  if (updated_) {
    distance_ += odometry.distanceTo(odometry_last_);
    const mrpt::poses::CPose2D motion = odometry - odometry_at_update_;
    for (auto& p : poses_) p = p + noise_.sample(motion, rng_);
  }
  odometry_last_ = odometry_at_update_ = odometry;

  std::vector<Score> scores;
  scan.score(poses_, scores);
  const std::vector<double> prior = normalised(log_weights_);
  std::vector<double> quality(poses_.size());
  double w_avg = 0;
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    quality[i] = scores[i].quality;
    w_avg += prior[i] * quality[i];
    log_weights_[i] += scores[i].log_likelihood;
  }
  // Keep the log-weights bounded.
  const double top = *std::max_element(log_weights_.begin(), log_weights_.end());
  if (std::isfinite(top))
    for (double& l : log_weights_) l -= top;
  const std::vector<double> w = normalised(log_weights_);
  double s2 = 0;
  for (double x : w) s2 += x * x;

  UpdateRecord rec;
  rec.t = t;
  rec.distance = distance_;
  rec.particles = poses_.size();
  rec.resampled_to = poses_.size();
  rec.ess = s2 > 0 ? 1.0 / s2 : 0.0;
  rec.quality = w_avg;

  // The estimate: the heaviest cluster.
  const auto& co = options_.convergence;
  const auto clusters = find_clusters(poses_, w, &quality, co.cluster_xy, co.cluster_theta);
  Estimate e;
  const Cluster& main = clusters.front();
  e.pose = main.mean;
  e.xy_std = main.xy_std;
  e.theta_std = main.theta_std;
  e.weight = main.weight;
  e.quality = main.quality;
  e.clusters = clusters.size();
  if (clusters.size() > 1) {
    e.second = clusters[1].mean;
    e.second_weight = clusters[1].weight;
    e.ambiguous = clusters[1].weight >= co.ambiguous_weight;
  }
  judge(e, w_avg, t);
  e.converged = converged_;
  if (converged_) e.pose = scan.refine(e.pose);
  estimate_ = e;
  estimate_at_update_ = e.pose;
  rec.w_slow = w_slow_;
  rec.w_fast = w_fast_;

  // Augmented MCL: inject random particles when the short-term quality falls
  // well below the long-term one.
  const auto& r = options_.recovery;
  double inject = 0;
  if (r.enabled && w_slow_ > 0) inject = std::clamp(1.0 - w_fast_ / (r.threshold * w_slow_), 0.0, r.max_share);
  if (inject > 0 || rec.ess < options_.resample_threshold * static_cast<double>(poses_.size()))
    resample(w, inject, rec);
  rec.estimate = estimate_;
  history_.push_back(rec);
  updated_ = true;
}

void Localizer::judge(const Estimate& e, double w_avg, double t) {
  const auto& c = options_.convergence;
  if (!updated_) {
    w_slow_ = w_fast_ = w_avg;
  } else {
    w_slow_ += options_.recovery.alpha_slow * (w_avg - w_slow_);
    w_fast_ += options_.recovery.alpha_fast * (w_avg - w_fast_);
  }
  const bool good = e.weight >= c.min_weight && e.xy_std <= c.max_xy_std && e.theta_std <= c.max_theta_std &&
                    e.quality >= c.min_quality;
  // The event is dated at the first update of the streak that decided it.
  const std::size_t index = history_.size();  // this update's index
  auto event = [&](bool converged) {
    const std::size_t first = index + 1 - static_cast<std::size_t>(c.updates);
    const bool now = first == index;
    events_.push_back({converged, first, now ? t : history_[first].t, now ? distance_ : history_[first].distance});
  };
  if (good) {
    bad_run_ = 0;
    if (++good_run_ >= c.updates && !converged_) {
      converged_ = true;
      event(true);
      // The long-term average starts from the converged quality, so a later
      // collapse is measured against tracking, not against the search.
      w_slow_ = w_fast_ = e.quality;
    }
  } else {
    good_run_ = 0;
    if (++bad_run_ >= c.updates && converged_) {
      converged_ = false;
      event(false);
    }
  }
}

void Localizer::resample(const std::vector<double>& w, double inject, UpdateRecord& rec) {
  const auto& k = options_.kld;
  // Fox's KLD-sampling decides the count: draw until the bins the draws fill
  // need no more particles. Random (injected) draws are kept; the draws
  // from the weights only count bins and are redone systematically below,
  // whose low variance keeps two equally good modes near their shares.
  std::vector<double> cumulative(w.size());
  double acc = 0;
  for (std::size_t i = 0; i < w.size(); ++i) cumulative[i] = acc += w[i];
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  KldBins bins(k);
  std::vector<mrpt::poses::CPose2D> random;
  std::size_t n = 0, target = static_cast<std::size_t>(k.min_particles);
  const auto ceiling = static_cast<std::size_t>(k.max_particles);
  while (n < target && n < ceiling) {
    mrpt::poses::CPose2D p;
    if (inject > 0 && u01(rng_) < inject) {
      p = free_space_.sample(rng_);
      random.push_back(p);
    } else {
      const double u = u01(rng_) * acc;
      const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
      p = poses_[std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()), poses_.size() - 1)];
    }
    ++n;
    if (bins.add(p.x(), p.y(), p.phi()))
      target = std::max<std::size_t>(target, static_cast<std::size_t>(
                                                 std::ceil(kld_bound(bins.count(), k.epsilon, k.delta))));
  }
  const std::size_t m = n - random.size();
  std::vector<mrpt::poses::CPose2D> next;
  next.reserve(n);
  if (m > 0) {
    const double step = acc / static_cast<double>(m);
    double u = u01(rng_) * step;
    std::size_t i = 0;
    for (std::size_t j = 0; j < m; ++j, u += step) {
      while (i + 1 < w.size() && cumulative[i] < u) ++i;
      next.push_back(poses_[i]);
    }
  }
  next.insert(next.end(), random.begin(), random.end());
  poses_ = std::move(next);
  log_weights_.assign(poses_.size(), 0.0);
  rec.resampled_to = poses_.size();
  rec.injected = random.size();
}

}  // namespace slam::localization
