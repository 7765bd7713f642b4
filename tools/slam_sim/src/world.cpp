#include "slam/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "slam/config/ini_file.hpp"
#include "slam/io/error.hpp"

namespace slam::sim {
namespace fs = std::filesystem;

double Ramp::height_at(V2 p) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const V2 d = p - center;
  const double u = c * d.x + s * d.y, v = -s * d.x + c * d.y;
  if (std::abs(u) > length / 2 || std::abs(v) > width / 2) return 0.0;
  const double slope_len = (length - flat) / 2;
  const double from_end = length / 2 - std::abs(u);  // distance from the nearer end
  if (slope_len <= 0 || from_end >= slope_len) return rise;
  return rise * from_end / slope_len;
}

void World::compute_bounds() {
  const double inf = std::numeric_limits<double>::infinity();
  lo = {inf, inf};
  hi = {-inf, -inf};
  auto grow = [&](V2 p, double r) {
    lo.x = std::min(lo.x, p.x - r);
    lo.y = std::min(lo.y, p.y - r);
    hi.x = std::max(hi.x, p.x + r);
    hi.y = std::max(hi.y, p.y + r);
  };
  for (const auto& w : walls) grow(w.a, 0), grow(w.b, 0);
  for (const auto& b : boxes) grow(b.center, 0.5 * std::hypot(b.size.x, b.size.y));
  for (const auto& c : cylinders) grow(c.center, c.radius);
  for (const auto& r : ramps) grow(r.center, 0.5 * std::hypot(r.length, r.width));
  if (!(lo.x <= hi.x)) lo = hi = {0, 0};
  lo = lo - V2{margin, margin};
  hi = hi + V2{margin, margin};
}

double World::floor_height(V2 p) const {
  double h = 0;
  for (const auto& r : ramps) h = std::max(h, r.height_at(p));
  return h;
}

namespace {

/// The project's strict ini reader (config::IniFile) with the typed checks
/// the scenario needs.
class Ini {
 public:
  Ini(const std::string& path, const std::vector<std::string>& overrides)
      : ini_(config::IniFile::read(path)), path_(path) {
    for (const auto& o : overrides) {
      const auto dot = o.find('.'), eq = o.find('=');
      if (dot == std::string::npos || eq == std::string::npos || dot == 0 || eq < dot + 2)
        io::fail(path, "override '" + o + "': expected SECTION.KEY=VALUE");
      ini_.set(o.substr(0, dot), o.substr(dot + 1, eq - dot - 1), o.substr(eq + 1));
    }
  }
  const std::string& path() const { return path_; }

  [[noreturn]] void bad(const std::string& sec, const std::string& key, const std::string& what) const {
    ini_.fail(sec, key, what);
  }
  bool has(const std::string& sec, const std::string& key) const { return ini_.has(sec, key); }
  std::vector<std::string> keys(const std::string& sec) { return ini_.keys(sec); }
  std::string str(const std::string& sec, const std::string& key, const std::string& def) {
    const std::string v = ini_.text(sec, key);
    return has(sec, key) ? v : def;
  }
  double num(const std::string& sec, const std::string& key, double def) {
    const std::string v = str(sec, key, "");
    if (v.empty()) {
      if (has(sec, key)) bad(sec, key, "empty value, expected a number");
      return def;
    }
    return parse_number(sec, key, v);
  }
  double positive(const std::string& sec, const std::string& key, double def) {
    const double v = num(sec, key, def);
    if (!(v > 0)) bad(sec, key, "must be positive");
    return v;
  }
  double non_negative(const std::string& sec, const std::string& key, double def) {
    const double v = num(sec, key, def);
    if (!(v >= 0)) bad(sec, key, "must not be negative");
    return v;
  }
  double probability(const std::string& sec, const std::string& key, double def) {
    const double v = num(sec, key, def);
    if (!(v >= 0 && v <= 1)) bad(sec, key, "must be in [0, 1]");
    return v;
  }
  int integer(const std::string& sec, const std::string& key, int def) {
    const double v = num(sec, key, def);
    if (v != std::floor(v) || std::abs(v) > 1e9) bad(sec, key, "expected an integer");
    return static_cast<int>(v);
  }
  bool boolean(const std::string& sec, const std::string& key, bool def) {
    const std::string v = str(sec, key, "");
    return v.empty() ? def : ini_.boolean(sec, key, v);
  }
  std::vector<double> numbers(const std::string& sec, const std::string& key, const std::string& text) const {
    std::vector<double> out;
    std::string t = text;
    std::replace(t.begin(), t.end(), ',', ' ');
    std::istringstream in(t);
    std::string tok;
    while (in >> tok) out.push_back(parse_number(sec, key, tok));
    return out;
  }
  Rgb color(const std::string& sec, const std::string& key, const std::string& text) const {
    const auto v = numbers(sec, key, text);
    if (v.size() != 3) bad(sec, key, "expected a colour 'R G B' (or R,G,B) with values 0..255");
    for (double c : v)
      if (c < 0 || c > 255 || c != std::floor(c)) bad(sec, key, "colour components must be integers 0..255");
    return {static_cast<std::uint8_t>(v[0]), static_cast<std::uint8_t>(v[1]), static_cast<std::uint8_t>(v[2])};
  }
  Rgb color(const std::string& sec, const std::string& key, Rgb def) {
    const std::string v = str(sec, key, "");
    return v.empty() ? def : color(sec, key, v);
  }
  double parse_number(const std::string& sec, const std::string& key, const std::string& tok) const {
    return ini_.number(sec, key, tok);
  }
  /// Every section and key must be one this program reads.
  void check_unused(const std::set<std::string>& sections) const { ini_.check_all_read(sections); }

 private:
  config::IniFile ini_;
  std::string path_;
};

struct ShapeLine {
  std::string kind;
  std::vector<double> args;
  std::map<std::string, std::string> opts;
};

ShapeLine parse_shape(const Ini& ini, const std::string& sec, const std::string& key, const std::string& text) {
  ShapeLine s;
  std::istringstream in(text);
  std::string tok;
  in >> s.kind;
  if (s.kind.empty()) ini.bad(sec, key, "empty shape");
  while (in >> tok) {
    const auto eq = tok.find('=');
    if (eq != std::string::npos) {
      s.opts[tok.substr(0, eq)] = tok.substr(eq + 1);
    } else {
      s.args.push_back(ini.parse_number(sec, key, tok));
    }
  }
  return s;
}

struct SurfaceOpts {
  double height;
  Rgb color;
  Material material;
};

SurfaceOpts surface(const Ini& ini, const std::string& sec, const std::string& key, ShapeLine& s,
                    SurfaceOpts def, const std::set<std::string>& extra = {}) {
  for (const auto& [k, v] : s.opts) {
    if (k == "height") {
      def.height = ini.parse_number(sec, key, v);
      if (!(def.height > 0)) ini.bad(sec, key, "height must be positive");
    } else if (k == "color") {
      def.color = ini.color(sec, key, v);
    } else if (k == "material") {
      if (v == "normal") def.material = Material::Normal;
      else if (v == "glass") def.material = Material::Glass;
      else if (v == "dark") def.material = Material::Dark;
      else ini.bad(sec, key, "material must be normal, glass or dark, got '" + v + "'");
    } else if (!extra.count(k)) {
      ini.bad(sec, key, "unknown option '" + k + "='");
    }
  }
  return def;
}

void need_args(const Ini& ini, const std::string& sec, const std::string& key, const ShapeLine& s,
               std::size_t n, const std::string& usage) {
  if (s.args.size() != n) ini.bad(sec, key, "'" + s.kind + "' takes " + usage);
}

/// Seed of generated geometry: the ini's [world] seed and the key's name.
std::uint64_t layout_seed(std::uint64_t world_seed, const std::string& key) {
  std::uint64_t h = 1469598103934665603ull ^ (world_seed * 0x9E3779B97F4A7C15ull);
  for (const char c : key) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

/// `rooms x0 y0 x1 y1 depth width [door=] [door_at=] [closed=] [furniture=]`:
/// a row of equal rooms to the left of the corridor wall line (x0, y0) ->
/// (x1, y1), each `depth` deep and about `width` wide (the row is split into
/// equal rooms), with a doorway `door` wide centred at `door_at` (a fraction
/// of the room's width) in the corridor wall. A fraction `closed` of the
/// doors (drawn from the seed) is shut, and each room gets `furniture`
/// boxes at seeded places: look-alike rooms, as in a hospital ward.
void add_rooms(const Ini& ini, const std::string& sec, const std::string& key, ShapeLine& s, SurfaceOpts def,
               std::uint64_t seed, World& w) {
  need_args(ini, sec, key, s, 6, "x0 y0 x1 y1 depth width [door=m] [door_at=fraction] [closed=fraction] [furniture=n]");
  double door = 1.0, door_at = 0.5, closed = 0.0;
  int furniture = 0;
  for (auto it = s.opts.begin(); it != s.opts.end();) {
    const auto& [k, v] = *it;
    if (k == "door") door = ini.parse_number(sec, key, v);
    else if (k == "door_at") door_at = ini.parse_number(sec, key, v);
    else if (k == "closed") closed = ini.parse_number(sec, key, v);
    else if (k == "furniture") {
      const double f = ini.parse_number(sec, key, v);
      if (f != std::floor(f) || f < 0 || f > 20) ini.bad(sec, key, "furniture must be a whole number 0..20");
      furniture = static_cast<int>(f);
    } else {
      ++it;
      continue;
    }
    it = s.opts.erase(it);
  }
  const SurfaceOpts o = surface(ini, sec, key, s, def);
  const V2 a{s.args[0], s.args[1]}, b{s.args[2], s.args[3]};
  const double depth = s.args[4], nominal = s.args[5], len = norm(b - a);
  if (!(len > 0)) ini.bad(sec, key, "the wall line has zero length");
  if (!(depth > 0 && nominal > 0)) ini.bad(sec, key, "depth and width must be positive");
  const int count = std::max(1, static_cast<int>(std::lround(len / nominal)));
  const double width = len / count;
  if (!(door > 0 && door < width - 0.2)) ini.bad(sec, key, "door must be positive and leave 0.1 m of wall each side");
  if (!(door_at * width - door / 2 >= 0.1 && door_at * width + door / 2 <= width - 0.1))
    ini.bad(sec, key, "door_at puts the doorway outside the room's wall");
  if (!(closed >= 0 && closed <= 1)) ini.bad(sec, key, "closed must be in [0, 1]");
  const V2 u = (1.0 / len) * (b - a), n{-u.y, u.x};  // along the corridor; into the rooms
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  auto wall = [&](V2 p, V2 q, Rgb c) { w.walls.push_back({p, q, o.height, c, o.material}); };
  const Rgb door_color{120, 90, 60};
  for (int k = 0; k < count; ++k) {
    const double s0 = k * width, g0 = s0 + door_at * width - door / 2, g1 = g0 + door;
    wall(a + s0 * u, a + g0 * u, o.color);
    wall(a + g1 * u, a + (s0 + width) * u, o.color);
    if (U(rng) < closed) wall(a + g0 * u, a + g1 * u, door_color);
    wall(a + s0 * u, a + s0 * u + depth * n, o.color);  // partition (the first closes the row)
    for (int f = 0; f < furniture; ++f) {
      Box bx;
      bx.size = {0.4 + 1.4 * U(rng), 0.4 + 0.8 * U(rng)};
      bx.yaw = std::atan2(u.y, u.x) + (U(rng) < 0.5 ? 0.0 : M_PI / 2) + 0.3 * (U(rng) - 0.5);
      bx.height = 0.5 + 0.8 * U(rng);
      bx.color = {static_cast<std::uint8_t>(60 + 150 * U(rng)), static_cast<std::uint8_t>(60 + 150 * U(rng)),
                  static_cast<std::uint8_t>(60 + 150 * U(rng))};
      // Keep clear of the walls (the half-diagonal) and of the doorway's first metre.
      const double r = 0.5 * std::hypot(bx.size.x, bx.size.y) + 0.05;
      const double along0 = s0 + r, along1 = s0 + width - r, deep0 = std::max(r, 1.0 + r * 0.5), deep1 = depth - r;
      const double ua = U(rng), ub = U(rng);
      if (along1 <= along0 || deep1 <= deep0) continue;
      bx.center = a + (along0 + ua * (along1 - along0)) * u + (deep0 + ub * (deep1 - deep0)) * n;
      w.boxes.push_back(bx);
    }
  }
  wall(b, b + depth * n, o.color);             // the last partition
  wall(a + depth * n, b + depth * n, o.color); // back wall
}

void read_walls(Ini& ini, World& w, SurfaceOpts def, std::uint64_t seed) {
  const std::string sec = "walls";
  for (const auto& key : ini.keys(sec)) {
    ShapeLine s = parse_shape(ini, sec, key, ini.str(sec, key, ""));
    if (s.kind == "rooms") {
      add_rooms(ini, sec, key, s, def, layout_seed(seed, key), w);
      continue;
    }
    const SurfaceOpts o = surface(ini, sec, key, s, def);
    std::vector<V2> pts;
    bool closed = false;
    if (s.kind == "segment") {
      need_args(ini, sec, key, s, 4, "x0 y0 x1 y1");
    } else if (s.kind == "rectangle") {
      need_args(ini, sec, key, s, 4, "xmin ymin xmax ymax");
      s.args = {s.args[0], s.args[1], s.args[2], s.args[1], s.args[2], s.args[3], s.args[0], s.args[3]};
      closed = true;
    } else if (s.kind == "polyline" || s.kind == "polygon") {
      closed = s.kind == "polygon";
      if (s.args.size() % 2 != 0 || s.args.size() < (closed ? 6u : 4u))
        ini.bad(sec, key, "'" + s.kind + "' takes x y pairs (at least " + (closed ? "3" : "2") + " points)");
    } else {
      ini.bad(sec, key, "unknown wall kind '" + s.kind + "' (segment, polyline, polygon, rectangle, rooms)");
    }
    for (std::size_t i = 0; i + 1 < s.args.size(); i += 2) pts.push_back({s.args[i], s.args[i + 1]});
    if (closed) pts.push_back(pts.front());
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      if (norm(pts[i + 1] - pts[i]) < 1e-9) ini.bad(sec, key, "zero-length wall segment");
      w.walls.push_back({pts[i], pts[i + 1], o.height, o.color, o.material});
    }
  }
}

void read_obstacles(Ini& ini, World& w) {
  const std::string sec = "obstacles";
  for (const auto& key : ini.keys(sec)) {
    ShapeLine s = parse_shape(ini, sec, key, ini.str(sec, key, ""));
    if (s.kind == "box") {
      if (s.args.size() != 4 && s.args.size() != 5) ini.bad(sec, key, "'box' takes cx cy size_x size_y [yaw_deg]");
      const SurfaceOpts o = surface(ini, sec, key, s, {0.8, {140, 100, 60}, Material::Normal});
      Box b;
      b.center = {s.args[0], s.args[1]};
      b.size = {s.args[2], s.args[3]};
      if (!(b.size.x > 0 && b.size.y > 0)) ini.bad(sec, key, "box sizes must be positive");
      b.yaw = s.args.size() == 5 ? s.args[4] * M_PI / 180 : 0.0;
      b.height = o.height;
      b.color = o.color;
      b.material = o.material;
      w.boxes.push_back(b);
    } else if (s.kind == "cylinder") {
      need_args(ini, sec, key, s, 3, "cx cy radius");
      const SurfaceOpts o = surface(ini, sec, key, s, {0.8, {60, 120, 160}, Material::Normal});
      if (!(s.args[2] > 0)) ini.bad(sec, key, "radius must be positive");
      w.cylinders.push_back({{s.args[0], s.args[1]}, s.args[2], o.height, o.color, o.material});
    } else {
      ini.bad(sec, key, "unknown obstacle kind '" + s.kind + "' (box, cylinder)");
    }
  }
}

void read_ramps(Ini& ini, World& w) {
  const std::string sec = "ramps";
  for (const auto& key : ini.keys(sec)) {
    ShapeLine s = parse_shape(ini, sec, key, ini.str(sec, key, ""));
    if (s.kind != "ramp") ini.bad(sec, key, "unknown ramp kind '" + s.kind + "' (ramp)");
    need_args(ini, sec, key, s, 6, "cx cy length width yaw_deg rise [flat=m] [color=R,G,B]");
    Ramp r;
    r.center = {s.args[0], s.args[1]};
    r.length = s.args[2];
    r.width = s.args[3];
    r.yaw = s.args[4] * M_PI / 180;
    r.rise = s.args[5];
    r.flat = 0;
    for (const auto& [k, v] : s.opts) {
      if (k == "flat") r.flat = ini.parse_number(sec, key, v);
      else if (k == "color") r.side_color = ini.color(sec, key, v);
      else ini.bad(sec, key, "unknown option '" + k + "='");
    }
    if (!(r.length > 0 && r.width > 0)) ini.bad(sec, key, "length and width must be positive");
    if (!(r.rise > 0 && r.rise < 1.0)) ini.bad(sec, key, "rise must be in (0, 1) m");
    if (!(r.flat >= 0 && r.flat < r.length)) ini.bad(sec, key, "flat must be in [0, length)");
    w.ramps.push_back(r);
  }
}

void read_clock(Ini& ini, const std::string& sec, ClockOptions& c) {
  c.rate = ini.positive(sec, "rate", c.rate);
  c.jitter = ini.non_negative(sec, "jitter", c.jitter);
  if (c.jitter > 0.25 / c.rate) ini.bad(sec, "jitter", "must be under a quarter of the sample period");
  c.start_delay = ini.non_negative(sec, "start_delay", c.start_delay);
  c.end_early = ini.non_negative(sec, "end_early", c.end_early);
}

std::string resolve(const std::string& ini_path, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(ini_path).parent_path() / p).lexically_normal().string();
}

void read_floor(Ini& ini, Scenario& sc) {
  World& w = sc.world;
  FloorStyle& f = w.floor;
  f.seed = ini.has("floor", "seed") ? static_cast<std::uint64_t>(ini.integer("floor", "seed", 1)) : sc.seed;
  f.resolution = ini.positive("floor", "resolution", f.resolution);
  if (f.resolution > 0.05) ini.bad("floor", "resolution", "must be at most 0.05 m (features are a few cm)");
  f.tile_size = ini.positive("floor", "tile_size", f.tile_size);
  f.grout_width = ini.non_negative("floor", "grout_width", f.grout_width);
  f.tile_a = ini.color("floor", "tile_color_a", f.tile_a);
  f.tile_b = ini.color("floor", "tile_color_b", f.tile_b);
  f.grout = ini.color("floor", "grout_color", f.grout);
  f.tile_tint = ini.non_negative("floor", "tile_tint", f.tile_tint);
  f.noise_amplitude = ini.non_negative("floor", "noise_amplitude", f.noise_amplitude);
  f.noise_scale = ini.positive("floor", "noise_scale", f.noise_scale);
  f.patches_per_m2 = ini.integer("floor", "patches_per_m2", f.patches_per_m2);
  f.patch_min = ini.positive("floor", "patch_min", f.patch_min);
  f.patch_max = ini.positive("floor", "patch_max", f.patch_max);
  if (f.patch_max < f.patch_min) ini.bad("floor", "patch_max", "must not be below patch_min");
  w.compute_bounds();
  const double texels = (w.hi.x - w.lo.x) / f.resolution * (w.hi.y - w.lo.y) / f.resolution;
  if (texels > 1.5e8) ini.bad("floor", "resolution", "the floor raster would exceed 150 Mtexels; use a coarser one");
}

void read_robot(Ini& ini, Scenario& sc) {
  RobotOptions& r = sc.robot;
  r.meters_per_tick = ini.positive("robot", "meters_per_tick", r.meters_per_tick);
  r.track_width = ini.positive("robot", "track_width", r.track_width);
  r.wheelbase = ini.positive("robot", "wheelbase", r.wheelbase);
  r.lidar_x = ini.num("robot", "lidar_x", r.lidar_x);
  r.lidar_y = ini.num("robot", "lidar_y", r.lidar_y);
  r.lidar_z = ini.positive("robot", "lidar_z", r.lidar_z);
  auto& k = r.kinect;
  k.x = ini.num("robot", "kinect_x", k.x);
  k.y = ini.num("robot", "kinect_y", k.y);
  k.z = ini.positive("robot", "kinect_z", k.z);
  k.roll = ini.num("robot", "kinect_roll", k.roll);
  k.pitch = ini.num("robot", "kinect_pitch", k.pitch);
  k.yaw = ini.num("robot", "kinect_yaw", k.yaw);
}

void read_waypoints(Ini& ini, MotionOptions& m) {
  m.mode = MotionOptions::Mode::Waypoints;
  const auto wp = ini.numbers("motion", "waypoints", ini.str("motion", "waypoints", ""));
  if (wp.size() < 4 || wp.size() % 2) ini.bad("motion", "waypoints", "expected at least two 'x y' pairs");
  for (std::size_t i = 0; i + 1 < wp.size(); i += 2) m.waypoints.push_back({wp[i], wp[i + 1]});
  m.closed = ini.boolean("motion", "closed", m.closed);
  m.laps = ini.integer("motion", "laps", m.laps);
  if (m.laps < 1) ini.bad("motion", "laps", "must be at least 1");
  const std::string tp = ini.str("motion", "teleport", "");
  if (!tp.empty()) {
    const auto v = ini.numbers("motion", "teleport", tp);
    if (v.empty() || v.size() % 4) ini.bad("motion", "teleport", "expected groups of 'waypoint x y yaw_deg'");
    const std::size_t reached = (wp.size() / 2 - 1 + (m.closed ? 1 : 0)) * static_cast<std::size_t>(m.laps);
    for (std::size_t i = 0; i < v.size(); i += 4) {
      if (v[i] < 1 || v[i] != std::floor(v[i]) || v[i] > static_cast<double>(reached))
        ini.bad("motion", "teleport", "waypoint " + std::to_string(v[i]) + " is not one of 1.." + std::to_string(reached));
      m.teleports.push_back({static_cast<int>(v[i]), {v[i + 1], v[i + 2]}, v[i + 3] * M_PI / 180});
    }
  }
}

void read_motion(Ini& ini, Scenario& sc, const std::string& ini_path) {
  MotionOptions& m = sc.motion;
  const std::string mode = ini.str("motion", "mode", "waypoints");
  if (mode == "waypoints") {
    read_waypoints(ini, m);
  } else if (mode == "replay") {
    m.mode = MotionOptions::Mode::Replay;
    m.replay_encoders = resolve(ini_path, ini.str("motion", "encoders", ""));
    m.replay_imu = resolve(ini_path, ini.str("motion", "imu", ""));
    if (m.replay_encoders.empty()) ini.bad("motion", "encoders", "replay needs an Encoders<N>.npz path");
    m.replay_start = {ini.num("motion", "start_x", 0), ini.num("motion", "start_y", 0)};
  } else {
    ini.bad("motion", "mode", "expected waypoints or replay, got '" + mode + "'");
  }
  m.start_yaw = ini.has("motion", "start_yaw_deg") ? ini.num("motion", "start_yaw_deg", 0) * M_PI / 180
                                                    : std::numeric_limits<double>::quiet_NaN();
  if (m.mode == MotionOptions::Mode::Replay && std::isnan(m.start_yaw)) m.start_yaw = 0;
  m.max_speed = ini.positive("motion", "max_speed", m.max_speed);
  m.max_yaw_rate = ini.positive("motion", "max_yaw_rate", m.max_yaw_rate);
  m.max_accel = ini.positive("motion", "max_accel", m.max_accel);
  m.max_yaw_accel = ini.positive("motion", "max_yaw_accel", m.max_yaw_accel);
  m.corner_speed = ini.positive("motion", "corner_speed", m.corner_speed);
  m.waypoint_tolerance = ini.positive("motion", "waypoint_tolerance", m.waypoint_tolerance);
  m.start_pause = ini.non_negative("motion", "start_pause", m.start_pause);
  m.end_pause = ini.non_negative("motion", "end_pause", m.end_pause);
}

void read_sensors(Ini& ini, Scenario& sc) {
  EncoderOptions& e = sc.encoders;
  read_clock(ini, "encoders", e.clock);
  const std::string scale = ini.str("encoders", "scale", "");
  if (!scale.empty()) {
    const auto v = ini.numbers("encoders", "scale", scale);
    if (v.size() != 4) ini.bad("encoders", "scale", "expected four factors FR FL RR RL");
    for (int i = 0; i < 4; ++i) {
      if (!(v[i] > 0.5 && v[i] < 1.5)) ini.bad("encoders", "scale", "factors must be in (0.5, 1.5)");
      e.scale[i] = v[i];
    }
  }
  e.scale_std = ini.non_negative("encoders", "scale_std", e.scale_std);
  e.slip_std = ini.non_negative("encoders", "slip_std", e.slip_std);

  ImuOptions& im = sc.imu;
  read_clock(ini, "imu", im.clock);
  im.gyro_noise = ini.non_negative("imu", "gyro_noise", im.gyro_noise);
  im.gyro_bias = ini.non_negative("imu", "gyro_bias", im.gyro_bias);
  im.gyro_bias_walk = ini.non_negative("imu", "gyro_bias_walk", im.gyro_bias_walk);
  im.accel_noise = ini.non_negative("imu", "accel_noise", im.accel_noise);
  im.accel_bias = ini.non_negative("imu", "accel_bias", im.accel_bias);

  LidarOptions& l = sc.lidar;
  read_clock(ini, "lidar", l.clock);
  l.range_min = ini.positive("lidar", "range_min", l.range_min);
  l.range_max = ini.positive("lidar", "range_max", l.range_max);
  if (l.range_max <= l.range_min) ini.bad("lidar", "range_max", "must exceed range_min");
  l.range_noise = ini.non_negative("lidar", "range_noise", l.range_noise);
  l.dropout = ini.probability("lidar", "dropout", l.dropout);
  l.dark_dropout = ini.probability("lidar", "dark_dropout", l.dark_dropout);
  l.beams = ini.integer("lidar", "beams", l.beams);
  if (l.beams < 2 || l.beams > 10000) ini.bad("lidar", "beams", "must be in 2..10000");
  const double fov = ini.num("lidar", "fov_deg", 270.0);
  if (!(fov > 0 && fov <= 360)) ini.bad("lidar", "fov_deg", "must be in (0, 360]");
  l.increment = fov * M_PI / 180 / (l.beams - 1);
  l.angle_min = ini.has("lidar", "first_deg") ? ini.num("lidar", "first_deg", 0) * M_PI / 180 : -0.5 * fov * M_PI / 180;
}

void read_output_and_kinect(Ini& ini, Scenario& sc) {
  const LidarOptions& l = sc.lidar;
  OutputOptions& out = sc.output;
  const std::string format = ini.str("output", "format", "ece276a");
  if (format == "ece276a") out.format = OutputOptions::Format::Ece276a;
  else if (format == "carmen") out.format = OutputOptions::Format::Carmen;
  else ini.bad("output", "format", "expected ece276a or carmen, got '" + format + "'");
  out.carmen_imu = ini.boolean("output", "carmen_imu", out.carmen_imu);
  if (out.format == OutputOptions::Format::Ece276a &&
      (l.beams != 1081 || std::abs(l.increment - 0.25 * M_PI / 180) > 1e-9 || std::abs(l.angle_min + 135 * M_PI / 180) > 1e-9))
    ini.bad("lidar", "beams", "the ECE276A format has the Hokuyo's 1081 beams over 270 deg; other layouts need [output] format = carmen");

  KinectOptions& kn = sc.kinect;
  kn.enabled = ini.boolean("kinect", "enabled", kn.enabled);
  read_clock(ini, "kinect", kn.clock);
  kn.rgb_offset = ini.num("kinect", "rgb_offset", kn.rgb_offset);
  if (std::abs(kn.rgb_offset) >= 0.05) ini.bad("kinect", "rgb_offset", "must be under 0.05 s so frames pair up");
  kn.min_depth = ini.positive("kinect", "min_depth", kn.min_depth);
  kn.max_depth = ini.positive("kinect", "max_depth", kn.max_depth);
  if (kn.min_depth < 0.32) ini.bad("kinect", "min_depth", "must be at least 0.32 m (disparity would go negative)");
  if (kn.max_depth <= kn.min_depth || kn.max_depth > 10) ini.bad("kinect", "max_depth", "must be in (min_depth, 10] m");
  kn.disparity_noise = ini.non_negative("kinect", "disparity_noise", kn.disparity_noise);
  kn.max_frames = ini.integer("kinect", "max_frames", kn.max_frames);
  if (kn.max_frames < 0) ini.bad("kinect", "max_frames", "must not be negative");
  if (sc.output.format == OutputOptions::Format::Carmen && kn.enabled)
    ini.bad("kinect", "enabled", "CARMEN logs hold no camera: set it false with [output] format = carmen");
}

}  // namespace

Scenario load_scenario(const std::string& ini_path, long long seed_override, const std::vector<std::string>& overrides) {
  Ini ini(ini_path, overrides);
  Scenario sc;
  sc.ini_path = ini_path;
  sc.name = ini.str("world", "name", fs::path(ini_path).stem().string());
  const int seed = ini.integer("world", "seed", 1);
  if (seed < 0) ini.bad("world", "seed", "must not be negative");
  sc.seed = seed_override >= 0 ? static_cast<std::uint64_t>(seed_override) : static_cast<std::uint64_t>(seed);
  sc.dataset = ini.integer("world", "dataset", 20);
  if (sc.dataset < 0) ini.bad("world", "dataset", "must not be negative");
  sc.start_time = ini.positive("world", "start_time", sc.start_time);
  World& w = sc.world;
  w.margin = ini.non_negative("world", "margin", w.margin);
  w.occupancy_resolution = ini.positive("world", "occupancy_resolution", w.occupancy_resolution);
  SurfaceOpts wall_def{ini.positive("world", "wall_height", 2.5), ini.color("world", "wall_color", Rgb{205, 200, 190}),
                       Material::Normal};
  read_walls(ini, w, wall_def, static_cast<std::uint64_t>(seed));
  read_obstacles(ini, w);
  read_ramps(ini, w);
  if (w.walls.empty() && w.boxes.empty() && w.cylinders.empty()) io::fail(ini_path, "[walls]: the world has no walls or obstacles");

  read_floor(ini, sc);
  read_robot(ini, sc);
  read_motion(ini, sc, ini_path);
  read_sensors(ini, sc);
  read_output_and_kinect(ini, sc);
  ini.check_unused({"world", "walls", "obstacles", "ramps", "floor", "robot", "motion", "encoders", "imu", "lidar",
                    "kinect", "output"});
  return sc;
}

}  // namespace slam::sim
