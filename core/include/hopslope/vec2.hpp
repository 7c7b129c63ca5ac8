#pragma once
// A 2-D vector in the sagittal (x–z) plane. x horizontal (uphill is +x), z up.
#include <cmath>

namespace hopslope {

struct Vec2 {
  double x = 0.0;
  double z = 0.0;

  constexpr Vec2& operator+=(Vec2 o) { x += o.x; z += o.z; return *this; }
  constexpr Vec2& operator-=(Vec2 o) { x -= o.x; z -= o.z; return *this; }
  constexpr Vec2& operator*=(double s) { x *= s; z *= s; return *this; }
  friend constexpr bool operator==(Vec2, Vec2) = default;
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.z + b.z}; }
constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.z - b.z}; }
constexpr Vec2 operator-(Vec2 a) { return {-a.x, -a.z}; }
constexpr Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.z}; }
constexpr Vec2 operator*(Vec2 a, double s) { return {s * a.x, s * a.z}; }
constexpr Vec2 operator/(Vec2 a, double s) { return {a.x / s, a.z / s}; }
constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.z * b.z; }
// Planar cross product, signed so that a positive value turns a vector from +z
// toward +x — the direction in which the leg angle alpha = atan2(d_x, d_z) grows.
constexpr double cross(Vec2 a, Vec2 b) { return a.z * b.x - a.x * b.z; }
inline double norm(Vec2 a) { return std::sqrt(dot(a, a)); }

}  // namespace hopslope
