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

struct Sums {
  double w = 0, x = 0, y = 0, xx = 0, yy = 0, c = 0, s = 0, q = 0, best = 0;
  std::size_t n = 0, first = 0;
};

}  // namespace

std::vector<Cluster> find_clusters(const std::vector<mrpt::poses::CPose2D>& poses, const std::vector<double>& weights,
                                   const std::vector<double>* quality, double bin_xy, double bin_theta,
                                   std::vector<std::size_t>* labels) {
  if (poses.size() != weights.size() || (quality && quality->size() != poses.size()))
    throw std::invalid_argument("find_clusters: one weight (and quality) per pose is needed");
  if (!(bin_xy > 0) || !(bin_theta > 0)) throw std::invalid_argument("find_clusters: bin sizes must be > 0");
  // Heading bins that tile the circle exactly, so the first and last touch.
  const auto nt = static_cast<std::int64_t>(std::max(1.0, std::round(2 * M_PI / bin_theta)));
  const double tbin = 2 * M_PI / static_cast<double>(nt);
  std::unordered_map<BinKey, std::size_t, BinHash> bins;
  std::vector<std::size_t> bin_of(poses.size());
  std::vector<BinKey> keys;
  bins.reserve(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto& p = poses[i];
    double t = std::fmod(p.phi(), 2 * M_PI);
    if (t < 0) t += 2 * M_PI;
    const BinKey k{static_cast<std::int64_t>(std::floor(p.x() / bin_xy)),
                   static_cast<std::int64_t>(std::floor(p.y() / bin_xy)),
                   std::min(nt - 1, static_cast<std::int64_t>(t / tbin))};
    const auto [it, fresh] = bins.emplace(k, keys.size());
    if (fresh) keys.push_back(k);
    bin_of[i] = it->second;
  }
  // Bins holding almost no weight link nothing: a dense but spent cloud
  // (tens of thousands of particles early in global localization) would
  // otherwise chain every mode into one.
  std::vector<double> bin_weight(keys.size(), 0.0);
  for (std::size_t i = 0; i < poses.size(); ++i) bin_weight[bin_of[i]] += weights[i];
  const double heaviest = keys.empty() ? 0 : *std::max_element(bin_weight.begin(), bin_weight.end());
  const double light = kLightBin * heaviest;
  std::vector<std::size_t> parent(keys.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t b = 0; b < keys.size(); ++b) {
    if (bin_weight[b] < light) continue;
    const BinKey& k = keys[b];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dt = -1; dt <= 1; ++dt) {
          if (!dx && !dy && !dt) continue;
          const BinKey n{k.x + dx, k.y + dy, ((k.t + dt) % nt + nt) % nt};
          const auto it = bins.find(n);
          if (it == bins.end() || bin_weight[it->second] < light) continue;
          const std::size_t ra = find_root(parent, b), rb = find_root(parent, it->second);
          if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
        }
  }
  std::unordered_map<std::size_t, Sums> sums;
  std::vector<std::size_t> order;  // roots in order of first appearance
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (bin_weight[bin_of[i]] < light) continue;  // in no cluster
    const std::size_t r = find_root(parent, bin_of[i]);
    auto [it, fresh] = sums.try_emplace(r);
    Sums& s = it->second;
    if (fresh) {
      s.first = order.size();
      order.push_back(r);
    }
    const double w = weights[i];
    const auto& p = poses[i];
    s.w += w;
    s.x += w * p.x();
    s.y += w * p.y();
    s.xx += w * p.x() * p.x();
    s.yy += w * p.y() * p.y();
    s.c += w * std::cos(p.phi());
    s.s += w * std::sin(p.phi());
    s.q += w * (quality ? (*quality)[i] : 0.0);
    if (quality) s.best = std::max(s.best, (*quality)[i]);
    ++s.n;
  }
  std::vector<Cluster> out;
  std::vector<std::size_t> root_of_cluster;
  out.reserve(order.size());
  for (const std::size_t r : order) {
    root_of_cluster.push_back(r);
    const Sums& s = sums[r];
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
    out.push_back(c);
  }
  std::vector<std::size_t> rank(out.size());
  std::iota(rank.begin(), rank.end(), 0);
  std::stable_sort(rank.begin(), rank.end(), [&](std::size_t a, std::size_t b) { return out[a].weight > out[b].weight; });
  std::vector<Cluster> sorted;
  sorted.reserve(out.size());
  for (const std::size_t k : rank) sorted.push_back(out[k]);
  if (labels) {
    std::unordered_map<std::size_t, std::size_t> index;  // root -> sorted position
    for (std::size_t k = 0; k < rank.size(); ++k) index[root_of_cluster[rank[k]]] = k;
    labels->resize(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i)
      (*labels)[i] = bin_weight[bin_of[i]] < light ? kNoCluster : index[find_root(parent, bin_of[i])];
  }
  return sorted;
}

}  // namespace slam::localization
