#include "slam/rbpf_slam/rbpf_slam.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "slam/rbpf_slam/map_update.hpp"
#include "slam/rbpf_slam/resampling.hpp"
#include "slam/parallel/parallel.hpp"

namespace slam::rbpf_slam {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void check(const RbpfOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("[slam] " + what); };
  if (o.particles < 1) bad("particles must be >= 1");
  if (!(o.map.resolution > 0)) bad("map resolution must be > 0");
  if (!(o.temperature > 0)) bad("temperature must be > 0");
  if (!(o.weight_beams >= 0)) bad("weight_beams must be >= 0");
  if (!(o.prior_jitter >= 0)) bad("prior_jitter must be >= 0");
  if (!(o.map.max_logodds > 0) || !(o.map.min_logodds < 0)) bad("max_logodds must be > 0 and min_logodds < 0");
  if (o.map.max_logodds * GridMap::kScale > 32000 || o.map.min_logodds * GridMap::kScale < -32000)
    bad("log-odds clamps must lie within +-320");
  if (o.match.theta_step < 0 || o.match.search_theta < 0 || o.match.search_xy < 0) bad("search windows must be >= 0");
  if (o.proposal != "laplace" && o.proposal != "sampled") bad("proposal must be laplace or sampled");
  if (!(o.match.proposal_scale > 0)) bad("proposal_scale must be > 0");
  if (!(o.match.sample_xy > 0) || !(o.match.sample_theta > 0)) bad("sample_xy and sample_theta must be > 0");
  if (o.online_estimate != "best" && o.online_estimate != "mean") bad("online_estimate must be best or mean");
  resampling_method(o.resampling);
}

}  // namespace

RbpfSlam::RbpfSlam(const RbpfOptions& options, const odometry::MotionNoise& noise)
    : options_(options),
      noise_(noise),
      matcher_(options.match, options.map),
      shared_map_(options.map.resolution),
      shared_hit_means_(options.map.resolution) {
  check(options_);
}

std::vector<std::size_t> RbpfSlam::distinct_ancestors(const std::vector<std::size_t>& lags) const {
  std::vector<std::size_t> out;
  for (std::size_t lag : lags) {
    std::vector<const PathNode*> at;
    for (const auto& p : particles_) {
      const PathNode* n = p.path.get();
      for (std::size_t k = 0; k < lag && n && n->parent; ++k) n = n->parent.get();
      at.push_back(n);
    }
    std::sort(at.begin(), at.end());
    out.push_back(static_cast<std::size_t>(std::unique(at.begin(), at.end()) - at.begin()));
  }
  return out;
}

void RbpfSlam::start_from(const GridMap& map, const mrpt::poses::CPose2D& pose) {
  if (!particles_.empty()) throw std::logic_error("RbpfSlam::start_from after the first scan");
  if (std::abs(map.resolution() - options_.map.resolution) > 1e-9)
    throw std::invalid_argument("RbpfSlam::start_from: the map's resolution differs from the filter's");
  initial_map_ = std::make_shared<const GridMap>(map);
  initial_pose_ = pose;
}

double RbpfSlam::memory_lower_bound(const RbpfOptions& o, double width, double height) {
  // GridMap::reserve keeps 4 spare tiles on each side.
  const double tile_m = GridMap::kTileSize * o.map.resolution;
  const double tiles = (std::ceil(width / tile_m) + 9) * (std::ceil(height / tile_m) + 9);
  const double table = tiles * sizeof(std::shared_ptr<GridMap::Tile>);
  const double maps = o.single_map ? 1.0 : static_cast<double>(o.particles);
  return static_cast<double>(o.particles) * (sizeof(Particle) + sizeof(PathNode)) + maps * table;
}

void RbpfSlam::initialise(const ScanInput& in, const ScanGeometry& scan) {
  GridMap first = initial_map_ ? *initial_map_ : GridMap(options_.map.resolution);
  const mrpt::poses::CPose2D start = initial_map_ ? initial_pose_ : in.odometry;
  initial_map_.reset();
  // A saved map has no mean hit points: its cells' centres stand in until new hits arrive.
  GridMap means(options_.map.resolution);
  insert_scan(first, options_.map.hit_means ? &means : nullptr, scan, start, options_.map);
  const auto node = std::make_shared<const PathNode>(PathNode{0, start, nullptr});
  const GridMap empty(options_.map.resolution);
  particles_.assign(static_cast<std::size_t>(options_.particles),
                    Particle{start, 0.0, options_.single_map ? empty : first, options_.single_map ? empty : means, node});
  if (options_.single_map) shared_map_ = first, shared_hit_means_ = means;
  odometry_at_update_ = in.odometry;
  stats_.updates = 1;
}

void RbpfSlam::process(const ScanInput& in) {
  if (!in.scan) throw std::invalid_argument("RbpfSlam::process: scan is null");
  if (!std::isfinite(in.odometry.x()) || !std::isfinite(in.odometry.y()) || !std::isfinite(in.odometry.phi()))
    throw std::invalid_argument("the odometry pose is not finite");
  // Stamps only label the poses: scans are processed in the order given (file
  // order), since some logs' stamps run backwards (Intel's, 631 times).
  const ScanGeometry scan = make_scan_geometry(*in.scan, options_.map, options_.match);
  if (particles_.empty()) {
    stamps_.push_back(in.t);
    odometry_.push_back(in.odometry);
    initialise(in, scan);
  } else {
    // Pure odometry between updates.
    auto t0 = Clock::now();
    const mrpt::poses::CPose2D step = in.odometry - odometry_.back();
    for (auto& p : particles_) p.pose = p.pose + step;
    stamps_.push_back(in.t);
    odometry_.push_back(in.odometry);
    const mrpt::poses::CPose2D motion = in.odometry - odometry_at_update_;
    stats_.seconds.predict += since(t0);
    if (std::hypot(motion.x(), motion.y()) >= options_.update_distance ||
        std::abs(motion.phi()) >= options_.update_angle)
      update(scan, motion);
  }
  ++stats_.scans;
  record_online(in.t);
}

void RbpfSlam::update(const ScanGeometry& scan, const mrpt::poses::CPose2D& motion) {
  const std::size_t scan_index = stamps_.size() - 1;
  const std::uint64_t update_index = stats_.updates;
  // Motion prior around the odometry prediction; the same growth law as
  // odometry::MotionNoise::sample, floored so the prior never degenerates.
  const double dist = std::hypot(motion.x(), motion.y()), rot = std::abs(motion.phi());
  const double res = options_.map.resolution;
  const double sigma_xy = std::max({noise_.xy_min, noise_.xy_per_m * dist + noise_.xy_per_rad * rot, res / 4});
  const double sigma_th = std::max({noise_.theta_min, noise_.theta_per_rad * rot + noise_.theta_per_m * dist, 1e-3});

  auto t0 = Clock::now();
  propose(scan.match_points, sigma_xy, sigma_th, update_index);
  stats_.seconds.match += since(t0);

  t0 = Clock::now();
  std::vector<double> logw(particles_.size());
  for (std::size_t i = 0; i < particles_.size(); ++i) logw[i] = particles_[i].log_weight;
  const double top = *std::max_element(logw.begin(), logw.end());
  for (std::size_t i = 0; i < particles_.size(); ++i) particles_[i].log_weight -= top;  // keep them bounded
  const auto w = normalized_weights(logw);
  const double ess = effective_sample_size(w);
  stats_.ess.push_back(ess);
  stats_.seconds.weight += since(t0);

  t0 = Clock::now();
  if (particles_.size() > 1 && ess < options_.resample_threshold * static_cast<double>(particles_.size())) {
    resample_particles(w, update_index);
    stats_.resample_scans.push_back(scan_index);
  }
  stats_.seconds.resample += since(t0);

  t0 = Clock::now();
  integrate(scan, scan_index);
  stats_.seconds.map_update += since(t0);
  odometry_at_update_ = odometry_.back();
  ++stats_.updates;
}

void RbpfSlam::propose(const std::vector<Point2>& points, double sigma_xy, double sigma_th,
                       std::uint64_t update_index) {
  // Scan-matched proposal and weights, one independent random stream per particle.
  evaluations_.assign(particles_.size(), 0);
  failed_.assign(particles_.size(), 0);
  // Log-likelihood -> log-weight: / temperature, or as weight_beams independent beams.
  const double beams = options_.weight_beams / static_cast<double>(std::max<std::size_t>(1, points.size()));
  auto weigh = [&](double log_likelihood) {
    return options_.weight_beams > 0 ? log_likelihood * beams : log_likelihood / options_.temperature;
  };
  parallel::for_each(particles_.size(), [&](std::size_t i) {
    Particle& p = particles_[i];
    std::mt19937_64 rng(stream_seed(options_.seed, update_index, i));
    const GridMap& map = options_.single_map ? shared_map_ : p.map;
    const GridMap* means =
        options_.map.hit_means ? (options_.single_map ? &shared_hit_means_ : &p.hit_means) : nullptr;
    if (points.empty()) return;  // nothing to match: odometry only
    std::normal_distribution<double> n01(0.0, 1.0);
    if (options_.improved_proposal && options_.proposal == "sampled") {
      const Proposal m = matcher_.match_sampled(map, points, p.pose, sigma_xy, sigma_th, means);
      evaluations_[i] = m.evaluations;
      if (m.matched) {
        p.pose = ProposalMatcher::sample(m, rng);
        p.log_weight += weigh(m.log_normalizer);
        return;
      }
      // The match failed: the motion model proposes, the likelihood weights.
      failed_[i] = 1;
      p.pose = mrpt::poses::CPose2D(p.pose.x() + sigma_xy * n01(rng), p.pose.y() + sigma_xy * n01(rng),
                                    p.pose.phi() + sigma_th * n01(rng));
      p.log_weight += weigh(matcher_.log_likelihood(map, points, p.pose, means));
    } else if (options_.improved_proposal) {
      // The proposal uses the full likelihood; only the weights are tempered.
      mrpt::poses::CPose2D centre = p.pose;
      if (options_.prior_jitter > 0) {
        const double j = options_.prior_jitter;
        centre = mrpt::poses::CPose2D(p.pose.x() + j * sigma_xy * n01(rng), p.pose.y() + j * sigma_xy * n01(rng),
                                      p.pose.phi() + j * sigma_th * n01(rng));
      }
      const Proposal m = matcher_.match(map, points, centre, sigma_xy, sigma_th, 1.0, means);
      p.pose = ProposalMatcher::sample(m, rng);
      p.log_weight += weigh(m.log_normalizer);
      evaluations_[i] = m.evaluations;
    } else {
      // Source report: noisy prediction, then the best offset of the correlation grid, weighted by its score.
      const mrpt::poses::CPose2D noisy(p.pose.x() + sigma_xy * n01(rng), p.pose.y() + sigma_xy * n01(rng),
                                       p.pose.phi() + sigma_th * n01(rng));
      const Proposal m = matcher_.match(map, points, noisy, 1e6, 1e6, 1.0, means);
      p.pose = m.best;
      p.log_weight += weigh(m.best_log_likelihood);
      evaluations_[i] = m.evaluations;
    }
  });
  if (!points.empty()) {
    stats_.matches += particles_.size();
    stats_.match_points += points.size();
    for (int e : evaluations_) stats_.refine_evaluations += static_cast<std::size_t>(e);
    for (char f : failed_) stats_.failed_matches += static_cast<std::size_t>(f);
  }
}

void RbpfSlam::resample_particles(const std::vector<double>& weights, std::uint64_t update_index) {
  std::mt19937_64 rng(stream_seed(options_.seed, update_index, ~0ULL));
  const auto parents = resample(weights, particles_.size(), resampling_method(options_.resampling), rng);
  std::vector<Particle> next;
  next.reserve(parents.size());
  for (std::size_t k : parents) {
    next.push_back(particles_[k]);  // copies the tile-pointer table only
    next.back().log_weight = 0;
  }
  particles_ = std::move(next);
}

void RbpfSlam::integrate(const ScanGeometry& scan, std::size_t scan_index) {
  if (options_.single_map) {
    insert_scan(shared_map_, options_.map.hit_means ? &shared_hit_means_ : nullptr, scan,
                particles_[best_particle()].pose, options_.map);
  } else {
    parallel::for_each(particles_.size(), [&](std::size_t i) {
      Particle& p = particles_[i];
      insert_scan(p.map, options_.map.hit_means ? &p.hit_means : nullptr, scan, p.pose, options_.map);
    });
  }
  for (auto& p : particles_) p.path = std::make_shared<const PathNode>(PathNode{scan_index, p.pose, p.path});
}

void RbpfSlam::record_online(double t) {
  if (options_.online_estimate == "best") {
    online_.push_back({t, particles_[best_particle()].pose});
    return;
  }
  std::vector<double> logw(particles_.size());
  for (std::size_t i = 0; i < particles_.size(); ++i) logw[i] = particles_[i].log_weight;
  const auto w = normalized_weights(logw);
  double x = 0, y = 0, c = 0, s = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const auto& p = particles_[i].pose;
    x += w[i] * p.x();
    y += w[i] * p.y();
    c += w[i] * std::cos(p.phi());
    s += w[i] * std::sin(p.phi());
  }
  online_.push_back({t, mrpt::poses::CPose2D(x, y, std::atan2(s, c))});
}

std::size_t RbpfSlam::best_particle() const {
  std::size_t best = 0;
  for (std::size_t i = 1; i < particles_.size(); ++i)
    if (particles_[i].log_weight > particles_[best].log_weight) best = i;
  return best;
}

const GridMap& RbpfSlam::best_map() const {
  if (options_.single_map || particles_.empty()) return shared_map_;
  return particles_[best_particle()].map;
}

std::vector<odometry::TimedPose> RbpfSlam::best_trajectory() const {
  std::vector<odometry::TimedPose> out;
  if (particles_.empty()) return out;
  std::vector<const PathNode*> nodes;
  for (const PathNode* n = particles_[best_particle()].path.get(); n; n = n->parent.get()) nodes.push_back(n);
  std::reverse(nodes.begin(), nodes.end());
  out.reserve(stamps_.size());
  std::size_t k = 0;
  for (std::size_t s = 0; s < stamps_.size(); ++s) {
    while (k + 1 < nodes.size() && nodes[k + 1]->scan <= s) ++k;
    const PathNode& n = *nodes[k];
    out.push_back({stamps_[s], n.pose + (odometry_[s] - odometry_[n.scan])});
  }
  return out;
}

std::size_t RbpfSlam::map_memory_bytes() const {
  std::vector<const GridMap::Tile*> tiles;
  std::size_t tables = shared_map_.table_bytes() + shared_hit_means_.table_bytes();
  shared_map_.collect_tiles(tiles);
  shared_hit_means_.collect_tiles(tiles);
  for (const auto& p : particles_) {
    p.map.collect_tiles(tiles);
    p.hit_means.collect_tiles(tiles);
    tables += p.map.table_bytes() + p.hit_means.table_bytes();
  }
  std::sort(tiles.begin(), tiles.end());
  tiles.erase(std::unique(tiles.begin(), tiles.end()), tiles.end());
  return tiles.size() * sizeof(GridMap::Tile) + tables;
}

std::vector<mrpt::poses::CPose2D> RbpfSlam::particle_poses() const {
  std::vector<mrpt::poses::CPose2D> out;
  out.reserve(particles_.size());
  for (const auto& p : particles_) out.push_back(p.pose);
  return out;
}

mrpt::poses::CPosePDFParticles RbpfSlam::particles() const {
  mrpt::poses::CPosePDFParticles pdf(std::max<std::size_t>(1, particles_.size()));
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    pdf.m_particles[i].d = particles_[i].pose.asTPose();
    pdf.m_particles[i].log_w = particles_[i].log_weight;
  }
  return pdf;
}

}  // namespace slam::rbpf_slam
