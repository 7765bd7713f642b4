#include "slam/rbpf_slam/resampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace slam::rbpf_slam {

std::vector<double> normalized_weights(const std::vector<double>& log_weights) {
  std::vector<double> w(log_weights.size());
  if (w.empty()) return w;
  double top = -std::numeric_limits<double>::infinity();
  for (double l : log_weights)
    if (std::isfinite(l)) top = std::max(top, l);
  if (!std::isfinite(top)) {
    std::fill(w.begin(), w.end(), 1.0 / static_cast<double>(w.size()));
    return w;
  }
  double sum = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    w[i] = std::isfinite(log_weights[i]) ? std::exp(log_weights[i] - top) : 0.0;
    sum += w[i];
  }
  for (double& x : w) x /= sum;
  return w;
}

double effective_sample_size(const std::vector<double>& weights) {
  double s2 = 0;
  for (double x : weights) s2 += x * x;
  return s2 > 0 ? 1.0 / s2 : 0.0;
}

ResamplingMethod resampling_method(const std::string& name) {
  if (name == "systematic") return ResamplingMethod::Systematic;
  if (name == "stratified") return ResamplingMethod::Stratified;
  throw std::invalid_argument("resampling method '" + name + "' is not one of systematic, stratified");
}

std::vector<std::size_t> resample(const std::vector<double>& weights, std::size_t count, ResamplingMethod method,
                                  std::mt19937_64& rng) {
  std::vector<std::size_t> parents;
  if (weights.empty() || count == 0) return parents;
  parents.reserve(count);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double step = 1.0 / static_cast<double>(count);
  const double u0 = u01(rng) * step;  // systematic: one draw for all strata
  double cumulative = weights[0];
  std::size_t i = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double u = static_cast<double>(k) * step + (method == ResamplingMethod::Systematic ? u0 : u01(rng) * step);
    while (u > cumulative && i + 1 < weights.size()) cumulative += weights[++i];
    parents.push_back(i);
  }
  return parents;
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return splitmix64(splitmix64(splitmix64(seed) ^ a) ^ b);
}

}  // namespace slam::rbpf_slam
