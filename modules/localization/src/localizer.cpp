#include "slam/localization/localizer.hpp"

#include <algorithm>
#include <functional>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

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

// The prior-weighted mean likelihood, in logs, of the best tenth (at least
// five) of `fits` (log-likelihood, prior weight); -inf if there are none.
// Reorders `fits`.
double best_fits_evidence(std::vector<std::pair<double, double>>& fits) {
  const std::size_t m = std::min(fits.size(), std::max<std::size_t>(5, fits.size() / 10));
  if (m == 0) return -std::numeric_limits<double>::infinity();
  std::nth_element(fits.begin(), fits.begin() + static_cast<std::ptrdiff_t>(m - 1), fits.end(), std::greater<>());
  double peak = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m; ++i) peak = std::max(peak, fits[i].first);
  double sum = 0, mass = 0;
  for (std::size_t i = 0; i < m; ++i) sum += fits[i].second * std::exp(fits[i].first - peak), mass += fits[i].second;
  return peak + std::log(sum / mass);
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
  if (!(r.coast_distance >= 0)) bad("coast_distance must be >= 0");
  const auto& c = o.convergence;
  if (!(c.cluster_xy > 0) || !(c.cluster_theta > 0)) bad("cluster_xy and cluster_theta must be > 0");
  if (!(c.min_weight > 0.5 && c.min_weight <= 1)) bad("converged_weight must lie in (0.5, 1]");
  if (c.updates < 1) bad("converged_updates must be >= 1");
  if (c.rival_particles < 1 || c.max_rivals < 0) bad("rival_particles must be >= 1, max_rivals >= 0");
  if (!(c.rival_fit_margin >= 0 && c.rival_fit_margin <= 1)) bad("rival_fit_margin must lie in [0, 1]");
  if (!(c.share_forgetting >= 0 && c.share_forgetting < 1)) bad("share_forgetting must lie in [0, 1)");
  if (!(c.rival_min_share > 0 && c.rival_min_share < c.rival_spawn_share && c.rival_spawn_share <= c.ambiguous_weight))
    bad("need 0 < rival_min_share < rival_spawn_share <= ambiguous_weight");
}

Localizer::Localizer(const LocalizerOptions& options, const odometry::MotionNoise& noise, const FreeSpace& free_space)
    : options_(options), noise_(noise), free_space_(free_space), rng_(options.seed) {
  check(options_);
}

void Localizer::start(std::vector<mrpt::poses::CPose2D> poses) {
  components_.assign(1, Component{});
  components_.reserve(static_cast<std::size_t>(options_.convergence.max_rivals) + 1);
  components_[0].log_weights.assign(poses.size(), 0.0);
  components_[0].poses = std::move(poses);
  started_ = true;
  coasted_ = 0;
  updated_ = false;
}

void Localizer::start_global() {
  std::vector<mrpt::poses::CPose2D> poses(static_cast<std::size_t>(options_.global_particles));
  for (auto& p : poses) p = free_space_.sample(rng_);
  start(std::move(poses));
}

void Localizer::start_at(const mrpt::poses::CPose2D& pose, double sigma_xy, double sigma_theta) {
  if (!(sigma_xy >= 0) || !(sigma_theta >= 0)) throw std::invalid_argument("[localize] initial spreads must be >= 0");
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<mrpt::poses::CPose2D> poses(static_cast<std::size_t>(options_.tracking_particles));
  for (auto& p : poses) {
    const double dx = sigma_xy * n01(rng_), dy = sigma_xy * n01(rng_), dt = sigma_theta * n01(rng_);
    p = mrpt::poses::CPose2D(pose.x() + dx, pose.y() + dy, pose.phi() + dt);
  }
  start(std::move(poses));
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

std::vector<mrpt::poses::CPose2D> Localizer::particles() const {
  std::vector<mrpt::poses::CPose2D> out;
  for (const auto& c : components_) out.insert(out.end(), c.poses.begin(), c.poses.end());
  return out;
}

std::vector<double> Localizer::weights() const {
  std::vector<double> out;
  for (const auto& c : components_)
    for (double w : normalised(c.log_weights)) out.push_back(c.share * w);
  return out;
}

std::size_t Localizer::particle_count() const {
  std::size_t n = 0;
  for (const auto& c : components_) n += c.poses.size();
  return n;
}

void Localizer::update(double t, const mrpt::poses::CPose2D& odometry, const ScanModel& scan) {
  if (!started_) throw std::logic_error("Localizer::update before start_global / start_at");
  const mrpt::poses::CPose2D motion = odometry - odometry_at_update_;
  if (updated_) move_particles(odometry, motion);
  odometry_last_ = odometry_at_update_ = odometry;
  leave_rivals_places();

  std::vector<std::vector<Score>> scores;
  double w_avg = 0;
  const double temperature = score_components(scan, scores, w_avg);
  const bool coast = coasting(scores, motion);
  update_shares(weigh_components(scores, temperature));

  UpdateRecord rec;
  rec.t = t;
  rec.distance = distance_;
  rec.particles = particle_count();
  rec.quality = w_avg;
  rec.coasting = coast;
  rec.temperature = temperature;

  summarise_rivals(scores);
  const std::vector<std::size_t> alive = drop_faded_components();

  // The cloud's places.
  const auto& co = options_.convergence;
  const auto& cloud = components_[0];
  const std::vector<double> w = normalised(cloud.log_weights);
  std::vector<double> quality(cloud.poses.size());
  for (std::size_t i = 0; i < quality.size(); ++i) quality[i] = scores[alive[0]][i].quality;
  std::vector<std::size_t> labels;
  const auto clusters = find_clusters(cloud.poses, w, &quality, co.cluster_xy, co.cluster_theta, &labels);
  double s2 = 0;
  for (double x : w) s2 += x * x;
  rec.ess = s2 > 0 ? 1.0 / s2 : 0.0;
  merge_rivals(clusters);

  Estimate e = heaviest_place(clusters);
  if (!coast) judge(e, w_avg, t);
  e.converged = converged_;
  if (converged_ && !coast) e.pose = scan.refine(e.pose);
  estimate_ = e;
  estimate_at_update_ = e.pose;
  rec.w_slow = w_slow_;
  rec.w_fast = w_fast_;

  // New rivals from the cloud's other places, while the search goes on.
  if (!converged_) spawn_rivals(clusters, labels, w);
  resample(coast, rec);
  rec.resampled_to = particle_count();
  rec.estimate = estimate_;
  history_.push_back(rec);
  updated_ = true;
}

void Localizer::move_particles(const mrpt::poses::CPose2D& odometry, const mrpt::poses::CPose2D& motion) {
  distance_ += odometry.distanceTo(odometry_last_);
  // While the search goes on, a floor on the motion noise lets the few
  // particles at a place, which rarely start on its peak, find it
  // (roughening, Gordon et al. 1993); a new rival, split off from the
  // cloud's particles there, gets it until it settles. The cloud and the
  // settled rivals move alike, so their evidence compares.
  odometry::MotionNoise roam = noise_;
  roam.xy_min = std::max(roam.xy_min, 0.03);
  roam.theta_min = std::max(roam.theta_min, 0.015);
  for (std::size_t k = 0; k < components_.size(); ++k) {
    const bool settling = !converged_ || (k > 0 && components_[k].age < options_.convergence.updates);
    for (auto& p : components_[k].poses) p = p + (settling ? roam : noise_).sample(motion, rng_);
  }
}

void Localizer::leave_rivals_places() {
  // A place belongs to one component: cloud particles that drifted into a
  // rival's place leave the cloud.
  if (components_.size() > 1)
    for (std::size_t i = 0; i < components_[0].poses.size(); ++i)
      for (std::size_t k = 1; k < components_.size(); ++k)
        if (!distinct(components_[0].poses[i], components_[k].summary.mean)) {
          components_[0].log_weights[i] = -std::numeric_limits<double>::infinity();
          break;
        }
}

double Localizer::score_components(const ScanModel& scan, std::vector<std::vector<Score>>& scores, double& w_avg) const {
  // One temperature for every component, so their evidence compares.
  scores.assign(components_.size(), {});
  double temperature = 1;
  for (std::size_t k = 0; k < components_.size(); ++k) {
    const auto& c = components_[k];
    scan.score(c.poses, scores[k]);
    temperature = std::max(temperature, tempering(c.log_weights, scores[k]));
    const auto prior = normalised(c.log_weights);
    for (std::size_t i = 0; i < c.poses.size(); ++i) w_avg += c.share * prior[i] * scores[k][i].quality;
  }
  return temperature;
}

bool Localizer::coasting(std::vector<std::vector<Score>>& scores, const mrpt::poses::CPose2D& motion) {
  // A scan the map explains nowhere near the tracked robot (people, a door
  // opened, a stretch the map got wrong) says nothing about where it is:
  // once converged, such an update only moves the particles (they coast on
  // the odometry) and neither counts towards losing the robot nor injects
  // random particles, which would otherwise win on any mediocre fit elsewhere.
  double best_fit = 0;
  for (const auto& sc : scores)
    for (const auto& x : sc) best_fit = std::max(best_fit, x.quality);
  // A robot carried off (kidnapped) fits nowhere near either: after
  // coast_distance of travel without a fit, updates count again.
  const bool blind = converged_ && best_fit < options_.convergence.min_quality;
  const bool coast = blind && coasted_ < options_.recovery.coast_distance;
  coasted_ = blind ? coasted_ + std::hypot(motion.x(), motion.y()) : 0.0;
  if (coast)
    for (auto& sc : scores)
      for (auto& x : sc) x.log_likelihood = 0;
  return coast;
}

std::vector<double> Localizer::weigh_components(const std::vector<std::vector<Score>>& scores, double temperature) {
  // Each component's share grows with how well its place explains the scan:
  // the prior-weighted mean likelihood of its best particles (a tenth, at
  // least five), not of all of them, so a component's spread (a rival just
  // split off, the cloud's stragglers) does not count against its place.
  std::vector<double> log_share(components_.size());
  std::vector<std::pair<double, double>> fits;  // (log-likelihood, prior weight)
  for (std::size_t k = 0; k < components_.size(); ++k) {
    auto& c = components_[k];
    const auto prior = normalised(c.log_weights);
    fits.clear();
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < c.poses.size(); ++i) {
      const double l = scores[k][i].log_likelihood / temperature;
      if (prior[i] > 0) fits.emplace_back(l, prior[i]);
      c.log_weights[i] = std::log(std::max(prior[i], 1e-300)) + l;
      top = std::max(top, c.log_weights[i]);
    }
    for (double& l : c.log_weights) l -= top;  // bounded
    log_share[k] = std::log(std::max(c.share, 1e-300)) + best_fits_evidence(fits);
  }
  return log_share;
}

void Localizer::update_shares(std::vector<double> log_share) {
  const std::size_t nc = components_.size();
  // The places' shares forget a little of their past at each update (map
  // errors repeat at every scan of a place, so its evidence is not
  // independent from scan to scan): a steady difference in fit still
  // decides, chance no longer adds up to a decision between look-alikes.
  if (nc > 1) {
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < nc; ++k) top = std::max(top, std::log(std::max(components_[k].share, 1e-300)));
    for (std::size_t k = 0; k < nc; ++k)
      log_share[k] -= options_.convergence.share_forgetting * (std::log(std::max(components_[k].share, 1e-300)) - top);
  }
  // A new rival starts from the cloud's particles near its place, often off
  // it: its share stands still for its first few updates while they settle.
  // Once settled it starts even with the cloud: its share so far measured
  // how well the cloud's particles had landed there, not how well the place
  // explains the scans; from now on only that counts.
  double settling = 0;
  for (std::size_t k = 1; k < nc; ++k) {
    const int age = components_[k].age++;
    if (age < options_.convergence.updates) {
      settling += components_[k].share;
      log_share[k] = -std::numeric_limits<double>::infinity();
    } else if (age == options_.convergence.updates) {
      log_share[k] += std::log(std::max(components_[0].share, 1e-300)) - std::log(std::max(components_[k].share, 1e-300));
    }
  }
  const auto shares = normalised(log_share);
  for (std::size_t k = 0; k < nc; ++k)
    if (std::isfinite(log_share[k])) components_[k].share = shares[k] * (1 - settling);
}

void Localizer::summarise_rivals(const std::vector<std::vector<Score>>& scores) {
  // Each rival's place.
  for (std::size_t k = 1; k < components_.size(); ++k) {
    auto& r = components_[k];
    std::vector<double> q(r.poses.size());
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = scores[k][i].quality;
    r.summary = find_clusters(r.poses, normalised(r.log_weights), &q, 1e9, 2 * M_PI).front();
  }
}

std::vector<std::size_t> Localizer::drop_faded_components() {
  // Rivals end when the scans leave them too little of the belief; a cloud
  // that lost out to its rivals hands over to the best of them.
  const double min_share = options_.convergence.rival_min_share;
  std::vector<std::size_t> alive;  // component -> its scores
  for (std::size_t k = 0; k < components_.size(); ++k) alive.push_back(k);
  for (std::size_t k = components_.size(); k-- > 1;)
    if (components_[k].share < min_share) {
      components_.erase(components_.begin() + static_cast<std::ptrdiff_t>(k));
      alive.erase(alive.begin() + static_cast<std::ptrdiff_t>(k));
    }
  if (components_.size() > 1 && components_[0].share < min_share) {
    std::size_t best = 1;
    for (std::size_t k = 2; k < components_.size(); ++k)
      if (components_[k].share > components_[best].share) best = k;
    components_[0] = std::move(components_[best]);
    alive[0] = alive[best];
    components_.erase(components_.begin() + static_cast<std::ptrdiff_t>(best));
    alive.erase(alive.begin() + static_cast<std::ptrdiff_t>(best));
  }
  double total = 0;
  for (const auto& c : components_) total += c.share;
  for (auto& c : components_) c.share /= total;
  return alive;
}

void Localizer::merge_rivals(const std::vector<Cluster>& clusters) {
  // Rivals that reached a place the cloud holds too, or another rival's,
  // are one place: the heavier keeps it and takes their share.
  auto& cloud = components_[0];
  for (std::size_t k = components_.size(); k-- > 1;) {
    auto& r = components_[k];
    bool merged = false;
    if (!clusters.empty() && cloud.share * clusters.front().weight >= options_.convergence.ambiguous_weight &&
        !distinct(r.summary.mean, clusters.front().mean)) {
      cloud.share += r.share;
      merged = true;
    }
    for (std::size_t j = 1; j < k && !merged; ++j)
      if (!distinct(r.summary.mean, components_[j].summary.mean)) {
        components_[j].share += r.share;
        merged = true;
      }
    if (merged) components_.erase(components_.begin() + static_cast<std::ptrdiff_t>(k));
  }
}

Estimate Localizer::heaviest_place(const std::vector<Cluster>& clusters) const {
  // The estimate: the heaviest place, over the cloud's clusters and the rivals.
  struct Place {
    double weight;
    const Cluster* cluster;
  };
  std::vector<Place> places;
  for (const auto& cl : clusters) places.push_back({components_[0].share * cl.weight, &cl});
  for (std::size_t k = 1; k < components_.size(); ++k) places.push_back({components_[k].share, &components_[k].summary});
  std::stable_sort(places.begin(), places.end(), [](const Place& a, const Place& b) { return a.weight > b.weight; });
  Estimate e;
  const Cluster& top = *places.front().cluster;
  e.pose = top.mean;
  e.xy_std = top.xy_std;
  e.theta_std = top.theta_std;
  e.weight = places.front().weight;
  e.quality = top.quality;
  e.best_quality = top.best_quality;
  e.clusters = places.size();
  e.rivals = components_.size() - 1;
  for (std::size_t k = 1; k < places.size(); ++k) {
    if (!distinct(places[k].cluster->mean, top.mean)) continue;
    e.second = places[k].cluster->mean;
    e.second_weight = places[k].weight;
    e.second_quality = places[k].cluster->quality;
    e.ambiguous = e.second_weight >= options_.convergence.ambiguous_weight;
    break;
  }
  return e;
}

void Localizer::resample(bool coast, UpdateRecord& rec) {
  // Augmented MCL: inject random particles into the cloud when the
  // short-term fit falls well below the long-term one.
  const auto& r = options_.recovery;
  double inject = 0;
  if (r.enabled && w_slow_ > 0 && !coast) inject = std::clamp(1.0 - w_fast_ / (r.threshold * w_slow_), 0.0, r.max_share);
  const std::vector<double> wc = normalised(components_[0].log_weights);
  double c2 = 0;
  for (double x : wc) c2 += x * x;
  if (inject > 0 || 1.0 / c2 < options_.resample_threshold * static_cast<double>(wc.size()))
    resample_cloud(wc, inject, rec);
  for (std::size_t k = 1; k < components_.size(); ++k)
    resample_rival(components_[k], normalised(components_[k].log_weights));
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

void Localizer::resample_rival(Component& r, const std::vector<double>& w) {
  double s2 = 0;
  for (double x : w) s2 += x * x;
  // Settling rivals resample at every update, so they close in on their place.
  if (r.age > options_.convergence.updates && 1.0 / s2 >= 0.5 * static_cast<double>(r.poses.size())) return;
  // Systematic, at the rival's fixed size.
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<mrpt::poses::CPose2D> next;
  next.reserve(r.poses.size());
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

void Localizer::spawn_rivals(const std::vector<Cluster>& clusters, const std::vector<std::size_t>& labels,
                             const std::vector<double>& w) {
  const auto& c = options_.convergence;
  // Every other place with a real share becomes a component of its own;
  // the cloud keeps its main one.
  std::normal_distribution<double> n01(0.0, 1.0);
  for (std::size_t k = 1; k < clusters.size(); ++k) {
    if (static_cast<int>(components_.size()) - 1 >= c.max_rivals) return;
    const Cluster& cl = clusters[k];
    // A place's weight this early says more about where the scattered
    // particles happened to land than about the place: one whose best
    // particle fits nearly as well as the main place's splits off too.
    if (components_[0].share * cl.weight < c.rival_spawn_share &&
        cl.best_quality < clusters.front().best_quality - c.rival_fit_margin)
      continue;
    bool known = false;
    for (std::size_t j = 1; j < components_.size(); ++j) known = known || !distinct(components_[j].summary.mean, cl.mean);
    if (known) continue;
    // The cluster's particles leave the cloud, resampled to the rival's size.
    std::vector<std::size_t> members;
    double total = 0;
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (labels[i] == k) members.push_back(i), total += w[i];
    if (members.empty() || !(total > 0)) continue;
    Component r;
    const auto n = static_cast<std::size_t>(c.rival_particles);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const double step = total / static_cast<double>(n);
    double u = u01(rng_) * step, acc = w[members[0]];
    std::size_t m = 0;
    // Spread over the place, so the rival covers its peak even when the
    // cloud's particles there missed it.
    const double sxy = std::max(cl.xy_std, 0.1), sth = std::max(cl.theta_std, 0.05);
    for (std::size_t j = 0; j < n; ++j, u += step) {
      while (m + 1 < members.size() && acc < u) acc += w[members[++m]];
      const auto& p = components_[0].poses[members[m]];
      r.poses.emplace_back(p.x() + sxy * n01(rng_), p.y() + sxy * n01(rng_), p.phi() + sth * n01(rng_));
    }
    r.log_weights.assign(n, 0.0);
    r.summary = cl;
    r.share = components_[0].share * total;
    components_[0].share = std::max(0.0, components_[0].share - r.share);
    for (const std::size_t i : members) components_[0].log_weights[i] = -std::numeric_limits<double>::infinity();
    components_.push_back(std::move(r));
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

void Localizer::resample_cloud(const std::vector<double>& w, double inject, UpdateRecord& rec) {
  auto& cloud = components_[0];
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
      p = cloud.poses[std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()), cloud.poses.size() - 1)];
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
      next.push_back(cloud.poses[i]);
    }
  }
  next.insert(next.end(), random.begin(), random.end());
  cloud.poses = std::move(next);
  cloud.log_weights.assign(cloud.poses.size(), 0.0);
  rec.resampled_to = cloud.poses.size();
  rec.injected = random.size();
}

}  // namespace slam::localization
