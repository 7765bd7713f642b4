#include "slam/scan_matching/refiner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "slam/scan_matching/likelihood_grid.hpp"
#include "test_scenes.hpp"

namespace slam::scan_matching {
namespace {

using mrpt::poses::CPose2D;

// A pull of `weight` per m (per rad) against the mean squared residual of n points.
PosePrior pull(const CPose2D& pose, double weight, std::size_t n) {
  return {pose, static_cast<double>(n) * weight * weight, static_cast<double>(n) * weight * weight};
}

TEST(RefinePose, CorridorAxisFollowsThePriorAndOnlyIt) {
  const test::Corridor c;
  const LikelihoodGrid grid(c.map, 0.05, 0.05);
  const CPose2D start(0.06, 0.03, 0.02);
  // Without a prior the scan cannot say where along the corridor it is.
  const auto free = refine_pose(grid, c.scan, start, {}, {});
  EXPECT_NEAR(free.pose.y(), 0.0, 0.005);
  EXPECT_NEAR(free.pose.phi(), 0.0, 0.002);
  EXPECT_NEAR(free.pose.x(), 0.06, 0.01) << "x moved without information";
  EXPECT_LT(free.eigen_ratio, 0.05) << "a corridor is degenerate";
  // With one, x goes to the prediction while the walls still decide y.
  const auto pulled = refine_pose(grid, c.scan, start, pull(CPose2D(0.0, 0.04, 0.0), 3, c.scan.size()), {});
  EXPECT_NEAR(pulled.pose.x(), 0.0, 0.005);
  EXPECT_NEAR(pulled.pose.y(), 0.0, 0.01) << "the walls outweigh a 4 cm prior offset across the corridor";
  EXPECT_GT(std::abs(pulled.pose.y()), 1e-4) << "but the prior still counts";
}

TEST(RefinePose, WeakPriorDoesNotOverrideAWellPosedMatch) {
  const test::Room r;
  const LikelihoodGrid grid(r.map, 0.05, 0.05);
  const auto m = refine_pose(grid, r.scan, CPose2D(0.03, 0.02, 0.01), pull(CPose2D(0.06, -0.05, 0.03), 1, r.scan.size()), {});
  EXPECT_NEAR(m.pose.x(), 0.0, 0.01);
  EXPECT_NEAR(m.pose.y(), 0.0, 0.01);
  EXPECT_NEAR(m.pose.phi(), 0.0, 0.005);
  EXPECT_GT(m.score, 0.9);
  EXPECT_GT(m.eigen_ratio, 0.2);
  EXPECT_GT(m.evaluations, 1);
}

TEST(RefinePose, InformationIsTheGaussNewtonHessianPlusThePrior) {
  const test::Room r;
  const LikelihoodGrid grid(r.map, 0.05, 0.05);
  const PosePrior prior{CPose2D(0.01, 0, 0), 400, 900};
  RefineSettings s;
  s.iterations = 0;  // evaluate at the start only
  const auto none = refine_pose(grid, r.scan, CPose2D(0.01, 0, 0), {}, s);
  const auto with = refine_pose(grid, r.scan, CPose2D(0.01, 0, 0), prior, s);
  EXPECT_EQ(none.evaluations, 1);
  EXPECT_DOUBLE_EQ(with.information[0], none.information[0] + 400);
  EXPECT_DOUBLE_EQ(with.information[8], none.information[8] + 900);
  EXPECT_DOUBLE_EQ(with.information[1], none.information[1]);
  EXPECT_DOUBLE_EQ(with.information[1], with.information[3]);
  EXPECT_DOUBLE_EQ(with.cost, none.cost) << "the start is the prior's pose";
  EXPECT_NEAR(with.cost, 0.5 * with.sum_squared_residual, 1e-12);
}

TEST(RefinePose, StaysInsideTheBox) {
  const test::Room r;
  const LikelihoodGrid grid(r.map, 0.05, 0.05);
  RefineSettings s;
  s.lower = {0.02, -1, -1}, s.upper = {1, 1, 1};  // the optimum (x = 0) lies outside
  const auto m = refine_pose(grid, r.scan, CPose2D(0.04, 0.01, 0.0), {}, s);
  EXPECT_GE(m.pose.x(), 0.02);
  EXPECT_NEAR(m.pose.x(), 0.02, 0.005);
}

}  // namespace
}  // namespace slam::scan_matching
