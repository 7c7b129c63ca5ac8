#pragma once
// The hopper's state and the pieces of physics shared by every engine: slope
// geometry, the initial state, the leg spring and the actuator pair (docs/definition.md §2).
// Engines differ only in integration, contact and friction; everything here is
// computed once, by this code, from the state each engine reports.
#include <cmath>
#include <numbers>

#include "hopslope/atan2.hpp"
#include "hopslope/params.hpp"
#include "hopslope/vec.hpp"

namespace hopslope {

constexpr double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }

enum class ContactPhase { flight, stance };

// Positions and velocities of the two centres of mass (SI units), in space: x, y
// horizontal (y = 0 is the sagittal plane of the planar scenarios), z up.
struct HopperState {
  Vec3 body_pos_m = Vec3::Zero();
  Vec3 body_vel_m_s = Vec3::Zero();
  Vec3 foot_pos_m = Vec3::Zero();
  Vec3 foot_vel_m_s = Vec3::Zero();
};

// What every engine reports and the compensator sees (docs/definition.md §5): no engine details.
struct Observation {
  double time_s = 0.0;
  HopperState state;
  ContactPhase phase = ContactPhase::flight;  // the contact flag; the hop cycle (hop_cycle.hpp) reads phases from it
};

// The slope plane through the origin, rising at phi along the horizontal heading h of its
// fall line (h = 0: toward +x, the planar scenarios' slope).
//   n  = (−sin phi cos h, −sin phi sin h, cos phi)   the normal
//   t  = ( cos phi cos h,  cos phi sin h, sin phi)   the fall line, uphill
//   t2 = (−sin h, cos h, 0)                          across, horizontal, left of uphill
// At h = 0 the y components are ±0, so every dot product with a vector of y = 0 gives the
// bits of the sagittal-plane expression (x·n_x + z·n_z).
struct Slope {
  double phi_rad = 0.0;
  double heading_rad = 0.0;
  Vec3 normal = Vec3::Zero();
  Vec3 tangent = Vec3::Zero();  // uphill along the fall line
  Vec3 across = Vec3::Zero();

  static Slope from_degrees(double slope_deg, double heading_deg = 0.0) {
    const double phi = deg_to_rad(slope_deg);
    const double h = deg_to_rad(heading_deg);
    const double sp = std::sin(phi), cp = std::cos(phi), sh = std::sin(h), ch = std::cos(h);
    return {phi, h, Vec3{-sp * ch, -sp * sh, cp}, Vec3{cp * ch, cp * sh, sp}, Vec3{-sh, ch, 0.0}};
  }
  bool planar() const { return heading_rad == 0.0; }
  // Signed distance of a point from the surface, along n.
  double height(const Vec3& p) const { return normal.dot(p); }
  // Clearance of a sphere of radius r centred at p: c = n·p − r.
  double clearance(const Vec3& p, double radius_m) const { return height(p) - radius_m; }
  // A horizontal vector's components along the fall line's heading (cos h, sin h, 0) and
  // across it (−sin h, cos h, 0): at h = 0 exactly x and y.
  double along_h(const Vec3& v) const {
    return planar() ? x_of(v) : x_of(v) * std::cos(heading_rad) + y_of(v) * std::sin(heading_rad);
  }
  double across_h(const Vec3& v) const {
    return planar() ? y_of(v) : -x_of(v) * std::sin(heading_rad) + y_of(v) * std::cos(heading_rad);
  }
  // The horizontal vector with those components.
  Vec3 from_h(double a, double c, double z) const {
    if (planar()) return Vec3{a, c, z};
    const double ch = std::cos(heading_rad), sh = std::sin(heading_rad);
    return Vec3{a * ch - c * sh, a * sh + c * ch, z};
  }
};

// The actuator command: +force_on_body_N on the body and its opposite on the foot
// (one internal force pair, docs/definition.md §2).
struct Actuation {
  Vec3 force_on_body_N = Vec3::Zero();
};

// Spring plus actuator: the only non-gravity, non-contact forces. Handed to every
// engine as external forces.
struct InternalForces {
  Vec3 on_body_N = Vec3::Zero();
  Vec3 on_foot_N = Vec3::Zero();
};

// Paper eqs. (2)–(3): spring force on the body −k(|d|−d0)·d̂, the opposite on the foot,
// plus the actuator pair. d = r_b − r_f.
inline InternalForces internal_forces(const HopperDef& h, const HopperState& s, const Actuation& a) {
  const Vec3 d = s.body_pos_m - s.foot_pos_m;
  const double len = d.norm();  // sqrt((dx² + dy²) + dz²): with dy = 0 the planar bits
  Vec3 spring_on_body = Vec3::Zero();
  if (len > 0.0) spring_on_body = (-h.spring_k_N_per_m * (len - h.rest_length_m) / len) * d;
  return {spring_on_body + a.force_on_body_N, -spring_on_body - a.force_on_body_N};
}

// Leg angle alpha = atan2(d_x, d_z): from the world vertical, + when the body is uphill —
// in the x–z plane (the planar scenarios' leg angle; in space, that of the leg's x–z part).
inline double leg_angle_rad(const HopperState& s) {
  const Vec3 d = s.body_pos_m - s.foot_pos_m;
  return atan2_dd(x_of(d), z_of(d));
}

// Unit vector across the leg in the direction of growing alpha: d/dalpha of d̂.
inline Vec2 leg_normal(const Vec2& d) {
  const double len = d.norm();
  return Vec2{z_of(d), -x_of(d)} / len;
}

inline double reduced_mass_kg(const HopperDef& h) {
  return h.body_mass_kg * h.foot_mass_kg / (h.body_mass_kg + h.foot_mass_kg);
}

inline Vec3 com_pos(const HopperDef& h, const HopperState& s) {
  const double m = h.body_mass_kg + h.foot_mass_kg;
  return (h.body_mass_kg * s.body_pos_m + h.foot_mass_kg * s.foot_pos_m) / m;
}
inline Vec3 com_vel(const HopperDef& h, const HopperState& s) {
  const double m = h.body_mass_kg + h.foot_mass_kg;
  return (h.body_mass_kg * s.body_vel_m_s + h.foot_mass_kg * s.foot_vel_m_s) / m;
}

// Angular momentum about the centre of mass in the x–z plane, positive in the direction of
// growing alpha. For two point masses it is mu·(d × ḋ), mu the reduced mass.
inline double angular_momentum_com(const HopperDef& h, const HopperState& s) {
  const Vec3 d = s.body_pos_m - s.foot_pos_m;
  const Vec3 dd = s.body_vel_m_s - s.foot_vel_m_s;
  return reduced_mass_kg(h) * cross_xz(d, dd);
}

// Leg spin rate alpha-dot (x–z plane).
inline double leg_rate_rad_s(const HopperState& s) {
  const Vec3 d = s.body_pos_m - s.foot_pos_m;
  const Vec3 dd = s.body_vel_m_s - s.foot_vel_m_s;
  return cross_xz(d, dd) / d.dot(d);
}

// Mechanical energy: kinetic + gravitational (z = 0 datum) + spring.
inline double mechanical_energy_J(const HopperDef& h, double g, const HopperState& s) {
  const Vec3 d = s.body_pos_m - s.foot_pos_m;
  const double stretch = d.norm() - h.rest_length_m;
  return 0.5 * h.body_mass_kg * s.body_vel_m_s.dot(s.body_vel_m_s) +
         0.5 * h.foot_mass_kg * s.foot_vel_m_s.dot(s.foot_vel_m_s) +
         g * (h.body_mass_kg * z_of(s.body_pos_m) + h.foot_mass_kg * z_of(s.foot_pos_m)) +
         0.5 * h.spring_k_N_per_m * stretch * stretch;
}

// docs/definition.md §4 initial state: at rest; foot centre drop_height_m vertically above the
// surface point beneath it, (foot_x_m, 0); body at rest length + leg_stretch_m along the
// initial leg direction (sin a0 cos az, sin a0 sin az, cos a0), a0 = tilt_deg,
// az = tilt_azimuth_deg. The surface height is tan(phi)·(x cos h + y sin h); at h = 0 and
// az = 0 these are the sagittal-plane operations on the same numbers (x·1 + 0·0 = x).
inline HopperState initial_state(const Scenario& sc) {
  const double phi = deg_to_rad(sc.ground.slope_deg);
  const double h = deg_to_rad(sc.ground.slope_heading_deg);
  const double a0 = deg_to_rad(sc.initial.tilt_deg);
  const double az = deg_to_rad(sc.initial.tilt_azimuth_deg);
  const double x = sc.initial.foot_x_m, y = 0.0;
  const double along = x * std::cos(h) + y * std::sin(h);
  HopperState s{};
  s.foot_pos_m = Vec3{x, y, along * std::tan(phi) + sc.initial.drop_height_m};
  const double sa = std::sin(a0);
  s.body_pos_m = s.foot_pos_m + (sc.hopper.rest_length_m + sc.initial.leg_stretch_m) *
                                    Vec3{sa * std::cos(az), sa * std::sin(az), std::cos(a0)};
  return s;
}

}  // namespace hopslope
