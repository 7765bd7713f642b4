#include "slam/sim/floor_texture.hpp"

#include "slam/sim/noise.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "slam/parallel/parallel.hpp"

namespace slam::sim {
namespace {

std::uint8_t clamp8(double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0l, 255l)); }

Rgb hue_color(double h, double s, double v) {  // HSV -> RGB, h in [0, 1)
  const double i = std::floor(h * 6), f = h * 6 - i;
  const double p = v * (1 - s), q = v * (1 - f * s), t = v * (1 - (1 - f) * s);
  double r = v, g = t, b = p;
  switch (static_cast<int>(i) % 6) {
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    case 5: r = v, g = p, b = q; break;
    default: break;
  }
  return {clamp8(r * 255), clamp8(g * 255), clamp8(b * 255)};
}

/// Tiles, grout and noise of texel row r: a pure function of the texel centre, so rows can be
/// split over threads without changing the result.
void paint_tile_row(const FloorStyle& s, std::uint64_t seed, FloorTexture& tex, int r) {
  const double y = tex.origin.y + (r + 0.5) * s.resolution;
  for (int c = 0; c < tex.width; ++c) {
    const double x = tex.origin.x + (c + 0.5) * s.resolution;
    const double tx = std::floor(x / s.tile_size), ty = std::floor(y / s.tile_size);
    const double gx = x - tx * s.tile_size, gy = y - ty * s.tile_size;
    Rgb base;
    double shade = 0;
    if (gx < s.grout_width || gy < s.grout_width) {
      base = s.grout;
    } else {
      const auto ix = static_cast<std::int64_t>(tx), iy = static_cast<std::int64_t>(ty);
      base = ((ix + iy) & 1) ? s.tile_b : s.tile_a;
      shade = s.tile_tint * (2 * lattice(ix, iy, seed + 1) - 1);
    }
    const double n = 0.65 * value_noise(x / s.noise_scale, y / s.noise_scale, seed + 2) +
                     0.35 * value_noise(x / (4 * s.noise_scale), y / (4 * s.noise_scale), seed + 3);
    shade += s.noise_amplitude * n;
    std::uint8_t* p = &tex.rgb[(static_cast<std::size_t>(r) * tex.width + c) * 3];
    p[0] = clamp8(base.r + shade);
    p[1] = clamp8(base.g + shade);
    p[2] = clamp8(base.b + shade);
  }
}

/// Coloured patches (discs and rotated squares: stickers, rugs, stains), in one seeded
/// sequence so they land the same way every run.
void paint_patches(const World& world, std::uint64_t seed, FloorTexture& tex) {
  const FloorStyle& s = world.floor;
  std::mt19937_64 rng(seed + 4);
  std::uniform_real_distribution<double> U(0, 1);
  const double area = (world.hi.x - world.lo.x) * (world.hi.y - world.lo.y);
  const long count = std::lround(area * s.patches_per_m2);
  for (long i = 0; i < count; ++i) {
    const V2 c{world.lo.x + U(rng) * (world.hi.x - world.lo.x), world.lo.y + U(rng) * (world.hi.y - world.lo.y)};
    const double rad = s.patch_min + U(rng) * (s.patch_max - s.patch_min);
    const bool disc = U(rng) < 0.5;
    const double ang = U(rng) * M_PI, ca = std::cos(ang), sa = std::sin(ang);
    const Rgb col = hue_color(U(rng), 0.55 + 0.4 * U(rng), 0.45 + 0.5 * U(rng));
    const int c0 = std::max(0, static_cast<int>((c.x - rad * 1.5 - tex.origin.x) / s.resolution));
    const int c1 = std::min(tex.width - 1, static_cast<int>((c.x + rad * 1.5 - tex.origin.x) / s.resolution));
    const int r0 = std::max(0, static_cast<int>((c.y - rad * 1.5 - tex.origin.y) / s.resolution));
    const int r1 = std::min(tex.height - 1, static_cast<int>((c.y + rad * 1.5 - tex.origin.y) / s.resolution));
    for (int r = r0; r <= r1; ++r) {
      for (int cc = c0; cc <= c1; ++cc) {
        const double dx = tex.origin.x + (cc + 0.5) * s.resolution - c.x;
        const double dy = tex.origin.y + (r + 0.5) * s.resolution - c.y;
        const bool inside = disc ? dx * dx + dy * dy <= rad * rad
                                 : std::abs(ca * dx + sa * dy) <= rad && std::abs(-sa * dx + ca * dy) <= rad;
        if (!inside) continue;
        std::uint8_t* p = &tex.rgb[(static_cast<std::size_t>(r) * tex.width + cc) * 3];
        p[0] = col.r;
        p[1] = col.g;
        p[2] = col.b;
      }
    }
  }
}

}  // namespace

FloorTexture make_floor_texture(const World& world) {
  const FloorStyle& s = world.floor;
  FloorTexture tex;
  tex.origin = world.lo;
  tex.resolution = s.resolution;
  tex.width = std::max(1, static_cast<int>(std::ceil((world.hi.x - world.lo.x) / s.resolution)));
  tex.height = std::max(1, static_cast<int>(std::ceil((world.hi.y - world.lo.y) / s.resolution)));
  tex.rgb.resize(static_cast<std::size_t>(tex.width) * tex.height * 3);
  const std::uint64_t seed = mix64(s.seed ^ 0xF100Full);
  parallel::for_each(static_cast<std::size_t>(tex.height),
                     [&](std::size_t r) { paint_tile_row(s, seed, tex, static_cast<int>(r)); });
  paint_patches(world, seed, tex);
  return tex;
}

}  // namespace slam::sim
