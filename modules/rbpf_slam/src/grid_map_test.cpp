#include "slam/rbpf_slam/grid_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "slam/rbpf_slam/map_update.hpp"
#include "synthetic_world.hpp"

namespace slam::rbpf_slam {
namespace {

TEST(GridMap, GrowsInEveryDirectionAndReadsUnknownAsZero) {
  GridMap m(0.05);
  EXPECT_EQ(m.at(5, 5), 0);
  m.add(-100, -70, 50, -200, 200);
  m.add(300, 250, -20, -200, 200);
  EXPECT_EQ(m.at(-100, -70), 50);
  EXPECT_EQ(m.at(300, 250), -20);
  EXPECT_EQ(m.at(0, 0), 0);
  m.add(-100, -70, 500, -200, 200);
  EXPECT_EQ(m.at(-100, -70), 200);  // clamped
  int x0, y0, x1, y1;
  ASSERT_TRUE(m.bounds(x0, y0, x1, y1));
  EXPECT_LE(x0, -100);
  EXPECT_GT(x1, 300);
}

TEST(GridMap, CopyOnWriteClonesOnlyTouchedTiles) {
  GridMap a(0.05);
  for (int x = 0; x < 200; ++x) a.add_span(x, 0, 200, 10, -300, 300);
  const std::size_t tiles = a.allocated_tiles();
  EXPECT_EQ(a.unique_tiles(), tiles);
  GridMap b = a;  // shares every tile
  EXPECT_EQ(a.unique_tiles(), 0u);
  b.add(5, 5, 7, -300, 300);
  EXPECT_EQ(b.at(5, 5), 17);
  EXPECT_EQ(a.at(5, 5), 10);  // the original is untouched
  EXPECT_EQ(b.unique_tiles(), 1u);
  EXPECT_EQ(a.unique_tiles(), 1u);
  EXPECT_EQ(a.at(150, 150), b.at(150, 150));
}

TEST(GridMap, ExportsToMrptWithFreeProbabilityConvention) {
  GridMap m(0.1);
  m.add(3, 4, 300, -300, 300);   // occupied
  m.add(6, 4, -300, -300, 300);  // free
  const auto g = m.to_mrpt();
  EXPECT_NEAR(g.getResolution(), 0.1, 1e-6);
  EXPECT_LT(g.getPos(0.35, 0.45), 0.1);  // MRPT: value = probability of free
  EXPECT_GT(g.getPos(0.65, 0.45), 0.9);
  EXPECT_NEAR(g.getPos(1.05, 1.05), 0.5, 0.01);
}

TEST(MapUpdate, ClearsTheVisibleRoomAndMarksItsWalls) {
  const auto world = test::synthetic_room();
  const mrpt::poses::CPose2D pose(6, 1.5, 0.3);
  const auto scan = test::synthetic_scan(world, pose, 1081);
  MapOptions o;
  const ScanGeometry g = make_scan_geometry(*scan, o, MatchOptions{});
  GridMap m(o.resolution);
  insert_scan(m, g, pose, o);
  auto cell = [&](double x, double y) { return m.at(m.cell_of(x), m.cell_of(y)); };
  EXPECT_LT(cell(6.0, 2.5), 0);  // open floor between robot and partition
  EXPECT_LT(cell(8.0, 1.0), 0);
  EXPECT_GT(cell(6.0, 3.0), 0);    // the partition
  EXPECT_GT(std::max(cell(11.99, 0.5), cell(12.01, 0.5)), 0);  // east wall
  EXPECT_EQ(cell(6.0, 5.0), 0);    // behind the partition: unseen
  EXPECT_EQ(cell(13.0, 1.0), 0);   // outside the room
  int hits = 0;
  int x0, y0, x1, y1;
  ASSERT_TRUE(m.bounds(x0, y0, x1, y1));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) hits += m.at(x, y) > 0;
  EXPECT_GT(hits, 300);
}

}  // namespace
}  // namespace slam::rbpf_slam
