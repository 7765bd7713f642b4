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
  if (!(o.min_ess_share >= 0 && o.min_ess_share < 1)) bad("min_ess_share must lie in [0, 1)");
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
  rivals_.clear();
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
  rivals_.clear();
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
  const mrpt::poses::CPose2D motion = odometry - odometry_at_update_;
  if (updated_) {
    distance_ += odometry.distanceTo(odometry_last_);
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
  }
  const double temperature = tempering(log_weights_, scores);
  for (std::size_t i = 0; i < poses_.size(); ++i) log_weights_[i] += scores[i].log_likelihood / temperature;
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
  rec.temperature = temperature;

  // The estimate: the heaviest cluster.
  const auto& co = options_.convergence;
  std::vector<std::size_t> labels;
  const auto clusters = find_clusters(poses_, w, &quality, co.cluster_xy, co.cluster_theta, &labels);
  Estimate e;
  const Cluster& main = clusters.front();
  e.pose = main.mean;
  e.xy_std = main.xy_std;
  e.theta_std = main.theta_std;
  e.weight = main.weight;
  e.quality = main.quality;
  e.best_quality = main.best_quality;
  e.clusters = clusters.size();
  if (clusters.size() > 1) {
    e.second = clusters[1].mean;
    e.second_weight = clusters[1].weight;
    e.ambiguous = clusters[1].weight >= co.ambiguous_weight;
  }
  // Rivals: look-alike places the main cloud may drop by chance.
  update_rivals(motion, updated_, scan, e);
  if (!converged_) spawn_rivals(clusters, labels, w);
  for (const auto& r : rivals_) {
    if (r.age < co.updates) continue;  // a rival counts once it has held for a few updates
    ++e.rivals;
    if (r.fit > e.rival_fit) {
      e.rival_fit = r.fit;
      if (!e.ambiguous) e.second = r.mean;
    }
    e.ambiguous = true;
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

double Localizer::tempering(const std::vector<double>& log_weights, const std::vector<Score>& scores) const {
  const double target = options_.min_ess_share * static_cast<double>(log_weights.size());
  auto ess = [&](double t) {
    std::vector<double> l(log_weights);
    for (std::size_t i = 0; i < l.size(); ++i) l[i] += scores[i].log_likelihood / t;
    double s2 = 0;
    for (double x : normalised(l)) s2 += x * x;
    return s2 > 0 ? 1.0 / s2 : 0.0;
  };
  if (target <= 1 || ess(1.0) >= target) return 1.0;
  // ESS grows with the temperature: bisect on its logarithm.
  double lo = 0, hi = std::log(1e6);
  if (ess(std::exp(hi)) < target) return std::exp(hi);
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ess(std::exp(mid)) >= target ? hi : lo) = mid;
  }
  return std::exp(hi);
}

bool Localizer::distinct(const mrpt::poses::CPose2D& a, const mrpt::poses::CPose2D& b) const {
  const auto& c = options_.convergence;
  return std::hypot(a.x() - b.x(), a.y() - b.y()) > 2 * c.cluster_xy ||
         std::abs(std::remainder(a.phi() - b.phi(), 2 * M_PI)) > 2 * c.cluster_theta;
}

void Localizer::update_rivals(const mrpt::poses::CPose2D& motion, bool moved, const ScanModel& scan,
                              const Estimate& main) {
  const auto& c = options_.convergence;
  std::vector<Score> scores;
  std::vector<double> quality;
  // A rival starts from whatever particles the main cloud had there, often
  // off its place: a floor on its motion noise lets it find the place.
  odometry::MotionNoise roam = noise_;
  roam.xy_min = std::max(roam.xy_min, 0.03);
  roam.theta_min = std::max(roam.theta_min, 0.015);
  for (auto& r : rivals_) {
    if (moved)
      for (auto& p : r.poses) p = p + roam.sample(motion, rng_);
    scan.score(r.poses, scores);
    const double temperature = tempering(r.log_weights, scores);
    for (std::size_t i = 0; i < r.poses.size(); ++i) r.log_weights[i] += scores[i].log_likelihood / temperature;
    const std::vector<double> w = normalised(r.log_weights);
    quality.resize(scores.size());
    for (std::size_t i = 0; i < scores.size(); ++i) quality[i] = scores[i].quality;
    // One place: the whole set's mean and spread.
    const auto all = find_clusters(r.poses, w, &quality, 1e9, 2 * M_PI);
    r.mean = all.front().mean;
    r.fit = all.front().best_quality;
    r.xy_std = all.front().xy_std;
    r.theta_std = all.front().theta_std;
    ++r.age;
    const bool good = r.fit >= c.min_quality && r.fit >= main.best_quality - c.rival_margin &&
                      r.xy_std <= 2 * c.max_xy_std && r.theta_std <= 2 * c.max_theta_std;
    r.bad = good || r.age <= c.updates ? 0 : r.bad + 1;  // a few updates' grace to settle
    // Systematic resampling within the rival, at a fixed size.
    double s2 = 0;
    for (double x : w) s2 += x * x;
    if (1.0 / s2 < 0.5 * static_cast<double>(r.poses.size())) {
      std::uniform_real_distribution<double> u01(0.0, 1.0);
      std::vector<mrpt::poses::CPose2D> next;
      const double step = 1.0 / static_cast<double>(r.poses.size());
      double u = u01(rng_) * step, acc = w[0];
      std::size_t i = 0;
      for (std::size_t j = 0; j < r.poses.size(); ++j, u += step) {
        while (i + 1 < w.size() && acc < u) acc += w[++i];
        next.push_back(r.poses[i]);
      }
      r.poses = std::move(next);
      r.log_weights.assign(r.poses.size(), 0.0);
    }
  }
  // Failed rivals, and rivals that became the main cloud, are dropped.
  rivals_.erase(std::remove_if(rivals_.begin(), rivals_.end(),
                               [&](const Rival& r) { return r.bad >= c.updates || !distinct(r.mean, main.pose); }),
                rivals_.end());
}

void Localizer::spawn_rivals(const std::vector<Cluster>& clusters, const std::vector<std::size_t>& labels,
                             const std::vector<double>& w) {
  const auto& c = options_.convergence;
  for (std::size_t k = 1; k < clusters.size(); ++k) {
    if (static_cast<int>(rivals_.size()) >= c.max_rivals) return;
    const Cluster& cl = clusters[k];
    if (cl.weight < c.ambiguous_weight) break;  // heaviest first
    if (!distinct(cl.mean, clusters.front().mean)) continue;
    bool known = false;
    for (const auto& r : rivals_) known = known || !distinct(r.mean, cl.mean);
    if (known) continue;
    // The cluster's particles, resampled systematically to the rival's size.
    std::vector<std::size_t> members;
    double total = 0;
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (labels[i] == k) members.push_back(i), total += w[i];
    if (members.empty() || !(total > 0)) continue;
    Rival r;
    const auto n = static_cast<std::size_t>(std::max(1, c.rival_particles));
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const double step = total / static_cast<double>(n);
    double u = u01(rng_) * step, acc = w[members[0]];
    std::size_t m = 0;
    for (std::size_t j = 0; j < n; ++j, u += step) {
      while (m + 1 < members.size() && acc < u) acc += w[members[++m]];
      r.poses.push_back(poses_[members[m]]);
    }
    r.log_weights.assign(n, 0.0);
    r.mean = cl.mean;
    r.fit = cl.best_quality;
    rivals_.push_back(std::move(r));
  }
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
                    e.quality >= c.min_quality && e.rivals == 0;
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
