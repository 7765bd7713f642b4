#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace slam::rbpf_slam {

/// Linear weights summing to one from log-weights (max subtracted first, so
/// no overflow). All -inf / NaN inputs give uniform weights.
std::vector<double> normalized_weights(const std::vector<double>& log_weights);

/// Effective sample size 1 / sum(w^2) of normalised weights.
double effective_sample_size(const std::vector<double>& weights);

enum class ResamplingMethod { Systematic, Stratified };
/// "systematic" | "stratified"; throws std::invalid_argument otherwise.
ResamplingMethod resampling_method(const std::string& name);

/// Indices of the parents of `count` new particles. Our own (small) versions
/// of MRPT's prSystematic / prStratified: MRPT's draw from its global random
/// generator, which would break "same seed => same result".
std::vector<std::size_t> resample(const std::vector<double>& weights, std::size_t count, ResamplingMethod method,
                                  std::mt19937_64& rng);

/// splitmix64: decorrelated per-(update, particle) seeds from one run seed.
std::uint64_t splitmix64(std::uint64_t x);
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b);

}  // namespace slam::rbpf_slam
