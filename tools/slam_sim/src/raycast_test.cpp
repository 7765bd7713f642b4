#include "slam/sim/raycast.hpp"

#include <gtest/gtest.h>

#include <random>

#include "slam/sim/floor_texture.hpp"

using namespace slam::sim;

namespace {

World one_wall() {
  World w;
  w.walls.push_back({{5, -10}, {5, 10}, 2.0, {10, 20, 30}, Material::Normal});
  w.floor.resolution = 0.02;
  w.compute_bounds();
  return w;
}

}  // namespace

TEST(Raycast, BeamHitsWallAtKnownDistance) {
  const World w = one_wall();
  const Scene s(w, nullptr);
  Hit h = s.cast({0, 0, 0.5}, {1, 0, 0}, 30);
  ASSERT_EQ(h.kind, HitKind::Wall);
  EXPECT_NEAR(h.t, 5.0, 1e-12);
  EXPECT_NEAR(h.color.b, 30 * 0.8, 4);  // the wall's colour, shaded by its facing
  h = s.cast({0, 0, 0.5}, {std::cos(0.5), std::sin(0.5), 0}, 30);
  EXPECT_NEAR(h.t, 5.0 / std::cos(0.5), 1e-12);
  h = s.cast({1, 2, 0.5}, {2, 0, 0}, 30);  // non-unit direction: t in units of |d|
  EXPECT_NEAR(h.t, 2.0, 1e-12);
  EXPECT_FALSE(s.cast({0, 0, 0.5}, {-1, 0, 0}, 30));          // away from the wall: no floor, no wall
  EXPECT_FALSE(s.cast({0, 0, 0.5}, {1, 0, 0}, 4.9));          // beyond t_max
  EXPECT_FALSE(s.cast({0, 0, 0.5}, {1, 0, 0.4}, 30));         // over the 2 m wall (z = 2.5 at x = 5)
  EXPECT_EQ(s.cast({0, 0, 0.5}, {1, 0, 0.2}, 30).kind, HitKind::Wall);  // z = 1.5 at the wall
}

TEST(Raycast, FloorPlaneIntersectionAndColour) {
  World w = one_wall();
  const FloorTexture tex = make_floor_texture(w);
  const Scene s(w, &tex);
  const Hit h = s.cast({0, 0, 1}, {1, 0.5, -1}, 30);
  ASSERT_EQ(h.kind, HitKind::Floor);
  EXPECT_NEAR(h.t, 1.0, 1e-12);
  EXPECT_EQ(h.color, tex.at(1.0, 0.5));
  // A beam tilted down hits the floor before the wall: 0.5 m up, 1:20 slope -> 10 m, wall at 5 m.
  EXPECT_EQ(s.cast({0, 0, 0.5}, {1, 0, -0.05}, 30).kind, HitKind::Wall);
  EXPECT_NEAR(s.cast({0, 0, 0.5}, {1, 0, -0.2}, 30).t, 2.5, 1e-12);
}

TEST(Raycast, BoxesCylindersRampsAndGlass) {
  World w = one_wall();
  w.boxes.push_back({{3, 0}, {0.4, 0.4}, 0.0, 0.3, {1, 2, 3}, Material::Normal});
  w.cylinders.push_back({{3, 2}, 0.25, 1.0, {4, 5, 6}, Material::Normal});
  w.walls.push_back({{2, -1}, {2, -3}, 2.0, {0, 0, 0}, Material::Glass});
  Ramp r;
  r.center = {0, 4};
  r.length = 2;
  r.width = 1;
  r.rise = 0.2;
  r.flat = 1;
  w.ramps.push_back(r);
  w.compute_bounds();
  const FloorTexture tex = make_floor_texture(w);
  const Scene s(w, &tex);
  // Lidar height passes over the 0.3 m box; the camera sees its top from above.
  EXPECT_EQ(s.cast({0, 0, 0.5}, {1, 0, 0}, 30).kind, HitKind::Wall);
  Hit h = s.cast({3.1, 0.1, 1.0}, {0, 0, -1}, 30);
  EXPECT_EQ(h.kind, HitKind::Obstacle);
  EXPECT_NEAR(h.t, 0.7, 1e-12);
  h = s.cast({2.9, -0.5, 0.2}, {0, 1, 0}, 30);  // side face at y = -0.2
  EXPECT_NEAR(h.t, 0.3, 1e-12);
  // Cylinder side at distance 3 - 0.25 along y = 2; its top cap from above.
  h = s.cast({0, 2, 0.5}, {1, 0, 0}, 30);
  EXPECT_EQ(h.kind, HitKind::Obstacle);
  EXPECT_NEAR(h.t, 2.75, 1e-12);
  h = s.cast({3.1, 2, 1.5}, {0, 0, -1}, 30);
  EXPECT_NEAR(h.t, 0.5, 1e-12);
  EXPECT_EQ(h.color, (Rgb{4, 5, 6}));  // top cap: unshaded
  // Glass is invisible to the sensors.
  EXPECT_NEAR(s.cast({0, -2, 0.5}, {1, 0, 0}, 30).t, 5.0, 1e-12);
  // Ramp: vertical rays measure the surface height; slopes are 0.5 m long.
  for (double x : {-0.9, -0.75, -0.3, 0.0, 0.4, 0.6, 0.95}) {
    const double hgt = r.height_at({x, 4.1});
    h = s.cast({x, 4.1, 1.0}, {0, 0, -1}, 30);
    EXPECT_EQ(h.kind, HitKind::RampTop) << x;
    EXPECT_NEAR(h.t, 1.0 - hgt, 1e-12) << x;
    EXPECT_EQ(h.color, tex.at(x, 4.1));
  }
  EXPECT_NEAR(r.height_at({-0.75, 4}), 0.1, 1e-12);
  EXPECT_NEAR(r.height_at({0.2, 4}), 0.2, 1e-12);
  // Side face of the ramp (v = +-0.5) seen horizontally at 5 cm: the flat top is 0.2 high.
  h = s.cast({0, 6, 0.05}, {0, -1, 0}, 30);
  EXPECT_EQ(h.kind, HitKind::RampSide);
  EXPECT_NEAR(h.t, 1.5, 1e-12);
}

// The grid walk must find exactly what testing every wall finds.
TEST(Raycast, GridMatchesBruteForce) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0, 20);
  World w;
  for (int i = 0; i < 60; ++i) {
    const V2 a{U(rng), U(rng)};
    const double ang = U(rng), len = 0.2 + U(rng) / 4;
    w.walls.push_back({a, {a.x + len * std::cos(ang), a.y + len * std::sin(ang)}, 3.0, {1, 1, 1}, Material::Normal});
  }
  w.compute_bounds();
  const Scene s(w, nullptr, 0.37);
  for (int k = 0; k < 20000; ++k) {
    const V3 o{U(rng), U(rng), 0.5};
    const double ang = U(rng);
    const V3 d{std::cos(ang), std::sin(ang), 0};
    double best = 30;
    for (const auto& wall : w.walls) {
      const V2 e = wall.b - wall.a, q = wall.a - V2{o.x, o.y}, d2{d.x, d.y};
      const double den = cross(d2, e);
      if (std::abs(den) < 1e-15) continue;
      const double t = cross(q, e) / den, u = cross(q, d2) / den;
      if (u >= 0 && u <= 1 && t > 1e-9) best = std::min(best, t);
    }
    const Hit h = s.cast(o, d, 30);
    if (best < 30) {
      ASSERT_TRUE(h) << k;
      ASSERT_NEAR(h.t, best, 1e-9) << k;
    } else {
      ASSERT_FALSE(h) << k;
    }
  }
}
