#pragma once
// The hopper's scene in Simbody, hopslope's side (C++20): the option table and the
// World (simbody_world.hpp, the Simbody system behind a plain interface) made from a
// model, shared by the adapter (simbody_engine.cpp) and its raw benchmark loop
// (simbody_raw_bench.cpp). Private to engines/simbody/. ENGINE.md documents every setting.
#include <cmath>
#include <memory>

#include "hopslope/rigid_engine.hpp"
#include "simbody_world.hpp"

namespace hopslope::simbody {

// use_kinetic_mu is fixed at 0: Simbody's friction has mu_static and mu_kinetic of their
// own (the row stays because the rigid-engine base reads it; 1 is refused by its bounds).
inline constexpr OptionSpec kOptions[] = {
    {"use_kinetic_mu", 0, 0, 0, OptionType::flag, "",
     "fixed 0: the Stribeck friction uses mu_static and mu_kinetic as given"},
    {"stiffness_Pa", 1e7, 0, 1e13, OptionType::number, "Pa",
     "Pa, Hertz modulus E of the sphere/slope pair: f = (4/3) E sqrt(R) x^1.5 (1 + 1.5 c xdot)", true},
    {"dissipation_s_per_m", 100, 0, 1e4, OptionType::number, "s/m",
     "s/m, Hunt-Crossley dissipation c (restitution about 1 - c v at small impact speed v)"},
    {"transition_velocity_m_s", 1e-3, 0, 1, OptionType::number, "m/s",
     "m/s, Stribeck transition velocity vt: friction reaches mu_static N at slip speed vt", true},
    {"viscous_friction_s_per_m", 0, 0, 1e3, OptionType::number, "s/m",
     "s/m, viscous friction coefficient mu_v: adds mu_v |v_slip| N"},
    {"max_step_s", 5e-6, 0, 1, OptionType::number, "s",
     "s, largest integrator step: each sample is ceil(dt_s / max_step_s) equal fixed steps, leg forces held", true},
};

// Integrator steps per sample: the fewest equal steps of at most max_step_s (1 at dt_s <= it).
inline int substeps_of(double dt_s, double max_step_s) {
  const double n = std::ceil(dt_s / max_step_s * (1.0 - 1e-12));
  return n < 1.0 ? 1 : n > 1e6 ? 1000000 : static_cast<int>(n);
}

inline std::unique_ptr<World> make_world(const Model& m, const EngineOptions& o) {
  WorldParams p;
  p.gravity_m_s2 = m.gravity_m_s2();
  p.dt_s = m.dt_s();
  for (int k = 0; k < 3; ++k) p.normal[k] = m.slope().normal[k];
  const HopperDef& h = m.hopper();
  p.mass_kg[World::kBody] = h.body_mass_kg;
  p.mass_kg[World::kFoot] = h.foot_mass_kg;
  p.radius_m[World::kBody] = h.body_radius_m;
  p.radius_m[World::kFoot] = h.foot_radius_m;
  for (int k = 0; k < 3; ++k) {
    p.pos_m[World::kBody][k] = m.start().body_pos_m[k];
    p.pos_m[World::kFoot][k] = m.start().foot_pos_m[k];
    p.vel_m_s[World::kBody][k] = m.start().body_vel_m_s[k];
    p.vel_m_s[World::kFoot][k] = m.start().foot_vel_m_s[k];
  }
  p.mu_static = m.ground().mu_static;
  p.mu_kinetic = m.ground().mu_kinetic;
  p.mu_viscous_s_per_m = o.number("viscous_friction_s_per_m");
  p.stiffness_Pa = o.number("stiffness_Pa");
  p.dissipation_s_per_m = o.number("dissipation_s_per_m");
  p.transition_velocity_m_s = o.number("transition_velocity_m_s");
  p.substeps = substeps_of(m.dt_s(), o.number("max_step_s"));
  return std::make_unique<World>(p);
}

inline HopperState state_of(const World& w) {
  double pos[2][3], vel[2][3];
  w.state(pos, vel);
  auto v = [](const double* a) { return Vec3{a[0], a[1], a[2]}; };
  return {v(pos[World::kBody]), v(vel[World::kBody]), v(pos[World::kFoot]), v(vel[World::kFoot])};
}

// One sample under the leg's forces.
inline void step(World& w, const InternalForces& f, StepContact* contact) {
  const double b[3] = {f.on_body_N[0], f.on_body_N[1], f.on_body_N[2]};
  const double ft[3] = {f.on_foot_N[0], f.on_foot_N[1], f.on_foot_N[2]};
  w.step(b, ft, contact);
}

}  // namespace hopslope::simbody
