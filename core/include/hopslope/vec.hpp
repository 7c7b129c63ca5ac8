#pragma once
// The vector types: Eigen's fixed-size vectors (no allocation, no hand-written arithmetic).
//
// Vec2 is a point or a vector in the sagittal (x–z) plane: index 0 is x, horizontal
// (uphill is +x), index 1 is z, up. Vec3 is one in space (the 3-D core, core3d.hpp):
// x, y horizontal (y = 0 is the sagittal plane), z up, read with Eigen's x(), y(), z(). x_of() and z_of() name the two components; Eigen's own
// y() is not used for z, so that no reader takes index 1 for a lateral axis.
//
// Bits: Eigen evaluates +, −, scalar × and ÷ element by element (SSE2 packets on x86-64
// give the same IEEE results as the scalar operations), a.dot(b) of a Vec2 as
// a[0]·b[0] + a[1]·b[1] in that order and a.norm() as sqrt(a.dot(a)); with
// -ffp-contract=off (no FMA; Eigen issues FMA instructions only when built with -mfma)
// the results are those of the scalar expressions they replaced, bit for bit
// (tests/determinism_test.cpp's golden hash).
//
// Eigen's default constructor leaves the elements uninitialised: every member of this type
// in a struct has a `= Vec2::Zero()` (`Vec3::Zero()`) default, and locals are initialised where declared.
#include <Eigen/Core>
#include <Eigen/Geometry>  // Vec3::cross

namespace hopslope {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

inline double x_of(const Vec2& v) { return v[0]; }
inline double z_of(const Vec2& v) { return v[1]; }
inline double& x_of(Vec2& v) { return v[0]; }
inline double& z_of(Vec2& v) { return v[1]; }
// The same names on a Vec3 (x = index 0, lateral y = 1, vertical z = 2), so that code of the
// sagittal plane reads the x and z of a state in space unchanged.
inline double x_of(const Vec3& v) { return v[0]; }
inline double y_of(const Vec3& v) { return v[1]; }
inline double z_of(const Vec3& v) { return v[2]; }
inline double& x_of(Vec3& v) { return v[0]; }
inline double& y_of(Vec3& v) { return v[1]; }
inline double& z_of(Vec3& v) { return v[2]; }
// A sagittal-plane vector in space, and a vector's sagittal part.
inline Vec3 xz_to_3d(const Vec2& v) { return Vec3{v[0], 0.0, v[1]}; }
inline Vec2 xz_of(const Vec3& v) { return Vec2{v[0], v[2]}; }

// Planar cross product, signed so that a positive value turns a vector from +z toward +x —
// the direction in which the leg angle alpha = atan2(d_x, d_z) grows.
inline double cross(const Vec2& a, const Vec2& b) { return z_of(a) * x_of(b) - x_of(a) * z_of(b); }
// cross() of the x–z parts of two vectors in space (y ignored): bit for bit
// cross(xz_of(a), xz_of(b)).
inline double cross_xz(const Vec3& a, const Vec3& b) { return z_of(a) * x_of(b) - x_of(a) * z_of(b); }

}  // namespace hopslope
