#pragma once
// The Siconos adapter's option table and the scene configuration made from a model and its
// options, shared by the adapter (siconos_engine.cpp) and the raw loop
// (siconos_raw_bench.cpp). Private to engines/siconos/. ENGINE.md documents every row.
#include "hopslope/rigid_engine.hpp"
#include "siconos_scene.hpp"

namespace hopslope::siconos {

inline constexpr OptionSpec kOptions[] = {
    kUseKineticMu,
    {"theta", 0.5, 0.5, 1, OptionType::number, "",
     "Moreau-Jean theta: 0.5 integrates flight as paper eq. (1), 1 as semi-implicit Euler"},
    {"gamma", 0, 0, 1, OptionType::number, "",
     "contact active in a step when gap + gamma*dt*gap_rate <= 0 at its start (0: the core's touchdown rule)"},
    {"solver", 0, 0, 2, OptionType::integer, "", "Siconos/Numerics 2-D friction-contact solver", false, false,
     "lemke nsgs enum"},
    {"tolerance", 1e-12, 0, 1, OptionType::number, "", "NSGS tolerance (unused by lemke and enum)", true},
    {"iterations", 1000, 1, 1000000, OptionType::integer, "", "NSGS sweeps (unused by lemke and enum)"},
};

inline SceneConfig make_config(const Model& m, const EngineOptions& o, double mu) {
  SceneConfig c;
  c.dt_s = m.dt_s();
  c.gravity_m_s2 = m.gravity_m_s2();
  const Slope& s = m.slope();
  c.normal[0] = x_of(s.normal);
  c.normal[1] = z_of(s.normal);
  c.tangent[0] = x_of(s.tangent);
  c.tangent[1] = z_of(s.tangent);
  const HopperDef& h = m.hopper();
  c.body_mass_kg = h.body_mass_kg;
  c.body_radius_m = h.body_radius_m;
  c.foot_mass_kg = h.foot_mass_kg;
  c.foot_radius_m = h.foot_radius_m;
  const HopperState& st = m.start();
  c.body_pos_m[0] = x_of(st.body_pos_m);
  c.body_pos_m[1] = z_of(st.body_pos_m);
  c.body_vel_m_s[0] = x_of(st.body_vel_m_s);
  c.body_vel_m_s[1] = z_of(st.body_vel_m_s);
  c.foot_pos_m[0] = x_of(st.foot_pos_m);
  c.foot_pos_m[1] = z_of(st.foot_pos_m);
  c.foot_vel_m_s[0] = x_of(st.foot_vel_m_s);
  c.foot_vel_m_s[1] = z_of(st.foot_vel_m_s);
  c.mu = mu;
  c.restitution = m.ground().restitution;
  c.theta = o.number("theta");
  c.gamma = o.number("gamma");
  c.solver = static_cast<Solver>(o.integer("solver"));
  c.tolerance = o.number("tolerance");
  c.iterations = o.integer("iterations");
  return c;
}

// The scene's state in hopslope's frame (y = 0: planar).
inline HopperState read_scene(const Scene& scene) {
  double v[8];
  scene.state(v);
  HopperState s;
  s.body_pos_m = Vec3{v[0], 0.0, v[1]};
  s.body_vel_m_s = Vec3{v[2], 0.0, v[3]};
  s.foot_pos_m = Vec3{v[4], 0.0, v[5]};
  s.foot_vel_m_s = Vec3{v[6], 0.0, v[7]};
  return s;
}

// One sample under the leg's forces (their y ignored: the scene is planar).
inline bool step_scene(Scene& scene, const InternalForces& f) {
  const double body[2] = {x_of(f.on_body_N), z_of(f.on_body_N)};
  const double foot[2] = {x_of(f.on_foot_N), z_of(f.on_foot_N)};
  return scene.step(body, foot);
}

}  // namespace hopslope::siconos
