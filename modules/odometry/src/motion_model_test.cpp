#include "slam/odometry/motion_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

using mrpt::poses::CPose2D;
using slam::odometry::integrate;

TEST(MotionModel, StraightLineAndPureRotation) {
  const CPose2D p = integrate(CPose2D(1, 2, M_PI / 2), 0.5, 0.0, 2.0);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
  const CPose2D r = integrate(CPose2D(0, 0, 0), 0.0, 1.0, 0.5);
  EXPECT_NEAR(r.phi(), 0.5, 1e-12);
  EXPECT_NEAR(r.x(), 0.0, 1e-12);
}

TEST(MotionModel, ArcIsExactForConstantTurn) {
  // Constant v and w: the model is exact, so a quarter circle of radius R ends at (R, R).
  const double R = 2.0, w = 0.3, v = R * w, tau = (M_PI / 2) / w;
  const CPose2D p = integrate(CPose2D(0, 0, 0), v, w, tau);
  EXPECT_NEAR(p.x(), R, 1e-9);
  EXPECT_NEAR(p.y(), R, 1e-9);
  EXPECT_NEAR(p.phi(), M_PI / 2, 1e-12);
}

TEST(MotionModel, NoiseGrowsWithMotionAndIsSeeded) {
  slam::odometry::MotionNoise noise;
  std::mt19937_64 a(7), b(7);
  const CPose2D step(0.1, 0, 0.05);
  const CPose2D s1 = noise.sample(step, a), s2 = noise.sample(step, b);
  EXPECT_EQ(s1.x(), s2.x());
  EXPECT_EQ(s1.phi(), s2.phi());
  std::mt19937_64 rng(1);
  double var_small = 0, var_big = 0;
  for (int i = 0; i < 2000; ++i) {
    var_small += std::pow(noise.sample(CPose2D(0.01, 0, 0), rng).x() - 0.01, 2);
    var_big += std::pow(noise.sample(CPose2D(1.0, 0, 0), rng).x() - 1.0, 2);
  }
  EXPECT_NEAR(std::sqrt(var_big / 2000), noise.xy_per_m * 1.0, 0.1 * noise.xy_per_m);
  EXPECT_LT(var_small, var_big / 100);
  // No motion, no noise (floors are zero by default).
  const CPose2D still = noise.sample(CPose2D(0, 0, 0), rng);
  EXPECT_EQ(still.x(), 0.0);
}
