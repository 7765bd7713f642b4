#include "scan_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using mrpt::poses::CPose2D;
using slam::pose_graph::correlative_search;
using slam::pose_graph::LikelihoodGrid;
using slam::pose_graph::MatchPrior;
using slam::pose_graph::Point2;
using slam::pose_graph::refine_match;

/// Points every `step` along the segment (x0, y0) - (x1, y1).
void add_wall(std::vector<Point2>& pts, double x0, double y0, double x1, double y1, double step) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int n = static_cast<int>(len / step);
  for (int i = 0; i <= n; ++i) pts.push_back({x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n});
}

/// A featureless corridor along x, 2 m wide: the scan fixes y and the heading, not x.
struct Corridor {
  std::vector<Point2> map, scan;  // scan points in the frame of a robot at the origin
  Corridor() {
    add_wall(map, -10, -1, 10, -1, 0.01), add_wall(map, -10, 1, 10, 1, 0.01);
    add_wall(scan, -3, -1, 3, -1, 0.05), add_wall(scan, -3, 1, 3, 1, 0.05);
  }
};

/// A 4 x 3 m room with a pillar: every direction is constrained.
struct Room {
  std::vector<Point2> map, scan;
  Room() {
    for (auto* v : {&map, &scan}) {
      const double s = v == &map ? 0.01 : 0.05;
      add_wall(*v, -2, -1.5, 2, -1.5, s), add_wall(*v, 2, -1.5, 2, 1.5, s);
      add_wall(*v, 2, 1.5, -2, 1.5, s), add_wall(*v, -2, 1.5, -2, -1.5, s);
      add_wall(*v, 0.5, 0.5, 0.8, 0.5, s), add_wall(*v, 0.8, 0.5, 0.8, 0.8, s);
    }
  }
};

TEST(RefineMatch, CorridorAxisFollowsThePriorAndOnlyIt) {
  const Corridor c;
  const LikelihoodGrid grid(c.map, 0.05, 0.05);
  const CPose2D start(0.06, 0.03, 0.02);
  // Without a prior the scan cannot say where along the corridor it is.
  const auto free = refine_match(grid, c.scan, start);
  EXPECT_NEAR(free.pose.y(), 0.0, 0.005);
  EXPECT_NEAR(free.pose.phi(), 0.0, 0.002);
  EXPECT_NEAR(free.pose.x(), 0.06, 0.01) << "x moved without information";
  EXPECT_LT(free.eigen_ratio, 0.05) << "a corridor is degenerate";
  // With one, x goes to the prediction while the walls still decide y.
  MatchPrior prior;
  prior.pose = CPose2D(0.0, 0.04, 0.0);
  prior.translation_weight = 3, prior.rotation_weight = 3;
  const auto pulled = refine_match(grid, c.scan, start, &prior);
  EXPECT_NEAR(pulled.pose.x(), 0.0, 0.005);
  EXPECT_NEAR(pulled.pose.y(), 0.0, 0.01) << "the walls outweigh a 4 cm prior offset across the corridor";
  EXPECT_GT(std::abs(pulled.pose.y()), 1e-4) << "but the prior still counts";
}

TEST(RefineMatch, WeakPriorDoesNotOverrideAWellPosedMatch) {
  const Room r;
  const LikelihoodGrid grid(r.map, 0.05, 0.05);
  MatchPrior prior;
  prior.pose = CPose2D(0.06, -0.05, 0.03);
  prior.translation_weight = 1, prior.rotation_weight = 1;
  const auto m = refine_match(grid, r.scan, CPose2D(0.03, 0.02, 0.01), &prior);
  EXPECT_NEAR(m.pose.x(), 0.0, 0.01);
  EXPECT_NEAR(m.pose.y(), 0.0, 0.01);
  EXPECT_NEAR(m.pose.phi(), 0.0, 0.005);
  EXPECT_GT(m.score, 0.9);
  EXPECT_GT(m.eigen_ratio, 0.2);
}

TEST(CorrelativeSearch, BranchAndBoundFindsTheExhaustiveOptimum) {
  const Room r;
  const LikelihoodGrid fine(r.map, 0.05, 0.05);
  slam::pose_graph::SearchOptions o;
  o.linear_window = 0.4, o.angular_window = 0.2, o.angular_step = 0.01;
  const CPose2D guess(0.23, -0.17, 0.08);
  const auto exhaustive = correlative_search({fine}, r.scan, guess, o);
  const auto bnb = correlative_search(slam::pose_graph::build_pyramid(fine, 4), r.scan, guess, o);
  EXPECT_NEAR(exhaustive.pose.x(), 0.0, 0.026);
  EXPECT_NEAR(exhaustive.pose.y(), 0.0, 0.026);
  EXPECT_NEAR(exhaustive.pose.phi(), 0.0, 0.006);
  EXPECT_EQ(bnb.pose.x(), exhaustive.pose.x());
  EXPECT_EQ(bnb.pose.y(), exhaustive.pose.y());
  EXPECT_EQ(bnb.pose.phi(), exhaustive.pose.phi());
  EXPECT_DOUBLE_EQ(bnb.score, exhaustive.score);
}

}  // namespace
