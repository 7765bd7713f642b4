#pragma once
#include <cmath>
#include <cstdint>

namespace slam::sim {

/// Tiny value types for the hot ray-casting loops (no allocation, no MRPT).
struct V2 {
  double x = 0, y = 0;
};
struct V3 {
  double x = 0, y = 0, z = 0;
};
inline V2 operator+(V2 a, V2 b) { return {a.x + b.x, a.y + b.y}; }
inline V2 operator-(V2 a, V2 b) { return {a.x - b.x, a.y - b.y}; }
inline V2 operator*(double s, V2 a) { return {s * a.x, s * a.y}; }
inline double dot(V2 a, V2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(V2 a, V2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(V2 a) { return std::hypot(a.x, a.y); }
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

/// How a surface treats the sensors. Glass is invisible to the lidar and the
/// Kinect (both are infrared: beams pass through) but is occupied in the map.
/// Dark surfaces swallow lidar beams with a configurable probability.
enum class Material { Normal, Glass, Dark };

/// A rigid transform as a row-major rotation and a translation: fast to apply.
struct Rigid {
  double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  V3 t;
  V3 rotate(V3 v) const {
    return {r[0] * v.x + r[1] * v.y + r[2] * v.z, r[3] * v.x + r[4] * v.y + r[5] * v.z,
            r[6] * v.x + r[7] * v.y + r[8] * v.z};
  }
  V3 apply(V3 v) const { return rotate(v) + t; }
};

}  // namespace slam::sim
