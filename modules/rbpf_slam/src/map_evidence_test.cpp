#include "map_evidence.hpp"

#include <gtest/gtest.h>

namespace slam::rbpf {
namespace {

using scan_matching::Point2;

// A 0.05 m map with a block of cells at the 3.5 log-odds clamp and a softer neighbour.
GridMap block() {
  GridMap m(0.05);
  for (int y = 10; y < 14; ++y) m.add_span(y, 20, 24, 350, -200, 350);
  m.add(24, 11, 150, -200, 350);
  return m;
}

double value_at(const MapEvidence& e, Point2 p, double* dx = nullptr, double* dy = nullptr) {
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
}  // namespace slam::rbpf
