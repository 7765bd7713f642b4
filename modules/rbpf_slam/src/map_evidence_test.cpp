#include "map_evidence.hpp"

#include <gtest/gtest.h>

#include "slam/rbpf_slam/map_update.hpp"
#include "slam/scan_matching/refiner.hpp"

namespace slam::rbpf_slam {
namespace {

using scan_matching::Point2;

// A 0.05 m map with a block of cells at the 3.5 log-odds clamp and a softer neighbour.
GridMap block() {
  GridMap m(0.05);
  for (int y = 10; y < 14; ++y) m.add_span(y, 20, 24, 350, -200, 350);
  m.add(24, 11, 150, -200, 350);
  return m;
}

double value_at(const scan_matching::Grid2D& e, Point2 p, double* dx = nullptr, double* dy = nullptr) {
  double v, gx, gy;
  e.evidence(&p, 1, &v, &gx, &gy);
  if (dx) *dx = gx, *dy = gy;
  return v;
}

TEST(MapEvidence, CellCentresReadTheirNormalisedLogOdds) {
  const GridMap m = block();
  const MapEvidence plain(m, false, 3.5);
  EXPECT_DOUBLE_EQ(value_at(plain, {21.5 * 0.05, 11.5 * 0.05}), 1.0);
  EXPECT_NEAR(value_at(plain, {24.5 * 0.05, 11.5 * 0.05}), 150.0 / 350.0, 1e-12);
  EXPECT_DOUBLE_EQ(value_at(plain, {5.0, 5.0}), 0.0) << "unknown cells hold no evidence";
  // The blur spreads a cell over its neighbours: inside the block it stays 1, at its edge it drops.
  const MapEvidence blurred(m, true, 3.5);
  EXPECT_NEAR(value_at(blurred, {21.5 * 0.05, 11.5 * 0.05}), 1.0, 1e-12);
  EXPECT_LT(value_at(blurred, {20.5 * 0.05, 10.5 * 0.05}), 0.6);
  EXPECT_GT(value_at(blurred, {19.5 * 0.05, 11.5 * 0.05}), 0.1);
}

TEST(HitMeans, PackingKeepsTheOffsetToAFewThousandthsOfACell) {
  for (double fx : {-0.5, -0.23, 0.0, 0.31, 0.5})
    for (double fy : {-0.49, 0.0, 0.17}) {
      double gx, gy;
      unpack_hit_offset(pack_hit_offset(fx, fy), gx, gy);
      EXPECT_NEAR(gx, fx, 0.003);
      EXPECT_NEAR(gy, fy, 0.003);
    }
  double gx, gy;
  unpack_hit_offset(0, gx, gy);
  EXPECT_EQ(gx, 0.0) << "an unwritten cell means its centre";
  EXPECT_EQ(gy, 0.0);
}

// A straight wall at x = 1.012 m, 1.2 cm inside cell 20 (centre 1.025), seen four times from the origin.
void wall_maps(GridMap& map, GridMap& means) {
  ScanGeometry g;
  for (double y = -0.5; y <= 0.5; y += 0.02) g.hits.push_back({1.012, y}), g.free_ends.push_back({0.96, y});
  for (int k = 0; k < 4; ++k) insert_scan(map, &means, g, mrpt::poses::CPose2D(), MapOptions{});
}

TEST(HitMeanEvidence, PeaksWhereTheEndPointsFellNotAtTheCellCentres) {
  GridMap map(0.05), means(0.05);
  wall_maps(map, means);
  const HitMeanEvidence sharp(map, means, MapOptions{}.max_logodds, 0.05);
  double dx = 0, dy = 0;
  const double at_wall = value_at(sharp, {1.012, 0.1}, &dx, &dy);
  EXPECT_GT(at_wall, 0.85) << "along the wall within half a cell of a mean";

  EXPECT_NEAR(dx, 0.0, 1.0);
  EXPECT_LT(value_at(sharp, {1.025, 0.1}), at_wall - 0.02) << "the cell centre is 1.3 cm off the wall";
  EXPECT_LT(value_at(sharp, {1.025, 0.1}, &dx, &dy), 1.0);
  EXPECT_LT(dx, 0) << "the gradient points back towards the wall";
  // Finite differences.
  const Point2 p{1.03, 0.11};
  const double v = value_at(sharp, p, &dx, &dy), h = 1e-7;
  EXPECT_NEAR(dx, (value_at(sharp, {p.x + h, p.y}) - v) / h, 1e-3);
  EXPECT_NEAR(dy, (value_at(sharp, {p.x, p.y + h}) - v) / h, 1e-3);
  // Refining a scan of the wall from 2 cm off puts it back within 2 mm; the blurred cell
  // evidence knows the wall only to its cell.
  std::vector<Point2> scan;
  for (double y = -0.4; y <= 0.4; y += 0.05) scan.push_back({1.012, y});
  scan_matching::RefineSettings s;
  s.residual_sigma = 0.3;
  const scan_matching::PosePrior none{};
  const auto fit = scan_matching::refine_pose(sharp, scan, mrpt::poses::CPose2D(0.02, 0, 0), none, s);
  EXPECT_NEAR(fit.pose.x(), 0.0, 0.002);
}

TEST(MapEvidence, GradientMatchesFiniteDifferences) {
  const GridMap m = block();
  for (bool blur : {false, true}) {
    const MapEvidence e(m, blur, 3.5);
    for (const Point2 p : {Point2{1.013, 0.577}, Point2{1.21, 0.53}, Point2{0.98, 0.66}}) {
      double dx, dy;
      const double v = value_at(e, p, &dx, &dy), h = 1e-7;
      EXPECT_NEAR(dx, (value_at(e, {p.x + h, p.y}) - v) / h, 1e-4) << "blur " << blur;
      EXPECT_NEAR(dy, (value_at(e, {p.x, p.y + h}) - v) / h, 1e-4) << "blur " << blur;
    }
  }
}

}  // namespace
}  // namespace slam::rbpf_slam
