#include "slam/localization/clusters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace slam::localization {
namespace {

using mrpt::poses::CPose2D;

TEST(Clusters, SeparatesTwoModesAndWeighsThem) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.05);
  std::vector<CPose2D> poses;
  std::vector<double> w;
  for (int i = 0; i < 300; ++i) {
    poses.emplace_back(1 + n(rng), 2 + n(rng), 0.3 + n(rng) * 0.2);
    w.push_back(0.7 / 300);
  }
  for (int i = 0; i < 100; ++i) {
    poses.emplace_back(6 + n(rng), 2 + n(rng), 0.3 + M_PI + n(rng) * 0.2);
    w.push_back(0.3 / 100);
  }
  std::vector<double> q(poses.size(), 0.5);
  for (int i = 0; i < 300; ++i) q[static_cast<std::size_t>(i)] = 0.9;
  const auto c = find_clusters(poses, w, &q, 0.5, 0.35);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0].weight, 0.7, 1e-9);
  EXPECT_EQ(c[0].particles, 300u);
  EXPECT_NEAR(c[0].mean.x(), 1, 0.02);
  EXPECT_NEAR(c[0].mean.y(), 2, 0.02);
  EXPECT_NEAR(c[0].mean.phi(), 0.3, 0.01);
  EXPECT_NEAR(c[0].xy_std, 0.05, 0.01);
  EXPECT_NEAR(c[0].theta_std, 0.01, 0.003);
  EXPECT_NEAR(c[0].quality, 0.9, 1e-9);
  EXPECT_NEAR(c[1].weight, 0.3, 1e-9);
  EXPECT_NEAR(c[1].mean.x(), 6, 0.02);
  EXPECT_NEAR(c[1].quality, 0.5, 1e-9);
}

TEST(Clusters, HeadingsAcrossPlusMinusPiAreOneCluster) {
  std::vector<CPose2D> poses = {{0, 0, M_PI - 0.01}, {0, 0, -M_PI + 0.01}, {0.1, 0, M_PI - 0.02}};
  std::vector<double> w(3, 1.0 / 3);
  const auto c = find_clusters(poses, w, nullptr, 0.5, 0.35);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(std::abs(c[0].mean.phi()), M_PI, 0.02);
  EXPECT_LT(c[0].theta_std, 0.02);
}

TEST(Clusters, TouchingBinsChainIntoOneCluster) {
  std::vector<CPose2D> poses;
  for (int i = 0; i < 20; ++i) poses.emplace_back(0.3 * i, 0, 0);
  std::vector<double> w(poses.size(), 1.0 / 20);
  EXPECT_EQ(find_clusters(poses, w, nullptr, 0.5, 0.35).size(), 1u);
  poses.emplace_back(20, 0, 0);
  w.assign(poses.size(), 1.0 / 21);
  EXPECT_EQ(find_clusters(poses, w, nullptr, 0.5, 0.35).size(), 2u);
  EXPECT_THROW(find_clusters(poses, {0.5}, nullptr, 0.5, 0.35), std::invalid_argument);
}

}  // namespace
}  // namespace slam::localization
