#include "slam/scan_matching/likelihood_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_scenes.hpp"

namespace slam::scan_matching {
namespace {

TEST(LikelihoodGrid, GaussianAroundThePoints) {
  const LikelihoodGrid g({{1.0, 2.0}}, 0.05, 0.05);
  EXPECT_NEAR(g.at(20, 40), 1.0, 1e-6);
  EXPECT_NEAR(g.at(21, 40), std::exp(-0.5), 1e-6);
  EXPECT_EQ(g.at(30, 40), 0.f) << "cut off at 3 sigma";
  EXPECT_EQ(g.at(-100, 40), 0.f) << "outside the grid";
}

TEST(LikelihoodGrid, EvidenceIsBilinearWithItsGradient) {
  const test::Room r;
  const LikelihoodGrid g(r.map, 0.05, 0.05);
  const Point2 p{1.963, 0.417};
  double v, dx, dy;
  g.evidence(&p, 1, &v, &dx, &dy);
  const double h = 1e-6;
  const Point2 px{p.x + h, p.y}, py{p.x, p.y + h};
  double vx, vy, unused;
  g.evidence(&px, 1, &vx, &unused, &unused);
  g.evidence(&py, 1, &vy, &unused, &unused);
  EXPECT_NEAR(dx, (vx - v) / h, 1e-3);
  EXPECT_NEAR(dy, (vy - v) / h, 1e-3);
  // At a cell centre the value is the cell's.
  const Point2 centre{0.5, 0.5};
  g.evidence(&centre, 1, &v, &dx, &dy);
  EXPECT_NEAR(v, g.at(10, 10), 1e-7);
}

TEST(LikelihoodGrid, PyramidLevelsBoundEveryBlock) {
  const test::Room r;
  const LikelihoodGrid fine(r.map, 0.05, 0.05);
  const auto levels = build_pyramid(fine, 3);
  ASSERT_EQ(levels.size(), 4u);
  for (int h = 1; h <= 3; ++h)
    for (int j = -35; j < 35; j += 7)
      for (int i = -45; i < 45; i += 5) {
        float m = 0;
        for (int dj = 0; dj < (1 << h); ++dj)
          for (int di = 0; di < (1 << h); ++di) m = std::max(m, fine.at(i + di, j + dj));
        ASSERT_EQ(levels[h].at(i, j), m) << "level " << h << " cell " << i << ", " << j;
      }
}

TEST(LikelihoodGrid, ClipDropsPointsOutsideTheBox) {
  const std::array<double, 4> box{0, 0, 1, 1};
  const LikelihoodGrid g({{0.5, 0.5}, {3.0, 3.0}}, 0.05, 0.05, &box);
  EXPECT_NEAR(g.at(10, 10), 1.0, 1e-6);
  EXPECT_EQ(g.at(60, 60), 0.f);
}

}  // namespace
}  // namespace slam::scan_matching
