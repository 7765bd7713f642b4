#include "slam/scan_matching/branch_and_bound.hpp"

#include <gtest/gtest.h>

#include "test_scenes.hpp"

namespace slam::scan_matching {
namespace {

using mrpt::poses::CPose2D;

TEST(CorrelativeSearch, BranchAndBoundFindsTheExhaustiveOptimum) {
  const test::Room r;
  const LikelihoodGrid fine(r.map, 0.05, 0.05);
  SearchWindow o;
  o.linear = 0.4, o.angular = 0.2, o.angular_step = 0.01;
  const CPose2D guess(0.23, -0.17, 0.08);
  const auto exhaustive = correlative_search({fine}, r.scan, guess, o);
  const auto bnb = correlative_search(build_pyramid(fine, 4), r.scan, guess, o);
  EXPECT_NEAR(exhaustive.pose.x(), 0.0, 0.026);
  EXPECT_NEAR(exhaustive.pose.y(), 0.0, 0.026);
  EXPECT_NEAR(exhaustive.pose.phi(), 0.0, 0.006);
  EXPECT_EQ(bnb.pose.x(), exhaustive.pose.x());
  EXPECT_EQ(bnb.pose.y(), exhaustive.pose.y());
  EXPECT_EQ(bnb.pose.phi(), exhaustive.pose.phi());
  EXPECT_DOUBLE_EQ(bnb.score, exhaustive.score);
}

TEST(CorrelativeSearch, WeightFavoursTheGuessAmongLookAlikes) {
  // Along a corridor every shift fits equally; the Gaussian weight keeps the guess.
  const test::Corridor c;
  const LikelihoodGrid grid(c.map, 0.05, 0.05);
  SearchWindow o;
  o.linear = 0.3, o.angular = 0.05, o.angular_step = 0.01, o.prior_linear_sigma = 0.2;
  const auto m = correlative_search(build_pyramid(grid, 3), c.scan, CPose2D(0.1, 0.05, 0), o);
  EXPECT_NEAR(m.pose.x(), 0.1, 1e-9);
  EXPECT_NEAR(m.pose.y(), 0.0, 0.026);
}

TEST(CorrelativeSearch, NothingToMatchKeepsTheGuess) {
  const CPose2D guess(1, 2, 0.3);
  const auto m = correlative_search({LikelihoodGrid()}, {}, guess, SearchWindow{});
  EXPECT_EQ(m.pose.x(), 1.0);
  EXPECT_EQ(m.score, 0.0);
}

}  // namespace
}  // namespace slam::scan_matching
