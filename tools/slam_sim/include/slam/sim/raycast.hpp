#pragma once
#include <cstdint>
#include <limits>
#include <vector>

#include "slam/sim/floor_texture.hpp"
#include "slam/sim/world.hpp"

namespace slam::sim {

enum class HitKind : std::uint8_t { None, Floor, Wall, Obstacle, RampTop, RampSide };

struct Hit {
  double t = std::numeric_limits<double>::infinity();  ///< ray parameter of the hit
  HitKind kind = HitKind::None;
  Material material = Material::Normal;
  Rgb color;
  explicit operator bool() const { return kind != HitKind::None; }
};

/// Exact ray casting against the world: vertical walls (segment
/// intersection), boxes and ramps (convex solids, clipped plane by plane),
/// cylinders (quadratic plus top cap) and the floor plane z = 0. A uniform
/// 2-D grid over the primitives, walked cell by cell (Amanatides-Woo), keeps
/// a ray's cost to the few cells it crosses. Glass is invisible here.
class Scene {
 public:
  /// `floor` supplies colours of floor and ramp tops; it must outlive the Scene.
  Scene(const World& world, const FloorTexture* floor, double cell_size = 0.4);

  /// Nearest surface along o + t d, t in (0, t_max]; d need not be unit
  /// length (t is then in units of |d|). Floor colour comes from the texture.
  Hit cast(V3 o, V3 d, double t_max) const;

  double floor_height(V2 p) const { return world_.floor_height(p); }
  const World& world() const { return world_; }

 private:
  struct Plane {
    V3 n;
    double d;  ///< inside: n . p <= d
  };
  struct Solid {
    Plane planes[8];
    std::uint8_t faces[8];  ///< HitKind of each face
    int n = 0;
    Rgb color;
    Material material = Material::Normal;
  };
  void add_solid_planes(Solid& s, V2 center, double yaw, double hx, double hy) const;
  Solid box_solid(const Box& b) const;
  Solid ramp_solid(const Ramp& r) const;
  /// The uniform grid over the primitives (start_, items_).
  void build_grid();
  void hit_wall(std::uint32_t i, V3 o, V3 d, double t_end, Hit& best) const;
  void hit_solid(std::uint32_t i, V3 o, V3 d, double t_end, Hit& best) const;
  void hit_cylinder(std::uint32_t i, V3 o, V3 d, double t_end, Hit& best) const;
  void test_cell(int cx, int cy, V3 o, V3 d, double t_end, Hit& best) const;

  const World& world_;
  const FloorTexture* floor_;
  std::uint64_t seed_;  ///< wall mottling
  std::vector<Wall> walls_;  ///< glass removed
  std::vector<Solid> solids_;
  std::vector<Cylinder> cylinders_;
  // Grid in CSR form: items of cell k are items_[start_[k] .. start_[k+1]).
  V2 lo_;
  double cell_ = 0.4;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_, items_;
};

}  // namespace slam::sim
