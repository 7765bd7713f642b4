#include "slam/localization/kld.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace slam::localization {
namespace {

TEST(Kld, NormalQuantileMatchesTables) {
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(normal_quantile(0.99), 2.326347874, 1e-8);
  EXPECT_NEAR(normal_quantile(0.975), 1.959963985, 1e-8);
  EXPECT_NEAR(normal_quantile(0.001), -3.090232306, 1e-8);
  EXPECT_THROW(normal_quantile(0.0), std::invalid_argument);
}

TEST(Kld, BoundGrowsWithTheBinsAsFoxDerives) {
  // Fox 2003, eq. 11, by hand for k = 2: (1 / 0.1) (1 - 2/9 + sqrt(2/9) 2.3263)^3.
  const double a = 2.0 / 9.0, t = 1 - a + std::sqrt(a) * 2.326347874;
  EXPECT_NEAR(kld_bound(2, 0.05, 0.01), 10 * t * t * t, 1e-6);
  EXPECT_EQ(kld_bound(1, 0.05, 0.01), 1.0);
  EXPECT_LT(kld_bound(10, 0.05, 0.01), kld_bound(100, 0.05, 0.01));
  // Roughly linear in k for many bins: (k - 1) / (2 epsilon).
  EXPECT_NEAR(kld_bound(10001, 0.05, 0.01) / 100000.0, 1.0, 0.1);
}

TEST(Kld, BinsCountDistinctCellsAndWrapTheHeading) {
  KldOptions o;
  o.bin_xy = 0.5;
  o.bin_theta = 0.5;
  KldBins bins(o);
  EXPECT_TRUE(bins.add(0.1, 0.1, 0.1));
  EXPECT_FALSE(bins.add(0.2, 0.4, 0.2));
  EXPECT_TRUE(bins.add(0.6, 0.1, 0.1));
  EXPECT_TRUE(bins.add(-0.1, 0.1, 0.1));
  EXPECT_FALSE(bins.add(0.1, 0.1, 0.1 + 2 * M_PI));  // the same heading
  EXPECT_EQ(bins.count(), 3u);
}

}  // namespace
}  // namespace slam::localization
