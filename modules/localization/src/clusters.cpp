#include "slam/localization/clusters.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace slam::localization {
namespace {

// A bin with less than this share of the heaviest bin's weight joins no cluster.
constexpr double kLightBin = 1e-3;

struct BinKey {
  std::int64_t x, y, t;
  bool operator==(const BinKey& o) const { return x == o.x && y == o.y && t == o.t; }
};
struct BinHash {
  std::size_t operator()(const BinKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ULL;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4FULL + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.t) * 0x165667B19E3779F9ULL + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

std::size_t find_root(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// The poses on a grid of x, y and heading cells.
struct Bins {
  std::unordered_map<BinKey, std::size_t, BinHash> index;  // key -> bin
  std::vector<BinKey> keys;                                // bin -> key, in order of first use
  std::vector<std::size_t> of;                             // pose -> bin
  std::int64_t nt = 1;                                     // heading bins
};

Bins bin_poses(const std::vector<mrpt::poses::CPose2D>& poses, double bin_xy, double bin_theta) {
  Bins b;
  // Heading bins that tile the circle exactly, so the first and last touch.
  b.nt = static_cast<std::int64_t>(std::max(1.0, std::round(2 * M_PI / bin_theta)));
  const double tbin = 2 * M_PI / static_cast<double>(b.nt);
  b.of.resize(poses.size());
  b.index.reserve(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto& p = poses[i];
    double t = std::fmod(p.phi(), 2 * M_PI);
    if (t < 0) t += 2 * M_PI;
    const BinKey k{static_cast<std::int64_t>(std::floor(p.x() / bin_xy)),
                   static_cast<std::int64_t>(std::floor(p.y() / bin_xy)),
                   std::min(b.nt - 1, static_cast<std::int64_t>(t / tbin))};
    const auto [it, fresh] = b.index.emplace(k, b.keys.size());
    if (fresh) b.keys.push_back(k);
    b.of[i] = it->second;
  }
  return b;
}

// Union-find parents that join each bin to its neighbours in x, y and heading
// (which wraps round); bins lighter than `light` join nothing.
std::vector<std::size_t> link_bins(const Bins& b, const std::vector<double>& bin_weight, double light) {
  std::vector<std::size_t> parent(b.keys.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t i = 0; i < b.keys.size(); ++i) {
    if (bin_weight[i] < light) continue;
    const BinKey& k = b.keys[i];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dt = -1; dt <= 1; ++dt) {
          if (!dx && !dy && !dt) continue;
          const BinKey n{k.x + dx, k.y + dy, ((k.t + dt) % b.nt + b.nt) % b.nt};
          const auto it = b.index.find(n);
          if (it == b.index.end() || bin_weight[it->second] < light) continue;
          const std::size_t ra = find_root(parent, i), rb = find_root(parent, it->second);
          if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        }
  }
  return parent;
}

// A cluster's weighted sums, pose by pose.
struct Sums {
  double w = 0, x = 0, y = 0, xx = 0, yy = 0, c = 0, s = 0, q = 0, best = 0;
  std::size_t n = 0, first = 0;

  void add(const mrpt::poses::CPose2D& p, double weight, const double* quality) {
    w += weight;
    x += weight * p.x();
    y += weight * p.y();
    xx += weight * p.x() * p.x();
    yy += weight * p.y() * p.y();
    c += weight * std::cos(p.phi());
    s += weight * std::sin(p.phi());
    q += weight * (quality ? *quality : 0.0);
    if (quality) best = std::max(best, *quality);
    ++n;
  }
};

Cluster summarise(const Sums& s) {
  Cluster c;
  c.weight = s.w;
  c.particles = s.n;
  if (s.w > 0) {
    const double mx = s.x / s.w, my = s.y / s.w;
    const double var = std::max(0.0, 0.5 * (s.xx / s.w - mx * mx + s.yy / s.w - my * my));
    const double resultant = std::min(1.0, std::hypot(s.c, s.s) / s.w);
    c.mean = mrpt::poses::CPose2D(mx, my, std::atan2(s.s, s.c));
    c.xy_std = std::sqrt(var);
    c.theta_std = resultant > 0 ? std::sqrt(-2 * std::log(resultant)) : M_PI;
    c.quality = s.q / s.w;
    c.best_quality = s.best;
  }
  return c;
}

}  // namespace

std::vector<Cluster> find_clusters(const std::vector<mrpt::poses::CPose2D>& poses, const std::vector<double>& weights,
                                   const std::vector<double>* quality, double bin_xy, double bin_theta,
                                   std::vector<std::size_t>* labels) {
  if (poses.size() != weights.size() || (quality && quality->size() != poses.size()))
    throw std::invalid_argument("find_clusters: one weight (and quality) per pose is needed");
  if (!(bin_xy > 0) || !(bin_theta > 0)) throw std::invalid_argument("find_clusters: bin sizes must be > 0");
  const Bins bins = bin_poses(poses, bin_xy, bin_theta);
  // Bins holding almost no weight link nothing: a dense but spent cloud
  // (tens of thousands of particles early in global localization) would
  // otherwise chain every mode into one.
  std::vector<double> bin_weight(bins.keys.size(), 0.0);
  for (std::size_t i = 0; i < poses.size(); ++i) bin_weight[bins.of[i]] += weights[i];
  const double heaviest = bins.keys.empty() ? 0 : *std::max_element(bin_weight.begin(), bin_weight.end());
  const double light = kLightBin * heaviest;
  std::vector<std::size_t> parent = link_bins(bins, bin_weight, light);
  std::unordered_map<std::size_t, Sums> sums;
  std::vector<std::size_t> order;  // roots in order of first appearance
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (bin_weight[bins.of[i]] < light) continue;  // in no cluster
    const std::size_t r = find_root(parent, bins.of[i]);
    auto [it, fresh] = sums.try_emplace(r);
    if (fresh) {
      it->second.first = order.size();
      order.push_back(r);
    }
    it->second.add(poses[i], weights[i], quality ? &(*quality)[i] : nullptr);
  }
  std::vector<Cluster> out;
  out.reserve(order.size());
  for (const std::size_t r : order) out.push_back(summarise(sums[r]));
  // Heaviest first; `order` still maps each cluster to its root.
  std::vector<std::size_t> rank(out.size());
  std::iota(rank.begin(), rank.end(), 0);
  std::stable_sort(rank.begin(), rank.end(), [&](std::size_t a, std::size_t b) { return out[a].weight > out[b].weight; });
  std::vector<Cluster> sorted;
  sorted.reserve(out.size());
  for (const std::size_t k : rank) sorted.push_back(out[k]);
  if (labels) {
    std::unordered_map<std::size_t, std::size_t> index;  // root -> sorted position
    for (std::size_t k = 0; k < rank.size(); ++k) index[order[rank[k]]] = k;
    labels->resize(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i)
      (*labels)[i] = bin_weight[bins.of[i]] < light ? kNoCluster : index[find_root(parent, bins.of[i])];
  }
  return sorted;
}

}  // namespace slam::localization
