#include "slam/rbpf_slam/resampling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>

namespace slam::rbpf_slam {
namespace {

TEST(Resampling, NormalizesLogWeightsWithoutOverflow) {
  const auto w = normalized_weights({1000.0, 1000.0 + std::log(3.0), -std::numeric_limits<double>::infinity()});
  EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-12);
  EXPECT_NEAR(w[0], 0.25, 1e-12);
  EXPECT_NEAR(w[1], 0.75, 1e-12);
  EXPECT_EQ(w[2], 0.0);
  const auto u = normalized_weights({-std::numeric_limits<double>::infinity(), NAN});
  EXPECT_EQ(u[0], 0.5);
}

TEST(Resampling, EffectiveSampleSize) {
  EXPECT_NEAR(effective_sample_size(std::vector<double>(50, 0.02)), 50.0, 1e-9);
  EXPECT_NEAR(effective_sample_size({1.0, 0.0, 0.0}), 1.0, 1e-12);
  EXPECT_NEAR(effective_sample_size({0.5, 0.5, 0.0, 0.0}), 2.0, 1e-12);
}

TEST(Resampling, CopiesParticlesInProportionToWeight) {
  for (auto method : {ResamplingMethod::Systematic, ResamplingMethod::Stratified}) {
    std::mt19937_64 rng(5);
    const std::vector<double> w = {0.5, 0.25, 0.125, 0.125, 0.0};
    const auto parents = resample(w, 800, method, rng);
    ASSERT_EQ(parents.size(), 800u);
    std::vector<int> count(w.size(), 0);
    for (auto p : parents) ++count[p];
    EXPECT_NEAR(count[0], 400, method == ResamplingMethod::Systematic ? 1 : 20);
    EXPECT_NEAR(count[1], 200, method == ResamplingMethod::Systematic ? 1 : 20);
    EXPECT_EQ(count[4], 0);
    EXPECT_TRUE(std::is_sorted(parents.begin(), parents.end()));
    // After resampling, weights are reset to uniform: ESS is the full count.
    EXPECT_NEAR(effective_sample_size(normalized_weights(std::vector<double>(parents.size(), 0.0))), 800.0, 1e-6);
  }
  EXPECT_THROW(resampling_method("multinomial"), std::invalid_argument);
}

TEST(Resampling, SeedStreamsAreDistinctAndStable) {
  EXPECT_EQ(stream_seed(1, 2, 3), stream_seed(1, 2, 3));
  EXPECT_NE(stream_seed(1, 2, 3), stream_seed(1, 3, 2));
  EXPECT_NE(stream_seed(1, 2, 3), stream_seed(2, 2, 3));
}

}  // namespace
}  // namespace slam::rbpf_slam
