#include "slam/rbpf_slam/proposal.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "slam/rbpf_slam/map_update.hpp"
#include "synthetic_world.hpp"

namespace slam::rbpf_slam {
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

TEST(ProposalMatcher, SampledProposalMatchesOnTheScanNotOnTheMotionPrior) {
  MapOptions mo;
  MatchOptions o;
  const CPose2D truth(5.0, 1.6, 0.2);
  const GridMap map = map_from({truth, truth, truth}, mo);
  const auto g = make_scan_geometry(*test::synthetic_scan(test::synthetic_room(), truth), mo, o);
  const ProposalMatcher matcher(o, mo);
  const CPose2D predicted = truth + CPose2D(0.07, -0.04, 0.02);
  // A motion prior of 1 cm / 0.005 rad: the Laplace proposal's match is dragged towards the prediction...
  const Proposal laplace = matcher.match(map, g.match_points, predicted, 0.01, 0.005, 1.0);
  const Proposal sampled = matcher.match_sampled(map, g.match_points, predicted, 0.01, 0.005);
  ASSERT_TRUE(sampled.matched);
  const CPose2D el = laplace.mean - truth, es = sampled.mean - truth;
  EXPECT_GT(std::hypot(el.x(), el.y()), 0.03) << laplace.mean;
  // ...the sampled one stays at the scan's optimum (within half a cell of the truth: the grid knows
  // no finer where a wall lies), tilted by the prior by at most about one sample spacing.
  EXPECT_LT(std::hypot(es.x(), es.y()), 0.5 * mo.resolution + o.sample_xy) << sampled.mean;
  EXPECT_LT(std::hypot(es.x(), es.y()), std::hypot(el.x(), el.y())) << sampled.mean;
  EXPECT_LT(std::abs(es.phi()), 0.005) << sampled.mean;
  // The covariance is a proper one, no wider than the sampled poses' spread.
  const Eigen::Matrix3d C = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(sampled.cov.data());
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix3d>(C).info(), Eigen::Success);
  EXPECT_LT(C(0, 0), o.sample_xy * o.sample_xy);
  EXPECT_LT(C(2, 2), o.sample_theta * o.sample_theta);
}

TEST(ProposalMatcher, SampledProposalWeightIsLikelihoodTimesMotionPrior) {
  MapOptions mo;
  MatchOptions o;
  const CPose2D truth(5.0, 1.6, 0.2);
  const auto g = make_scan_geometry(*test::synthetic_scan(test::synthetic_room(), truth), mo, o);
  const ProposalMatcher matcher(o, mo);
  const GridMap map = map_from({truth, truth}, mo);
  EXPECT_GT(matcher.log_likelihood(map, g.match_points, truth),
            matcher.log_likelihood(map, g.match_points, truth + CPose2D(0.05, 0, 0)) + 5);
  // The same match from a prediction the motion prior finds 6 sigma away weighs less by about 6^2 / 2.
  const Proposal near = matcher.match_sampled(map, g.match_points, truth, 0.01, 0.1);
  const Proposal far = matcher.match_sampled(map, g.match_points, truth + CPose2D(0.06, 0, 0), 0.01, 0.1);
  ASSERT_TRUE(near.matched && far.matched);
  EXPECT_LT(far.mean.distanceTo(truth), 0.5 * mo.resolution + o.sample_xy);
  EXPECT_NEAR(near.log_normalizer - far.log_normalizer, 18, 8);
  // The same scan put into a map 0.5 m / 0.3 rad away (misregistered beyond the search window),
  // or an empty map: the match fails and the caller falls back on the motion model.
  GridMap misregistered(mo.resolution);
  insert_scan(misregistered, g, truth + CPose2D(0.5, 0.3, 0.3), mo);
  EXPECT_FALSE(matcher.match_sampled(misregistered, g.match_points, truth, 0.05, 0.02).matched);
  EXPECT_FALSE(matcher.match_sampled(GridMap(mo.resolution), g.match_points, truth, 0.05, 0.02).matched);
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
}  // namespace slam::rbpf_slam
