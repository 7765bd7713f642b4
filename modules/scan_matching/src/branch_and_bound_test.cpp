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

TEST(CorrelativeSearch, MinimumScorePrunesWithoutChangingTheOptimum) {
  // A wide window (+-3 m, +-0.5 rad): with the threshold below the optimum
  // the search finds what it finds without one; above it, nothing.
  const test::Room r;
  const LikelihoodGrid fine(r.map, 0.05, 0.05);
  const auto pyramid = build_pyramid(fine, 6);
  SearchWindow o;
  o.linear = 3, o.angular = 0.5, o.angular_step = 0.02;
  const CPose2D guess(1.9, -1.2, 0.3);
  const auto plain = correlative_search(pyramid, r.scan, guess, o);
  o.min_score = 0.5 * plain.score;
  const auto pruned = correlative_search(pyramid, r.scan, guess, o);
  EXPECT_NEAR(plain.pose.x(), 0.0, 0.026);
  EXPECT_NEAR(plain.pose.y(), 0.0, 0.026);
  EXPECT_EQ(pruned.pose.x(), plain.pose.x());
  EXPECT_EQ(pruned.pose.y(), plain.pose.y());
  EXPECT_EQ(pruned.pose.phi(), plain.pose.phi());
  EXPECT_DOUBLE_EQ(pruned.score, plain.score);
  o.min_score = plain.score + 0.01;
  const auto none = correlative_search(pyramid, r.scan, guess, o);
  EXPECT_EQ(none.score, 0.0);
  EXPECT_EQ(none.pose.x(), guess.x());
}

TEST(CorrelativeSearch, ExclusionFindsTheSecondPlace) {
  // Two identical rooms side by side, 5 m apart: the best match is one of
  // them, and with it excluded the search finds the other one as good.
  test::Room r;
  std::vector<Point2> map = r.map;
  for (const auto& p : r.map) map.push_back({p.x + 5.0, p.y});
  const auto pyramid = build_pyramid(LikelihoodGrid(map, 0.05, 0.05), 6);
  SearchWindow o;
  o.linear = 4, o.angular = 0.1, o.angular_step = 0.02, o.min_score = 0.5;
  const CPose2D guess(2.4, 0.1, 0.04);
  const auto first = correlative_search(pyramid, r.scan, guess, o);
  ASSERT_GT(first.score, 0.9);
  o.exclude = first.pose, o.exclude_radius = 1.0, o.exclude_angle = 0.3;
  const auto second = correlative_search(pyramid, r.scan, guess, o);
  EXPECT_NEAR(std::abs(second.pose.x() - first.pose.x()), 5.0, 0.06);
  EXPECT_NEAR(second.pose.y(), first.pose.y(), 0.06);
  EXPECT_NEAR(second.score, first.score, 0.02);
  o.exclude_radius = 6.0;  // both rooms excluded: nothing else fits
  EXPECT_LT(correlative_search(pyramid, r.scan, guess, o).score, 0.5 * first.score);
}

TEST(CorrelativeSearch, NothingToMatchKeepsTheGuess) {
  const CPose2D guess(1, 2, 0.3);
  const auto m = correlative_search({LikelihoodGrid()}, {}, guess, SearchWindow{});
  EXPECT_EQ(m.pose.x(), 1.0);
  EXPECT_EQ(m.score, 0.0);
}

}  // namespace
}  // namespace slam::scan_matching
