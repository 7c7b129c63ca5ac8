#pragma once
// The hopper's state and the pieces of physics shared by every engine: slope
// geometry, the initial state, the leg spring and the actuator pair (docs/definition.md §2).
// Engines differ only in integration, contact and friction; everything here is
// computed once, by this code, from the state each engine reports.
#include <cmath>
#include <numbers>

#include "hopslope/params.hpp"
#include "hopslope/vec.hpp"

namespace hopslope {

constexpr double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }

enum class ContactPhase { flight, stance };

// Positions and velocities of the two centres of mass (SI units).
struct HopperState {
  Vec2 body_pos_m = Vec2::Zero();
  Vec2 body_vel_m_s = Vec2::Zero();
  Vec2 foot_pos_m = Vec2::Zero();
  Vec2 foot_vel_m_s = Vec2::Zero();
};

// What every engine reports and the compensator sees (docs/definition.md §5): no engine details.
struct Observation {
  double time_s = 0.0;
  HopperState state;
  ContactPhase phase = ContactPhase::flight;  // the contact flag; the hop cycle (hop_cycle.hpp) reads phases from it
};

// The slope plane through the origin, rising at phi toward +x.
struct Slope {
  double phi_rad = 0.0;
  Vec2 normal = Vec2::Zero();   // n = (-sin phi, cos phi)
  Vec2 tangent = Vec2::Zero();  // t = ( cos phi, sin phi), uphill

  static Slope from_degrees(double slope_deg) {
    const double phi = deg_to_rad(slope_deg);
    return {phi, Vec2{-std::sin(phi), std::cos(phi)}, Vec2{std::cos(phi), std::sin(phi)}};
  }
  // Signed distance of a point from the surface, along n.
  double height(const Vec2& p) const { return normal.dot(p); }
  // Clearance of a sphere of radius r centred at p: c = n·p − r.
  double clearance(const Vec2& p, double radius_m) const { return height(p) - radius_m; }
};

// The actuator command: +force_on_body_N on the body and its opposite on the foot
// (one internal force pair, docs/definition.md §2).
struct Actuation {
  Vec2 force_on_body_N = Vec2::Zero();
};

// Spring plus actuator: the only non-gravity, non-contact forces. Handed to every
// engine as external forces.
struct InternalForces {
  Vec2 on_body_N = Vec2::Zero();
  Vec2 on_foot_N = Vec2::Zero();
};

// Paper eqs. (2)–(3): spring force on the body −k(|d|−d0)·d̂, the opposite on the foot,
// plus the actuator pair. d = r_b − r_f.
inline InternalForces internal_forces(const HopperDef& h, const HopperState& s, const Actuation& a) {
  const Vec2 d = s.body_pos_m - s.foot_pos_m;
  const double len = d.norm();
  Vec2 spring_on_body = Vec2::Zero();
  if (len > 0.0) spring_on_body = (-h.spring_k_N_per_m * (len - h.rest_length_m) / len) * d;
  return {spring_on_body + a.force_on_body_N, -spring_on_body - a.force_on_body_N};
}

// Leg angle alpha = atan2(d_x, d_z): from the world vertical, + when the body is uphill.
inline double leg_angle_rad(const HopperState& s) {
  const Vec2 d = s.body_pos_m - s.foot_pos_m;
  return std::atan2(x_of(d), z_of(d));
}

// Unit vector across the leg in the direction of growing alpha: d/dalpha of d̂.
inline Vec2 leg_normal(const Vec2& d) {
  const double len = d.norm();
  return Vec2{z_of(d), -x_of(d)} / len;
}

inline double reduced_mass_kg(const HopperDef& h) {
  return h.body_mass_kg * h.foot_mass_kg / (h.body_mass_kg + h.foot_mass_kg);
}

inline Vec2 com_pos(const HopperDef& h, const HopperState& s) {
  const double m = h.body_mass_kg + h.foot_mass_kg;
  return (h.body_mass_kg * s.body_pos_m + h.foot_mass_kg * s.foot_pos_m) / m;
}
inline Vec2 com_vel(const HopperDef& h, const HopperState& s) {
  const double m = h.body_mass_kg + h.foot_mass_kg;
  return (h.body_mass_kg * s.body_vel_m_s + h.foot_mass_kg * s.foot_vel_m_s) / m;
}

// Angular momentum about the centre of mass, positive in the direction of growing alpha.
// For two point masses it is mu·(d × ḋ), mu the reduced mass.
inline double angular_momentum_com(const HopperDef& h, const HopperState& s) {
  const Vec2 d = s.body_pos_m - s.foot_pos_m;
  const Vec2 dd = s.body_vel_m_s - s.foot_vel_m_s;
  return reduced_mass_kg(h) * cross(d, dd);
}

// Leg spin rate alpha-dot.
inline double leg_rate_rad_s(const HopperState& s) {
  const Vec2 d = s.body_pos_m - s.foot_pos_m;
  const Vec2 dd = s.body_vel_m_s - s.foot_vel_m_s;
  return cross(d, dd) / d.dot(d);
}

// Mechanical energy: kinetic + gravitational (z = 0 datum) + spring.
inline double mechanical_energy_J(const HopperDef& h, double g, const HopperState& s) {
  const Vec2 d = s.body_pos_m - s.foot_pos_m;
  const double stretch = d.norm() - h.rest_length_m;
  return 0.5 * h.body_mass_kg * s.body_vel_m_s.dot(s.body_vel_m_s) +
         0.5 * h.foot_mass_kg * s.foot_vel_m_s.dot(s.foot_vel_m_s) +
         g * (h.body_mass_kg * z_of(s.body_pos_m) + h.foot_mass_kg * z_of(s.foot_pos_m)) +
         0.5 * h.spring_k_N_per_m * stretch * stretch;
}

// docs/definition.md §4 initial state: at rest; foot centre drop_height_m vertically above the surface
// point beneath it; body at the rest length along the initial leg direction alpha0.
inline HopperState initial_state(const Scenario& sc) {
  const double phi = deg_to_rad(sc.ground.slope_deg);
  const double a0 = deg_to_rad(sc.initial.tilt_deg);
  HopperState s{};
  s.foot_pos_m = Vec2{sc.initial.foot_x_m, sc.initial.foot_x_m * std::tan(phi) + sc.initial.drop_height_m};
  s.body_pos_m = s.foot_pos_m + (sc.hopper.rest_length_m + sc.initial.leg_stretch_m) * Vec2{std::sin(a0), std::cos(a0)};
  return s;
}

}  // namespace hopslope
