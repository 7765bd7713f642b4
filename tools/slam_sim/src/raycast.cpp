#include "slam/sim/raycast.hpp"

#include "slam/sim/noise.hpp"

#include <algorithm>
#include <cmath>

namespace slam::sim {
namespace {

constexpr std::uint32_t kWall = 0u << 30, kSolid = 1u << 30, kCylinder = 2u << 30, kIndex = (1u << 30) - 1;
constexpr double kEps = 1e-9;

/// Does segment a-b touch the rectangle [lo, hi]? (Liang-Barsky clipping.)
bool segment_touches_box(V2 a, V2 b, V2 lo, V2 hi) {
  double t0 = 0, t1 = 1;
  const V2 d = b - a;
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {a.x - lo.x, hi.x - a.x, a.y - lo.y, hi.y - a.y};
  for (int i = 0; i < 4; ++i) {
    if (std::abs(p[i]) < 1e-15) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

/// Lambert-like shading from a fixed horizontal light, so walls facing
/// different ways differ in brightness (the images read as rooms, not a void).
double facing(double nx, double ny) { return 0.78 + 0.22 * std::abs(0.6 * nx + 0.8 * ny); }

Rgb scale(Rgb c, double f) {
  auto s = [f](std::uint8_t v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v * f), 0l, 255l)); };
  return {s(c.r), s(c.g), s(c.b)};
}

}  // namespace

void Scene::add_solid_planes(Solid& s, V2 c, double yaw, double hx, double hy) const {
  const double cs = std::cos(yaw), sn = std::sin(yaw);
  const V3 e1{cs, sn, 0}, e2{-sn, cs, 0};
  const V3 c3{c.x, c.y, 0};
  auto add = [&](V3 n, double d, HitKind face) {
    s.planes[s.n] = {n, d};
    s.faces[s.n] = static_cast<std::uint8_t>(face);
    ++s.n;
  };
  const HitKind side = s.faces[0] == static_cast<std::uint8_t>(HitKind::RampTop) ? HitKind::RampSide
                                                                                  : HitKind::Obstacle;
  s.n = 0;
  add(e1, dot(e1, c3) + hx, side);
  add(-1.0 * e1, -dot(e1, c3) + hx, side);
  add(e2, dot(e2, c3) + hy, side);
  add(-1.0 * e2, -dot(e2, c3) + hy, side);
  add({0, 0, -1}, 0, side);  // bottom, on the floor
}

Scene::Solid Scene::box_solid(const Box& b) const {
  Solid s;
  s.faces[0] = static_cast<std::uint8_t>(HitKind::Obstacle);
  add_solid_planes(s, b.center, b.yaw, b.size.x / 2, b.size.y / 2);
  s.planes[s.n] = {{0, 0, 1}, b.height};
  s.faces[s.n++] = static_cast<std::uint8_t>(HitKind::Obstacle);
  s.color = b.color;
  s.material = b.material;
  return s;
}

Scene::Solid Scene::ramp_solid(const Ramp& r) const {
  Solid s;
  s.faces[0] = static_cast<std::uint8_t>(HitKind::RampTop);
  add_solid_planes(s, r.center, r.yaw, r.length / 2, r.width / 2);
  // Up slope z <= k (u + L/2), top z <= rise, down slope z <= k (L/2 - u),
  // with u = e1 . (p - c) and k = rise / slope length.
  const double k = r.rise / ((r.length - r.flat) / 2);
  const V3 e1{std::cos(r.yaw), std::sin(r.yaw), 0};
  const double e1c = e1.x * r.center.x + e1.y * r.center.y;
  const auto top = static_cast<std::uint8_t>(HitKind::RampTop);
  s.planes[s.n] = {{-k * e1.x, -k * e1.y, 1}, k * r.length / 2 - k * e1c};
  s.faces[s.n++] = top;
  s.planes[s.n] = {{k * e1.x, k * e1.y, 1}, k * r.length / 2 + k * e1c};
  s.faces[s.n++] = top;
  s.planes[s.n] = {{0, 0, 1}, r.rise};
  s.faces[s.n++] = top;
  s.color = r.side_color;
  return s;
}

Scene::Scene(const World& world, const FloorTexture* floor, double cell_size)
    : world_(world), floor_(floor), seed_(mix64(world.floor.seed ^ 0x3A11ull)), cell_(cell_size) {
  for (const auto& w : world.walls)
    if (w.material != Material::Glass) walls_.push_back(w);
  for (const auto& b : world.boxes)
    if (b.material != Material::Glass) solids_.push_back(box_solid(b));
  for (const auto& r : world.ramps) solids_.push_back(ramp_solid(r));
  for (const auto& c : world.cylinders)
    if (c.material != Material::Glass) cylinders_.push_back(c);
  build_grid();
}

void Scene::build_grid() {
  lo_ = world_.lo;
  nx_ = std::max(1, static_cast<int>(std::ceil((world_.hi.x - world_.lo.x) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((world_.hi.y - world_.lo.y) / cell_)));
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx_) * ny_);
  auto cell_range = [&](V2 a, V2 b, int& x0, int& y0, int& x1, int& y1) {
    x0 = std::clamp(static_cast<int>(std::floor((std::min(a.x, b.x) - lo_.x) / cell_)) - 0, 0, nx_ - 1);
    x1 = std::clamp(static_cast<int>(std::floor((std::max(a.x, b.x) - lo_.x) / cell_)), 0, nx_ - 1);
    y0 = std::clamp(static_cast<int>(std::floor((std::min(a.y, b.y) - lo_.y) / cell_)), 0, ny_ - 1);
    y1 = std::clamp(static_cast<int>(std::floor((std::max(a.y, b.y) - lo_.y) / cell_)), 0, ny_ - 1);
  };
  const double pad = 1e-6;
  for (std::uint32_t i = 0; i < walls_.size(); ++i) {
    int x0, y0, x1, y1;
    cell_range(walls_[i].a, walls_[i].b, x0, y0, x1, y1);
    for (int y = std::max(0, y0 - 1); y <= std::min(ny_ - 1, y1 + 1); ++y)
      for (int x = std::max(0, x0 - 1); x <= std::min(nx_ - 1, x1 + 1); ++x) {
        const V2 clo{lo_.x + x * cell_ - pad, lo_.y + y * cell_ - pad};
        const V2 chi{clo.x + cell_ + 2 * pad, clo.y + cell_ + 2 * pad};
        if (segment_touches_box(walls_[i].a, walls_[i].b, clo, chi))
          cells[static_cast<std::size_t>(y) * nx_ + x].push_back(kWall | i);
      }
  }
  auto add_box = [&](std::uint32_t id, V2 c, double radius) {
    int x0, y0, x1, y1;
    cell_range(c - V2{radius, radius}, c + V2{radius, radius}, x0, y0, x1, y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) cells[static_cast<std::size_t>(y) * nx_ + x].push_back(id);
  };
  std::uint32_t si = 0;
  for (const auto& b : world_.boxes)
    if (b.material != Material::Glass) add_box(kSolid | si++, b.center, 0.5 * std::hypot(b.size.x, b.size.y) + pad);
  for (const auto& r : world_.ramps) add_box(kSolid | si++, r.center, 0.5 * std::hypot(r.length, r.width) + pad);
  for (std::uint32_t i = 0; i < cylinders_.size(); ++i)
    add_box(kCylinder | i, cylinders_[i].center, cylinders_[i].radius + pad);
  start_.assign(cells.size() + 1, 0);
  for (std::size_t k = 0; k < cells.size(); ++k) start_[k + 1] = start_[k] + static_cast<std::uint32_t>(cells[k].size());
  items_.reserve(start_.back());
  for (const auto& c : cells) items_.insert(items_.end(), c.begin(), c.end());
}

void Scene::hit_wall(std::uint32_t i, V3 o, V3 d, double t_end, Hit& best) const {
  const Wall& w = walls_[i];
  const V2 e = w.b - w.a, d2{d.x, d.y};
  const double den = cross(d2, e);
  if (std::abs(den) < 1e-15) return;
  const V2 q = w.a - V2{o.x, o.y};
  const double t = cross(q, e) / den, s = cross(q, d2) / den;
  if (s < 0 || s > 1 || t <= kEps || t >= best.t || t > t_end) return;
  const double z = o.z + t * d.z;
  if (z < 0 || z > w.height) return;
  best.t = t;
  best.kind = HitKind::Wall;
  best.material = w.material;
  // Plaster: the wall's colour, shaded by its facing, mottled by noise along
  // it (10 cm scale), with a dark 10 cm skirting board.
  const double len = norm(e);
  const double f = facing(-e.y / len, e.x / len) * (1 + 0.06 * value_noise(s * len / 0.1, z / 0.1, seed_ + i));
  best.color = scale(w.color, z < 0.1 ? 0.45 * f : f);
}

void Scene::hit_solid(std::uint32_t i, V3 o, V3 d, double t_end, Hit& best) const {
  const Solid& s = solids_[i];
  double t0 = 0, t1 = std::min(t_end, best.t);
  int face = -1;
  for (int k = 0; k < s.n; ++k) {
    const double den = dot(s.planes[k].n, d), num = s.planes[k].d - dot(s.planes[k].n, o);
    if (std::abs(den) < 1e-15) {
      if (num < 0) return;
      continue;
    }
    const double t = num / den;
    if (den < 0) {
      if (t > t0) t0 = t, face = k;
    } else if (t < t1) {
      t1 = t;
    }
    if (t0 > t1) return;
  }
  if (face < 0 || t0 <= kEps || t0 >= best.t) return;  // origin inside (never for a sensor) or farther
  best.t = t0;
  best.kind = static_cast<HitKind>(s.faces[face]);
  best.material = s.material;
  if (best.kind == HitKind::RampTop && floor_) {
    best.color = floor_->at(o.x + t0 * d.x, o.y + t0 * d.y);
  } else {
    const V3& n = s.planes[face].n;
    best.color = scale(s.color, n.z > 0.5 ? 1.0 : facing(n.x, n.y));
  }
}

void Scene::hit_cylinder(std::uint32_t i, V3 o, V3 d, double t_end, Hit& best) const {
  const Cylinder& c = cylinders_[i];
  const V2 d2{d.x, d.y}, m{o.x - c.center.x, o.y - c.center.y};
  const double a = dot(d2, d2), b = dot(d2, m), cc = dot(m, m) - c.radius * c.radius;
  const double lim = std::min(t_end, best.t);
  double t = -1;
  if (a > 1e-18 && cc > 0) {
    const double disc = b * b - a * cc;
    if (disc < 0) return;
    const double ts = (-b - std::sqrt(disc)) / a;
    const double z = o.z + ts * d.z;
    if (ts > kEps && z >= 0 && z <= c.height) t = ts;
  }
  if (t < 0 && d.z < 0 && o.z > c.height) {  // the top cap, seen from above
    const double tc = (c.height - o.z) / d.z;
    const double px = m.x + tc * d.x, py = m.y + tc * d.y;
    if (px * px + py * py <= c.radius * c.radius) t = tc;
  }
  if (t <= kEps || t > lim) return;
  best.t = t;
  best.kind = HitKind::Obstacle;
  best.material = c.material;
  const double px = m.x + t * d.x, py = m.y + t * d.y;
  best.color = o.z + t * d.z >= c.height - 1e-9 ? c.color : scale(c.color, facing(px / c.radius, py / c.radius));
}

void Scene::test_cell(int cx, int cy, V3 o, V3 d, double t_end, Hit& best) const {
  const std::size_t k = static_cast<std::size_t>(cy) * nx_ + cx;
  for (std::uint32_t j = start_[k]; j < start_[k + 1]; ++j) {
    const std::uint32_t id = items_[j], idx = id & kIndex;
    switch (id & ~kIndex) {
      case kWall: hit_wall(idx, o, d, t_end, best); break;
      case kSolid: hit_solid(idx, o, d, t_end, best); break;
      default: hit_cylinder(idx, o, d, t_end, best); break;
    }
  }
}

Hit Scene::cast(V3 o, V3 d, double t_max) const {
  Hit best;
  double t_end = t_max;
  const double t_floor = d.z < 0 ? -o.z / d.z : std::numeric_limits<double>::infinity();
  t_end = std::min(t_end, t_floor);

  // Clip the ray's ground track to the grid, then walk the cells it crosses.
  const V2 hi{lo_.x + nx_ * cell_, lo_.y + ny_ * cell_};
  double ta = 0, tb = t_end;
  const double od[2] = {o.x, o.y}, dd[2] = {d.x, d.y}, glo[2] = {lo_.x, lo_.y}, ghi[2] = {hi.x, hi.y};
  bool inside = true;
  for (int a = 0; a < 2 && inside; ++a) {
    if (std::abs(dd[a]) < 1e-15) {
      inside = od[a] >= glo[a] && od[a] <= ghi[a];
      continue;
    }
    double t1 = (glo[a] - od[a]) / dd[a], t2 = (ghi[a] - od[a]) / dd[a];
    if (t1 > t2) std::swap(t1, t2);
    ta = std::max(ta, t1);
    tb = std::min(tb, t2);
    inside = ta <= tb;
  }
  if (inside) {
    const double px = o.x + ta * d.x, py = o.y + ta * d.y;
    int cx = std::clamp(static_cast<int>(std::floor((px - lo_.x) / cell_)), 0, nx_ - 1);
    int cy = std::clamp(static_cast<int>(std::floor((py - lo_.y) / cell_)), 0, ny_ - 1);
    const int sx = d.x > 0 ? 1 : -1, sy = d.y > 0 ? 1 : -1;
    const double inf = std::numeric_limits<double>::infinity();
    const double dtx = std::abs(d.x) > 1e-15 ? cell_ / std::abs(d.x) : inf;
    const double dty = std::abs(d.y) > 1e-15 ? cell_ / std::abs(d.y) : inf;
    double tx = std::abs(d.x) > 1e-15 ? (lo_.x + (cx + (sx > 0 ? 1 : 0)) * cell_ - o.x) / d.x : inf;
    double ty = std::abs(d.y) > 1e-15 ? (lo_.y + (cy + (sy > 0 ? 1 : 0)) * cell_ - o.y) / d.y : inf;
    for (;;) {
      test_cell(cx, cy, o, d, t_end, best);
      const double t_exit = std::min(tx, ty);
      if (best.t <= t_exit + 1e-12 || t_exit > tb) break;
      if (tx < ty) {
        cx += sx;
        tx += dtx;
        if (cx < 0 || cx >= nx_) break;
      } else {
        cy += sy;
        ty += dty;
        if (cy < 0 || cy >= ny_) break;
      }
    }
  }
  if (!best && t_floor <= t_max) {
    best.t = t_floor;
    best.kind = HitKind::Floor;
    if (floor_) best.color = floor_->at(o.x + t_floor * d.x, o.y + t_floor * d.y);
  }
  return best;
}

}  // namespace slam::sim
