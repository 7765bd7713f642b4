#include "slam/localization/field_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "slam/io/error.hpp"
#include "slam/localization/localizer.hpp"

namespace slam::localization {
namespace {

using mrpt::poses::CPose2D;

struct Segment {
  double x0, y0, x1, y1;
};

// An 8 x 5 m room with a partition stub and two boxes: no symmetry.
std::vector<Segment> room() {
  return {{0, 0, 8, 0}, {8, 0, 8, 5}, {8, 5, 0, 5}, {0, 5, 0, 0}, {3, 0, 3, 2},
          {5.5, 3.5, 6.5, 3.5}, {6.5, 3.5, 6.5, 4.2}, {1, 4, 1.6, 4}, {1.6, 4, 1.6, 4.6}};
}

// The room as a 5 cm map: occupied along the walls, free inside, unknown outside.
io::OccupancyGrid room_map() {
  io::OccupancyGrid g;
  g.resolution = 0.05;
  g.origin_x = -1.025;  // cell centres on whole multiples of 5 cm: the walls lie on them
  g.origin_y = -1.025;
  g.width = 200;
  g.height = 140;
  g.source = "room.gridmap";
  g.occupied.assign(static_cast<std::size_t>(g.width) * g.height, 0.5f);
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      const double x = g.origin_x + (i + 0.5) * g.resolution, y = g.origin_y + (j + 0.5) * g.resolution;
      if (x > 0 && x < 8 && y > 0 && y < 5) g.occupied[static_cast<std::size_t>(j) * g.width + i] = 0.1f;
    }
  for (const auto& s : room()) {
    const double len = std::hypot(s.x1 - s.x0, s.y1 - s.y0);
    for (double d = 0; d <= len; d += 0.01) {
      const double x = s.x0 + (s.x1 - s.x0) * d / len, y = s.y0 + (s.y1 - s.y0) * d / len;
      const int i = static_cast<int>(std::floor((x - g.origin_x) / g.resolution));
      const int j = static_cast<int>(std::floor((y - g.origin_y) / g.resolution));
      g.occupied[static_cast<std::size_t>(j) * g.width + i] = 0.95f;
    }
  }
  return g;
}

// A 360-beam, 270-degree scan from `pose` (lidar on the body centre).
std::vector<scan_matching::Point2> scan_from(const CPose2D& pose) {
  std::vector<scan_matching::Point2> out;
  for (int b = 0; b < 360; ++b) {
    const double a = pose.phi() - 2.356 + b * 4.712 / 359;
    const double dx = std::cos(a), dy = std::sin(a);
    double best = 30;
    for (const auto& s : room()) {
      const double ex = s.x1 - s.x0, ey = s.y1 - s.y0, den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12) continue;
      const double t = ((s.x0 - pose.x()) * ey - (s.y0 - pose.y()) * ex) / den;
      const double u = ((s.x0 - pose.x()) * dy - (s.y0 - pose.y()) * dx) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    if (best < 30) {
      const double c = std::cos(b * 4.712 / 359 - 2.356), sn = std::sin(b * 4.712 / 359 - 2.356);
      out.push_back({best * c, best * sn});  // robot frame
    }
  }
  return out;
}

double score_at(const FieldMap& map, const std::vector<scan_matching::Point2>& pts, const CPose2D& p, double* q = nullptr) {
  std::vector<Score> s;
  map.scan_model(pts)->score({p}, s);
  if (q) *q = s[0].quality;
  return s[0].log_likelihood;
}

TEST(FieldMap, TellsWallsFreeSpaceAndUnknown) {
  const FieldMap map(room_map(), FieldOptions{});
  EXPECT_EQ(map.place(4, 2.5), FieldMap::Place::Free);
  EXPECT_EQ(map.place(3.0, 1.0), FieldMap::Place::Occupied);
  EXPECT_EQ(map.place(-0.5, 2), FieldMap::Place::Unknown);
  EXPECT_EQ(map.place(20, 2), FieldMap::Place::Outside);
  EXPECT_NEAR(map.clearance(4, 2.5), std::hypot(1.0, 0.5), 0.12);  // the partition's end at (3, 2); chamfer error < 8 %
  EXPECT_NEAR(map.free_area(), 8 * 5 - 2 * 0.15 * 13, 3.0);
  std::mt19937_64 rng(1);
  for (int k = 0; k < 2000; ++k) {
    const CPose2D p = map.sample(rng);
    ASSERT_EQ(map.place(p.x(), p.y()), FieldMap::Place::Free);
    ASSERT_GE(map.clearance(p.x(), p.y()), 0.15 - 0.05);
  }
}

TEST(FieldMap, TheTruePoseScoresBestAndFitsTheScan) {
  const FieldMap map(room_map(), FieldOptions{});
  const CPose2D truth(5, 1.5, 0.4);
  const auto pts = map.points([&] {
    auto scan = mrpt::obs::CObservation2DRangeScan::Create();
    (void)scan;
    return *scan;
  }());
  EXPECT_TRUE(pts.empty());  // an empty scan has no points
  const auto scan = scan_from(truth);
  double q_true = 0, q_off = 0, q_far = 0;
  const double at_truth = score_at(map, scan, truth, &q_true);
  EXPECT_GT(q_true, 0.8);
  for (const CPose2D& d : {CPose2D(0.1, 0, 0), CPose2D(0, -0.1, 0), CPose2D(0, 0, 0.05)})
    EXPECT_LT(score_at(map, scan, truth + d, &q_off), at_truth);
  score_at(map, scan, CPose2D(2, 3, -1), &q_far);
  EXPECT_LT(q_far, 0.4);
  // Refinement pulls a slightly wrong guess back.
  const CPose2D guess = truth + CPose2D(0.04, -0.03, 0.02);
  const CPose2D refined = map.scan_model(scan)->refine(guess);
  EXPECT_LT(refined.distanceTo(truth), 0.5 * guess.distanceTo(truth));
  EXPECT_LT(std::abs(std::remainder(refined.phi() - truth.phi(), 2 * M_PI)), 0.01);
}

TEST(FieldMap, GlobalLocalizationFindsTheRobotInTheRoom) {
  const FieldMap map(room_map(), FieldOptions{});
  LocalizerOptions o;
  o.global_particles = 20000;
  Localizer loc(o, odometry::MotionNoise{}, map);
  loc.start_global();
  CPose2D truth(1.0, 1.0, 0.0), odo;
  const CPose2D step(0.05, 0, 0.004);
  for (int k = 0; k < 100; ++k) {
    if (k) truth = truth + step, odo = odo + step;
    if (loc.due(odo)) loc.update(0.1 * k, odo, *map.scan_model(scan_from(truth)));
    else loc.follow(0.1 * k, odo);
  }
  ASSERT_TRUE(loc.converged());
  EXPECT_LT(loc.events().front().distance, 5.0);
  EXPECT_LT(loc.estimate().pose.distanceTo(truth), 0.03);
  EXPECT_FALSE(loc.estimate().ambiguous);
}

TEST(FieldMap, MapsWithoutObstaclesOrFreeSpaceAreErrors) {
  io::OccupancyGrid g = room_map();
  std::fill(g.occupied.begin(), g.occupied.end(), 0.1f);
  EXPECT_THROW(FieldMap(g, FieldOptions{}), io::InputError);
  std::fill(g.occupied.begin(), g.occupied.end(), 0.9f);
  EXPECT_THROW(FieldMap(g, FieldOptions{}), io::InputError);
  FieldOptions bad;
  bad.free_threshold = 0.8;
  EXPECT_THROW(FieldMap(room_map(), bad), std::invalid_argument);
}

}  // namespace
}  // namespace slam::localization
