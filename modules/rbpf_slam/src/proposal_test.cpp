#include "slam/rbpf/proposal.hpp"

#include <gtest/gtest.h>

#include "slam/rbpf/map_update.hpp"
#include "synthetic_world.hpp"

namespace slam::rbpf {
namespace {

using mrpt::poses::CPose2D;

GridMap map_from(const std::vector<CPose2D>& poses, const MapOptions& o) {
  const auto world = test::synthetic_room();
  GridMap m(o.resolution);
  for (const auto& p : poses) insert_scan(m, make_scan_geometry(*test::synthetic_scan(world, p), o, MatchOptions{}), p, o);
  return m;
}

TEST(ProposalMatcher, FindsTheTruePoseFromAnOffsetPrediction) {
  MapOptions mo;
  MatchOptions o;
  const CPose2D truth(5.0, 1.6, 0.2);
  const GridMap map = map_from({truth, truth, truth}, mo);
  const auto scan = test::synthetic_scan(test::synthetic_room(), truth);
  const auto g = make_scan_geometry(*scan, mo, o);
  ASSERT_GT(g.match_points.size(), 50u);
  const ProposalMatcher matcher(o, mo);
  for (const CPose2D& offset : {CPose2D(0.06, -0.04, 0.02), CPose2D(-0.08, 0.03, -0.025), CPose2D(0.02, 0.0, 0.0)}) {
    const CPose2D predicted = truth + offset;
    const Proposal m = matcher.match(map, g.match_points, predicted, 1.0, 1.0, 1.0);
    const CPose2D e = m.mean - truth;
    EXPECT_LT(std::hypot(e.x(), e.y()), 0.03) << "offset " << offset << " mean " << m.mean << " best " << m.best;
    EXPECT_LT(std::abs(e.phi()), 0.008) << "offset " << offset << " mean " << m.mean;
    EXPECT_GT(m.cov[0], 0);
    EXPECT_GT(m.cov[8], 0);
  }
}

TEST(ProposalMatcher, TightPriorKeepsThePrediction) {
  MapOptions mo;
  MatchOptions o;
  const CPose2D truth(5.0, 1.6, 0.2);
  const GridMap map = map_from({truth}, mo);
  const auto g = make_scan_geometry(*test::synthetic_scan(test::synthetic_room(), truth), mo, o);
  const CPose2D predicted = truth + CPose2D(0.05, 0, 0);
  const Proposal m = ProposalMatcher(o, mo).match(map, g.match_points, predicted, 1e-4, 1e-4, 1.0);
  EXPECT_NEAR(m.mean.x(), predicted.x(), 1e-3);
  EXPECT_NEAR(m.mean.phi(), predicted.phi(), 1e-3);
}

TEST(ProposalMatcher, SamplesFollowTheFittedGaussian) {
  Proposal m;
  m.mean = CPose2D(1, 2, 0.5);
  m.cov = {0.01, 0, 0, 0, 0.04, 0, 0, 0, 0.0001};
  std::mt19937_64 rng(1);
  double sx = 0, sy2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const CPose2D p = ProposalMatcher::sample(m, rng);
    sx += p.x();
    sy2 += (p.y() - 2) * (p.y() - 2);
  }
  EXPECT_NEAR(sx / n, 1.0, 0.01);
  EXPECT_NEAR(sy2 / n, 0.04, 0.004);
}

}  // namespace
}  // namespace slam::rbpf
